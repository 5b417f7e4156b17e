#pragma once
// The controller side of ALTER on a pseudo-terminal, moving a SimRobot by the corrections it receives.
#include <cstdint>
#include <string>

namespace humanpt::alter {

/// Faults to inject (0 = off). "every N" counts reports sent.
struct FaultPlan {
  int drop_byte_every = 0;      ///< drop one payload byte of every Nth report
  int corrupt_byte_every = 0;   ///< flip one payload byte of every Nth report (the checksum then fails)
  int bad_checksum_every = 0;   ///< wrong checksum on every Nth report
  int late_every = 0;           ///< delay every Nth report by late_ms
  int late_ms = 0;
  long unplug_at_cycle = -1;    ///< stop talking for unplug_s at this cycle
  double unplug_s = 0;
  long close_at_cycle = -1;     ///< close the pty (and exit) at this cycle
};

struct EmulatorOptions {
  std::string config;           ///< its `robot:` section builds the SimRobot (minus `robot.alter`)
  std::string pty_link;         ///< also write the slave path to this file
  double time_scale = 1;        ///< wall seconds per simulated second; 0: as fast as the host answers
  int answer_timeout_ms = 500;  ///< with time_scale 0: wall deadline for an answer
  int connect_timeout_ms = 30000;
  long max_cycles = 0;          ///< stop after this many cycles (0: until the host hangs up)
  std::string stats_file;       ///< write the EmulatorStats here at exit ("key value" lines)
  FaultPlan faults;
};

/// Counters the emulator prints at exit.
struct EmulatorStats {
  std::uint64_t cycles = 0, answers = 0, late_answers = 0, stale_answers = 0, bad_frames = 0, places = 0;
  /// Flange speed over the last cycle run (mm/s, deg/s): 0 when the arm was left at rest.
  double last_speed_mm_s = 0, last_speed_deg_s = 0;
  double max_speed_mm_s = 0;    ///< over all cycles
};

/// Writes `s` as "key value" lines to `file` (temporary name, renamed when complete).
/// @throws InputError naming the file and the reason.
void write_stats(const EmulatorStats& s, const std::string& file);

/// Runs until the host hangs up, max_cycles or close_at_cycle. Prints the slave path first on stdout.
/// @throws InputError / ConfigError when the pty or the config cannot be set up.
EmulatorStats run_emulator(const EmulatorOptions& options);

}  // namespace humanpt::alter
