#pragma once
// The PUMA 762 behind its ALTER port: RobotInterface over a serial line (alter_protocol.hpp).
// Each 28 ms cycle the controller reports ^W T_F; command() answers with a clamped per-cycle path
// correction and waits (poll deadline) for the next report. A dead link is a Fault: no more motion.
#include <humanpt/alter/alter_protocol.hpp>
#include "serial_port.hpp"

#include <humanpt/interfaces.hpp>
#include <humanpt/robot_link.hpp>
#include <humanpt/sim_robot/puma_arm.hpp>

#include <chrono>
#include <string>
#include <sys/types.h>
#include <vector>

namespace humanpt {
class Config;
struct ComponentContext;
}

namespace humanpt::alter {

/// `robot.period_s` and the `robot.alter:` section (every key optional). The rest of `robot:` belongs
/// to the emulated arm (SimRobotParams) when the emulator is used.
struct AlterParams {
  double period_s = 0.028;           ///< the ALTER cycle
  std::string device = "/dev/ttyS0";
  int baud = 38400;                   ///< the paper's rate; 19200 etc. accepted
  bool world_frame = false;           ///< `frame: world | tool` (default tool)
  bool cumulative = false;            ///< send the running total instead of the per-cycle increment
  double max_linear_mm_s = 100, max_angular_deg_s = 60;  ///< the controller's limits (per cycle x period)
  int report_timeout_ms = 100;        ///< wall time to wait for the next report after an answer
  int dead_link_cycles = 10;          ///< this many missing reports in a row: Fault
  int connect_timeout_ms = 5000;      ///< first report, emulator start-up, place acknowledgement
  bool emulator = false;              ///< spawn alter_emulator on a pty instead of opening `device`
  std::string emulator_path;          ///< default: <plugin dir>/../bin/alter_emulator
  std::vector<std::string> emulator_args;  ///< extra flags (time scale, faults), see docs/alter.md
  std::string config_file;            ///< handed to the emulator for its `robot:` section
  Pose wTb = Pose::Identity();        ///< `robot.base`: the controller's base frame in W (VAL II: W = base)

  /// @throws ConfigError naming the key and what was expected.
  static AlterParams from_config(const Config& config);
};

/// Per-cycle correction for a flange twist, clamped by norm to the limits times the period.
/// @param wRf used for the world frame. @param clamped set when a limit scaled it down.
Correction twist_to_correction(const FlangeTwist& fV, const Mat3& wRf, const AlterParams& p, bool& clamped);

class AlterRobot final : public RobotInterface, public SimulatedRobot, public RobotLink {
 public:
  /// Opens the device (or spawns the emulator). @throws ConfigError, InputError with the device/baud.
  explicit AlterRobot(const AlterParams& params);
  explicit AlterRobot(const ComponentContext& ctx);

  /// Sends Start and waits connect_timeout_ms for the first report.
  RobotStatus start() override;
  /// Takes the reports waiting on the line, then returns the newest ^W T_F. Sets kStaleState (and
  /// returns Warning) when that report was already returned and no newer one came for a period of
  /// wall time: the link delivered nothing new (line silent, or the controller not cycling).
  RobotStatus read(RobotState& state) override;
  RobotStatus command(const FlangeTwist& fV) override;
  /// Holds the arm: answers the newest report with a zero correction (cumulative: the same total).
  void stop() override;
  /// Stops a started arm (and waits up to report_timeout_ms for the report that shows the hold) before
  /// the line is closed.
  ~AlterRobot() override;
  double period_s() const override { return p_.period_s; }
  std::string last_error() const override { return last_error_; }
  /// Only with the emulator (test-only Place frame); a real controller returns nullptr.
  SimulatedRobot* simulated_robot() override { return p_.emulator ? this : nullptr; }
  bool place_flange(const Pose& wTf) override;
  /// The PUMA 762's kinematics in W (robot.base), for the host's dry runs.
  const ArmKinematics* arm_kinematics() const override { return &arm_; }
  /// The serial line's counters (RobotLink): frames sent, reports received, late answers, missed
  /// reports, checksum errors, resyncs, the age of the newest report, the device.
  const RobotLink* link() const override { return this; }
  void link_state(RobotLinkState& out) const override;

  // Link counters (also logged to stderr as they change).
  std::uint64_t late_answers() const { return late_answers_; }      ///< cycles the controller got no answer in time
  std::uint64_t missed_reports() const { return missed_reports_; }  ///< report deadlines that passed
  std::uint64_t checksum_errors() const { return reader_.checksum_errors(); }
  std::uint64_t resyncs() const { return reader_.resyncs(); }
  std::uint64_t reports() const { return reports_; }
  bool faulted() const { return faulted_; }
  pid_t emulator_pid() const { return emulator_pid_; }

 private:
  void spawn_emulator();
  bool send(FrameType type, const std::vector<std::uint8_t>& payload, std::uint8_t seq);
  // Reads frames until `want` arrives or timeout_ms passes; reports update the state on the way.
  // @return true when a frame of type `want` arrived (after `min_reports` new reports for Report).
  bool pump(int timeout_ms, FrameType want);
  void handle(const Frame& f);
  RobotStatus fault(const std::string& why);
  void log_counters(const char* what);

  AlterParams p_;
  PumaArm arm_{PumaKinematics(), p_.wTb};
  SerialPort port_;
  FrameReader reader_;
  pid_t emulator_pid_ = -1;
  Report latest_;
  std::uint8_t latest_seq_ = 0;
  FrameType want_ = FrameType::Start;
  bool have_report_ = false, got_want_ = false, place_ok_ = false;
  std::uint64_t reports_ = 0, sent_ = 0, late_answers_ = 0, missed_reports_ = 0, logged_errors_ = 0;
  int silent_cycles_ = 0;
  bool faulted_ = false, clamped_ = false, started_ = false;
  std::chrono::steady_clock::time_point report_time_{};  // when the latest report arrived
  bool report_read_ = false;                              // read() has returned the latest report
  Correction total_;  // running sum for cumulative mode
  double stamp_s_ = 0;
  std::string last_error_;
};

}  // namespace humanpt::alter
