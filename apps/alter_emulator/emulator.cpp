// The emulator's cycle: report -> wait for the answer (deadline) -> move the arm by it (or by zero).
#include "emulator.hpp"

#include <humanpt/alter/alter_protocol.hpp>
#include <humanpt/sim_robot/sim_robot.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <thread>
#include <unistd.h>

namespace humanpt::alter {
namespace {

using Clock = std::chrono::steady_clock;

// The config minus `robot.alter`, which is the host's and unknown to SimRobotParams' strict reader.
Config robot_config(const std::string& file) {
  YAML::Node root = YAML::Clone(Config::load(file).root().yaml());  // Config::load: errors name the file
  if (root["robot"] && root["robot"]["alter"]) root["robot"].remove("alter");
  YAML::Emitter out;
  out << root;
  return Config::from_string(out.c_str(), file);
}

class Pty {
 public:
  Pty() {
    fd_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (fd_ < 0 || grantpt(fd_) != 0 || unlockpt(fd_) != 0)
      throw InputError(std::string("cannot create a pseudo-terminal (posix_openpt/grantpt/unlockpt): ") + std::strerror(errno));
    const char* name = ptsname(fd_);
    if (!name) throw InputError("ptsname failed on the new pseudo-terminal");
    slave_ = name;
    termios t{};
    // Raw on our side too, so that nothing echoes our reports back before the host opens the slave.
    if (tcgetattr(fd_, &t) == 0) cfmakeraw(&t), tcsetattr(fd_, TCSANOW, &t);
  }
  ~Pty() { close(); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  const std::string& slave() const { return slave_; }
  bool write_all(const std::vector<std::uint8_t>& b) {
    std::size_t done = 0;
    while (done < b.size()) {
      const ssize_t w = ::write(fd_, b.data() + done, b.size() - done);
      if (w <= 0) return false;
      done += static_cast<std::size_t>(w);
    }
    return true;
  }
  /// Bytes read (0 on timeout), -1 once the host has hung up.
  long read_some(std::uint8_t* buf, std::size_t cap, int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return 0;
    const ssize_t n = ::read(fd_, buf, cap);
    return n > 0 ? n : (n < 0 && errno == EAGAIN ? 0 : -1);
  }

 private:
  int fd_ = -1;
  std::string slave_;
};

bool every(int n, std::uint64_t k) { return n > 0 && k % static_cast<std::uint64_t>(n) == 0; }

// Byte-level faults on an encoded report (payload starts at byte 4).
void inject(const FaultPlan& f, std::uint64_t k, std::vector<std::uint8_t>& b) {
  if (every(f.drop_byte_every, k)) b.erase(b.begin() + 6);
  if (every(f.corrupt_byte_every, k)) b[7] ^= 0x5A;
  if (every(f.bad_checksum_every, k)) b.back() ^= 0xFF;
}

int ms_until(Clock::time_point t) {
  return static_cast<int>(std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count()));
}

}  // namespace

EmulatorStats run_emulator(const EmulatorOptions& o) {
  SimRobot robot(robot_config(o.config));
  const double period = robot.period_s();
  Pty pty;
  std::printf("%s\n", pty.slave().c_str());
  std::fflush(stdout);
  if (!o.pty_link.empty()) std::ofstream(o.pty_link) << pty.slave() << "\n";

  EmulatorStats st;
  FrameReader reader;
  std::uint8_t buf[256];
  Frame f;
  // Until the host opens the slave, reads fail with EIO: wait for its Start frame.
  const auto connect_end = Clock::now() + std::chrono::milliseconds(o.connect_timeout_ms);
  for (bool started = false; !started;) {
    if (Clock::now() > connect_end) throw InputError("no Start frame from the host on " + pty.slave() + " within " + std::to_string(o.connect_timeout_ms) + " ms");
    const long n = pty.read_some(buf, sizeof buf, 20);
    if (n < 0) { std::this_thread::sleep_for(std::chrono::milliseconds(5)); continue; }
    reader.feed(buf, static_cast<std::size_t>(n));
    while (reader.next(f)) started = started || f.type == FrameType::Start;
  }
  robot.start();

  std::uint64_t sent = 0;
  bool last_late = false;
  Vec3 prev_total_mm = Vec3::Zero(), prev_total_deg = Vec3::Zero();
  for (std::uint64_t cycle = 0; o.max_cycles <= 0 || cycle < static_cast<std::uint64_t>(o.max_cycles);) {
    if (o.faults.close_at_cycle >= 0 && cycle == static_cast<std::uint64_t>(o.faults.close_at_cycle)) break;
    if (o.faults.unplug_at_cycle >= 0 && cycle == static_cast<std::uint64_t>(o.faults.unplug_at_cycle)) {
      const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long>(o.faults.unplug_s * 1000));
      while (Clock::now() < end) pty.read_some(buf, sizeof buf, std::max(1, ms_until(end)));  // discard
      reader = FrameReader{};
    }
    RobotState s;
    robot.read(s);
    Report r;
    r.wTf = to_state(s.wTf);
    r.robot_flags = static_cast<std::uint8_t>(s.flags & 0xFF);
    r.status = last_late ? kStatusLastLate : 0;
    const std::uint8_t seq = static_cast<std::uint8_t>(++sent);
    auto bytes = encode_frame(FrameType::Report, seq, encode_report_payload(r));
    inject(o.faults, sent, bytes);
    if (every(o.faults.late_every, sent)) std::this_thread::sleep_for(std::chrono::milliseconds(o.faults.late_ms));
    const auto t_report = Clock::now();
    if (!pty.write_all(bytes)) break;
    const auto cycle_end = t_report + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(period * o.time_scale));
    const auto deadline = o.time_scale > 0 ? cycle_end : t_report + std::chrono::milliseconds(o.answer_timeout_ms);
    // Wait for the answer to this report; a Place restarts the cycle without moving.
    bool answered = false, stale = false, placed = false, hung_up = false;
    Correction c;
    while (!answered && !stale && !placed) {
      while (!answered && !stale && !placed && reader.next(f)) {
        StateVector place_wTf;
        if (decode_correction(f, c)) {
          if (f.seq == seq) answered = true;
          else stale = true, ++st.stale_answers;  // the host answers a report it saw earlier: it missed ours
        } else if (decode_place(f, place_wTf)) {
          const bool ok = robot.place_flange(from_state(place_wTf));
          pty.write_all(encode_frame(FrameType::PlaceAck, seq, encode_place_ack_payload(ok)));
          placed = true, ++st.places;
        }
      }
      if (answered || stale || placed) break;
      const int left = ms_until(deadline);
      if (left == 0) break;
      const long n = pty.read_some(buf, sizeof buf, left);
      if (n < 0) { hung_up = true; break; }
      reader.feed(buf, static_cast<std::size_t>(n));
    }
    st.bad_frames = reader.checksum_errors() + reader.resyncs();
    if (hung_up) break;
    if (placed) { last_late = false; continue; }
    FlangeTwist fV;
    if (answered) {
      Vec3 d_mm(c.d_mm[0], c.d_mm[1], c.d_mm[2]), r_deg(c.r_deg[0], c.r_deg[1], c.r_deg[2]);
      if (c.mode & kModeCumulative) {
        const Vec3 total_mm = d_mm, total_deg = r_deg;
        d_mm -= prev_total_mm, r_deg -= prev_total_deg;
        prev_total_mm = total_mm, prev_total_deg = total_deg;
      }
      if (c.mode & kModeWorld) d_mm = s.wTf.linear().transpose() * d_mm, r_deg = s.wTf.linear().transpose() * r_deg;
      fV.v_mm_s = d_mm / period;
      fV.w_rad_s = r_deg * (kPi / 180) / period;
      ++st.answers;
    } else {
      ++st.late_answers;  // late or missing: the arm holds still for this cycle
    }
    last_late = !answered;
    robot.command(fV);
    RobotState after;
    robot.read(after);
    st.last_speed_mm_s = (after.wTf.translation() - s.wTf.translation()).norm() / period;
    st.last_speed_deg_s = Eigen::AngleAxisd(s.wTf.linear().transpose() * after.wTf.linear()).angle() * (180 / kPi) / period;
    st.max_speed_mm_s = std::max(st.max_speed_mm_s, st.last_speed_mm_s);
    ++cycle, st.cycles = cycle;
    if (o.time_scale > 0) std::this_thread::sleep_until(cycle_end);
  }
  return st;
}

void write_stats(const EmulatorStats& s, const std::string& file) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "cycles " << s.cycles << "\nanswers " << s.answers << "\nlate_answers " << s.late_answers
        << "\nstale_answers " << s.stale_answers << "\nbad_frames " << s.bad_frames << "\nplaces " << s.places
        << "\nlast_speed_mm_s " << s.last_speed_mm_s << "\nlast_speed_deg_s " << s.last_speed_deg_s
        << "\nmax_speed_mm_s " << s.max_speed_mm_s << "\n";
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError("cannot write the stats file " + file + ": " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError("cannot write the stats file " + file + ": rename: " + why);
  }
}

}  // namespace humanpt::alter
