// AlterRobot: the host side of the ALTER cycle.
#include "alter_robot.hpp"

#include <humanpt/log.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/plugin_api.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace humanpt::alter {
namespace {

using Clock = std::chrono::steady_clock;
int ms_left(Clock::time_point end) {
  return static_cast<int>(std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count()));
}

}  // namespace

AlterRobot::AlterRobot(const ComponentContext& ctx) : AlterRobot([&] {
  if (!ctx.config) throw ConfigError("puma762_alter: no config given");
  return AlterParams::from_config(*ctx.config);
}()) {}

AlterRobot::AlterRobot(const AlterParams& params) : p_(params) {
  if (p_.emulator) spawn_emulator();
  try {
    port_.open(p_.device, p_.baud);
  } catch (...) {
    if (emulator_pid_ > 0) kill(emulator_pid_, SIGTERM), waitpid(emulator_pid_, nullptr, 0);  // no orphan
    throw;
  }
}

AlterRobot::~AlterRobot() {
  // The arm holds before the line goes: a zero correction, and the report that shows it was applied.
  if (started_ && !faulted_) {
    stop();
    if (!faulted_) pump(p_.report_timeout_ms, FrameType::Report);
  }
  logging::writef(logging::Level::Info, "puma762_alter: %s closed after %llu reports: late answers %llu, missed reports %llu, "
               "checksum errors %llu, resyncs %llu", p_.device.c_str(), static_cast<unsigned long long>(reports_),
               static_cast<unsigned long long>(late_answers_), static_cast<unsigned long long>(missed_reports_),
               static_cast<unsigned long long>(checksum_errors()), static_cast<unsigned long long>(resyncs()));
  port_.close();  // the emulator sees the hang-up and exits
  if (emulator_pid_ > 0) {
    for (int i = 0; i < 100 && waitpid(emulator_pid_, nullptr, WNOHANG) == 0; ++i) usleep(10000);
    if (kill(emulator_pid_, SIGTERM) == 0) waitpid(emulator_pid_, nullptr, 0);
  }
}

