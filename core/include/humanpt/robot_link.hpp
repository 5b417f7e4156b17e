#pragma once
// Capability of a robot that reaches its arm over a link (a serial line, a network socket): a snapshot
// of that link for the operator's window (issue 14, "robot link state"). The host probes for it with
// RobotInterface::link() and calls it only from the loop's thread, between two robot calls, so an
// implementation needs no lock. An in-process robot (the simulator) has no link and returns nullptr.
#include <cstdint>
#include <limits>
#include <string>

namespace humanpt {

/// What carries the robot's reports and commands.
enum class LinkKind {
  Serial,   ///< a serial line (the PUMA's ALTER port, or the emulator's pty)
  Network,  ///< a network socket (the robot server)
};
/// "serial", "network".
const char* to_string(LinkKind k);

/// The link as it stands after the last robot call. Counters count from the robot's construction and
/// only grow. A counter a link does not have stays 0 (documented per field).
struct RobotLinkState {
  LinkKind kind = LinkKind::Serial;
  std::string endpoint;            ///< the serial device (an emulator's pty) or the server endpoint
  bool connected = false;          ///< serial: started and not faulted; network: the last call was answered
  /// Wall time since the last good report (serial) or reply (network), s; NaN before the first one.
  double last_report_age_s = std::numeric_limits<double>::quiet_NaN();
  /// Network: wall time of the last answered request, s; NaN before one. Serial: NaN.
  double round_trip_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t sent = 0;          ///< frames (serial: corrections, start, place) or requests sent
  std::uint64_t received = 0;      ///< good reports (serial, repeats not counted) or replies received
  std::uint64_t late = 0;          ///< serial: cycles the controller got our answer too late (applied zero)
  std::uint64_t missed = 0;        ///< serial: report deadlines that passed without a report
  std::uint64_t bad_checksum = 0;  ///< serial: frames dropped for a bad checksum
  std::uint64_t resyncs = 0;       ///< serial: times the reader skipped bytes to find the next frame
  std::uint64_t timeouts = 0;      ///< network: requests without a reply (or not sendable) in time
  std::uint64_t bad_replies = 0;   ///< network: replies that could not be decoded
  std::uint64_t stale_replies = 0; ///< network: replies to another request (sequence or type mismatch)
  std::uint64_t reconnects = 0;    ///< network: sockets recreated after a timeout or a bad reply
  std::string last_error;          ///< the link's last error ("" none)
};

class RobotLink {
 public:
  /// Fills `out` (every field). Cheap: no I/O, no waiting.
  virtual void link_state(RobotLinkState& out) const = 0;

 protected:
  ~RobotLink() = default;
};

}  // namespace humanpt
