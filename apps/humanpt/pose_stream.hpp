#pragma once
// The cell's state for other programs: each cycle one message on a ZeroMQ PUB socket, so that a ROS 2
// node, a plotting script or a logger can follow the cell without linking to it (docs/pose_stream.md
// has the schema). Publishing never blocks the loop: a message no subscriber can take is dropped.
#include <humanpt/session/session.hpp>

#include <memory>
#include <string>

namespace humanpt::cli {

/// Topic frame of every message (a subscriber may filter on it).
inline constexpr const char* kPoseStreamTopic = "humanpt.cycle";
/// Value of the "schema" key; the number changes when a key changes meaning or goes away.
inline constexpr const char* kPoseStreamSchema = "humanpt.cycle/1";

/// One cycle as JSON text (the message body), following docs/pose_stream.md. `recording`: the session
/// records state vectors this run (humanpt run does for its whole length).
std::string cycle_message(const CycleView& v, bool recording);

class PoseStream {
 public:
  /// Binds a PUB socket to `endpoint` (e.g. "tcp://127.0.0.1:5560", "ipc:///tmp/humanpt.pose").
  /// @throws InputError "--publish-endpoint <endpoint>: cannot bind: <reason>".
  explicit PoseStream(const std::string& endpoint);
  ~PoseStream();
  PoseStream(const PoseStream&) = delete;
  PoseStream& operator=(const PoseStream&) = delete;

  /// Sends [topic, body] without blocking; returns false when it was dropped (no room, no subscriber
  /// is not a failure: PUB sends to whoever is connected).
  bool publish(const std::string& body);
  std::uint64_t dropped() const { return dropped_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t dropped_ = 0;
};

}  // namespace humanpt::cli