void AlterRobot::spawn_emulator() {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw InputError("puma762_alter: pipe for the emulator: " + std::string(std::strerror(errno)));
  std::vector<std::string> args{p_.emulator_path, "--config", p_.config_file};
  args.insert(args.end(), p_.emulator_args.begin(), p_.emulator_args.end());
  const pid_t pid = fork();
  if (pid < 0) throw InputError("puma762_alter: fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);  // the first line the emulator prints is the pty slave path
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    // In the forked child before _exit: a plain write, not the logger (its locks may be held by another thread).
    std::fprintf(stderr, "puma762_alter: cannot run the emulator %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  emulator_pid_ = pid;
  std::string line;
  const auto end = Clock::now() + std::chrono::milliseconds(p_.connect_timeout_ms);
  while (line.empty() || line.back() != '\n') {
    pollfd pf{fds[0], POLLIN, 0};
    char c;
    if (poll(&pf, 1, ms_left(end)) <= 0 || ::read(fds[0], &c, 1) != 1) break;
    line.push_back(c);
  }
  close(fds[0]);
  if (line.empty() || line.back() != '\n') {
    kill(pid, SIGTERM), waitpid(pid, nullptr, 0);
    throw InputError("puma762_alter: the emulator " + p_.emulator_path + " printed no pty path within " +
                     std::to_string(p_.connect_timeout_ms) + " ms (expected one line with the slave device)");
  }
  line.pop_back();
  p_.device = line;
}

bool AlterRobot::send(FrameType type, const std::vector<std::uint8_t>& payload, std::uint8_t seq) {
  const auto bytes = encode_frame(type, seq, payload);
  if (port_.write_all(bytes.data(), bytes.size())) return ++sent_, true;
  fault(port_.error());
  return false;
}

void AlterRobot::link_state(RobotLinkState& out) const {
  out.kind = LinkKind::Serial;
  out.endpoint = p_.device;
  out.connected = started_ && !faulted_;
  out.last_report_age_s = have_report_ ? std::chrono::duration<double>(Clock::now() - report_time_).count()
                                       : std::numeric_limits<double>::quiet_NaN();
  out.round_trip_s = std::numeric_limits<double>::quiet_NaN();
  out.sent = sent_;
  out.received = reports_;
  out.late = late_answers_;
  out.missed = missed_reports_;
  out.bad_checksum = reader_.checksum_errors();
  out.resyncs = reader_.resyncs();
  out.timeouts = out.bad_replies = out.stale_replies = out.reconnects = 0;
  out.last_error = last_error_;
}

void AlterRobot::handle(const Frame& f) {
  Report r;
  bool ok = false;
  if (decode_report(f, r)) {
    if (have_report_ && f.seq == latest_seq_) return;  // a repeated report: nothing new
    latest_ = r, latest_seq_ = f.seq, have_report_ = true, ++reports_, silent_cycles_ = 0;
    stamp_s_ += p_.period_s;
    report_time_ = Clock::now(), report_read_ = false;
    if (r.status & kStatusLastLate) ++late_answers_, log_counters("late answer (controller applied zero)");
    if (want_ == FrameType::Report) got_want_ = true;
  } else if (decode_place_ack(f, ok)) {
    place_ok_ = ok;
    if (want_ == FrameType::PlaceAck) got_want_ = true;
  }
}

bool AlterRobot::pump(int timeout_ms, FrameType want) {
  want_ = want, got_want_ = false;
  const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint8_t buf[256];
  const std::uint64_t ck0 = reader_.checksum_errors(), rs0 = reader_.resyncs();
  for (;;) {
    Frame f;
    while (!got_want_ && reader_.next(f)) handle(f);
    if (got_want_) break;
    const int left = ms_left(end);
    const long n = port_.read_some(buf, sizeof buf, left);
    if (n < 0) return fault(port_.error()), false;
    if (n == 0 && left == 0) break;
    reader_.feed(buf, static_cast<std::size_t>(n));
  }
  if (reader_.checksum_errors() != ck0) log_counters("checksum error");
  else if (reader_.resyncs() != rs0) log_counters("resync");
  return got_want_;
}

RobotStatus AlterRobot::fault(const std::string& why) {
  // Serial errors already start with the device path.
  last_error_ = why.rfind(p_.device, 0) == 0 ? why : p_.device + ": " + why;
  if (!faulted_) logging::writef(logging::Level::Error, "puma762_alter: stopping: %s", last_error_.c_str());
  faulted_ = true;
  return RobotStatus::Fault;
}

void AlterRobot::log_counters(const char* what) {
  // The first few and then every 100th, so a noisy line does not flood the terminal.
  if (++logged_errors_ > 5 && logged_errors_ % 100) return;
  logging::writef(logging::Level::Warn, "puma762_alter: %s on %s: late answers %llu, missed reports %llu, checksum errors %llu, resyncs %llu",
               what, p_.device.c_str(), static_cast<unsigned long long>(late_answers_),
               static_cast<unsigned long long>(missed_reports_), static_cast<unsigned long long>(checksum_errors()),
               static_cast<unsigned long long>(resyncs()));
}

RobotStatus AlterRobot::start() {
  if (faulted_) return RobotStatus::Fault;
  if (!send(FrameType::Start, {}, 0)) return RobotStatus::Fault;
  if (!pump(p_.connect_timeout_ms, FrameType::Report))
    return fault("no controller report within " + std::to_string(p_.connect_timeout_ms) + " ms of Start (baud " +
                 std::to_string(p_.baud) + ")");
  started_ = true;
  return RobotStatus::Ok;
}

RobotStatus AlterRobot::read(RobotState& state) {
  // Reports keep coming while nobody commands (the watchdog holding the arm): take them, so that the
  // pose is the controller's newest, not the one of the last command.
  if (!faulted_) while (pump(0, FrameType::Report)) {}
  bool stale = false;
  if (have_report_) {
    state.wTf = from_state(latest_.wTf);
    state.stamp_s = stamp_s_;
    // Staleness is the host's call, never the controller's flag byte.
    state.flags = (latest_.robot_flags & ~std::uint32_t{kStaleState}) | (clamped_ ? kSpeedClamped : 0u);
    state.q_rad.clear();
    // Stale: this report was returned before and no newer one came within a period of wall time. A
    // report read for the first time is the newest the controller sent (the controller's cycle waits
    // for the host's answer), however long the host took to ask.
    const auto period = std::chrono::duration<double>(p_.period_s);
    stale = report_read_ && Clock::now() - report_time_ > period;
    if (stale) state.flags |= kStaleState;
    report_read_ = true;
  }
  if (faulted_) return RobotStatus::Fault;
  if (latest_.status & kStatusFault) return fault("the controller reports a fault");
  return silent_cycles_ > 0 || stale ? RobotStatus::Warning : RobotStatus::Ok;
}

RobotStatus AlterRobot::command(const FlangeTwist& fV) {
  if (faulted_) return RobotStatus::Fault;  // a dead link never moves the arm again
  while (pump(0, FrameType::Report)) {}  // reports that came while the host was busy: answer the newest
  if (faulted_) return RobotStatus::Fault;
  const Correction step = twist_to_correction(fV, from_state(latest_.wTf).linear(), p_, clamped_);
  Correction out = step;
  if (p_.cumulative) {
    for (int k = 0; k < 3; ++k) total_.d_mm[k] += step.d_mm[k], total_.r_deg[k] += step.r_deg[k];
    total_.mode = step.mode;
    out = total_;
  }
  if (!send(FrameType::Correction, encode_correction_payload(out), latest_seq_)) return RobotStatus::Fault;
  if (pump(p_.report_timeout_ms, FrameType::Report)) return RobotStatus::Ok;
  if (faulted_) return RobotStatus::Fault;
  ++missed_reports_, ++silent_cycles_;
  log_counters("missed report");
  if (silent_cycles_ >= p_.dead_link_cycles)
    return fault("dead link: no controller report for " + std::to_string(silent_cycles_) + " cycles of " +
                 std::to_string(p_.report_timeout_ms) + " ms");
  return RobotStatus::Warning;
}

void AlterRobot::stop() {
  // The controller holds the arm when the answers stop; an explicit hold makes that certain: a zero
  // correction, or in cumulative mode the same running total (no further motion), answering the
  // newest report so that the controller applies it this cycle.
  if (faulted_ || !have_report_) return;
  while (pump(0, FrameType::Report)) {}
  if (faulted_) return;
  clamped_ = false;
  send(FrameType::Correction, encode_correction_payload(p_.cumulative ? total_ : Correction{}), latest_seq_);
}

bool AlterRobot::place_flange(const Pose& wTf) {
  if (faulted_ || !send(FrameType::Place, encode_place_payload(to_state(wTf)), latest_seq_)) return false;
  if (!pump(p_.connect_timeout_ms, FrameType::PlaceAck)) return fault("no answer to Place (test-only frame)"), false;
  if (!place_ok_) return last_error_ = "the emulator could not reach the pose", false;
  // The emulator reports the new pose right after its acknowledgement.
  return pump(p_.connect_timeout_ms, FrameType::Report);
}

}  // namespace humanpt::alter
