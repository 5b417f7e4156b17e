// The robot server's whole request handling on arbitrary messages: RobotServer::answer() (what run()
// does with each message the REP socket delivers: frame count, decode, dispatch to the robot,
// saturation, the reply) on a sequence of messages of any number of frames, with ASan and UBSan.
// Checked on every message: no crash or UB; the reply decodes as a reply; a valid one-frame request is
// answered with its own type and seq, anything else with a Fault of type stop and seq 0 and counted as
// refused; only a valid command reaches the robot, finite and within the server's limits; a refused
// message changes nothing on the robot.
//
// Input: messages, each = frame count byte (n % 8 frames; 0xFF: 300 frames), then per frame a 16-bit
// little-endian length (mod 2100) and that many bytes (fewer at the end of the input).
#include <humanpt/remote/robot_server.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace humanpt;
using namespace humanpt::remote;

namespace {

constexpr double kMaxLinear_mm_s = 100, kMaxAngular_deg_s = 60;

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_remote_server: %s\n", what);
  std::abort();
}

// Checks what reaches it; throws on some inputs so that the server's catch is exercised too.
class CheckingRobot final : public RobotInterface, public SimulatedRobot {
 public:
  RobotStatus start() override { return RobotStatus::Ok; }
  RobotStatus read(RobotState& s) override {
    s.wTf = wTf_;
    s.stamp_s = stamp_s_;
    return RobotStatus::Ok;
  }
  RobotStatus command(const FlangeTwist& fV) override {
    ++commands;
    if (!fV.v_mm_s.allFinite() || !fV.w_rad_s.allFinite()) finding("a non-finite twist reached the robot");
    if (fV.v_mm_s.norm() > kMaxLinear_mm_s * (1 + 1e-9)) finding("a twist above max_linear_mm_s reached the robot");
    if (fV.w_rad_s.norm() > kMaxAngular_deg_s * M_PI / 180 * (1 + 1e-9))
      finding("a twist above max_angular_deg_s reached the robot");
    if (fV.v_mm_s.x() < -99) throw std::runtime_error("the arm refuses this one");
    stamp_s_ += 0.028;
    return fV.v_mm_s.y() < -50 ? RobotStatus::Warning : RobotStatus::Ok;
  }
  void stop() override { ++stops; }
  double period_s() const override { return 0.028; }
  std::string last_error() const override { return "checking robot"; }
  SimulatedRobot* simulated_robot() override { return this; }
  bool place_flange(const Pose& wTf) override {
    ++places;
    if (!wTf.matrix().allFinite()) finding("a non-finite pose reached place_flange");
    if (wTf.translation().x() < 0) throw std::runtime_error("out of reach");
    wTf_ = wTf;
    return true;
  }
  std::uint64_t commands = 0, stops = 0, places = 0;

 private:
  Pose wTf_ = Pose::Identity();
  double stamp_s_ = 0;
};

struct Fixture {
  CheckingRobot robot;
  RobotServer server;
  Fixture() : server(robot, params(), [](const std::string&) {}) {}
  static ServerParams params() {
    ServerParams p;
    p.bind = "inproc://fuzz_remote_server";
    p.max_linear_mm_s = kMaxLinear_mm_s;
    p.max_angular_deg_s = kMaxAngular_deg_s;
    return p;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fx;  // one server for the process, as in `humanpt robot-server`: its state carries over
  std::size_t i = 0;
  while (i < size) {
    const std::uint8_t count_byte = data[i++];
    const std::size_t n_frames = count_byte == 0xFF ? 300 : count_byte % 8;
    std::vector<FrameView> frames;
    for (std::size_t k = 0; k < n_frames; ++k) {
      std::size_t len = 0;
      if (i + 2 <= size) len = (data[i] | (data[i + 1] << 8)) % 2100, i += 2;
      else i = size;
      len = std::min(len, size - i);
      frames.push_back({data + i, len});
      i += len;
    }
    const auto before = fx.server.stats();
    const std::uint64_t commands = fx.robot.commands, places = fx.robot.places;
    const std::optional<Request> q =
        frames.size() == 1 ? decode_request(frames[0].data, frames[0].size).value : std::nullopt;

    const auto bytes = fx.server.answer(frames);

    const auto r = decode_reply(bytes.data(), bytes.size());
    if (!r.value) finding("the server's reply does not decode");
    const auto after = fx.server.stats();
    if (q) {
      if (r.value->seq != q->seq || r.value->type != q->type) finding("a request answered with another seq or type");
      if (after.requests != before.requests + 1 || after.bad_requests != before.bad_requests)
        finding("a valid request not counted as one");
      const bool is_command = q->type == MsgType::Command;
      if (fx.robot.commands != commands + (is_command ? 1 : 0)) finding("a request other than command moved the robot");
      if (q->type != MsgType::PlaceFlange && fx.robot.places != places) finding("place_flange without its request");
    } else {
      if (r.value->status != RobotStatus::Fault || r.value->seq != 0 || r.value->type != MsgType::Stop ||
          r.value->error.empty())
        finding("a refused message not answered with a Fault of type stop, seq 0 and a reason");
      if (after.bad_requests != before.bad_requests + 1 || after.requests != before.requests)
        finding("a refused message not counted as refused");
      if (fx.robot.commands != commands || fx.robot.places != places) finding("a refused message reached the robot");
    }
    fx.server.watchdog();  // as run() does after each message (wall time: rarely due here)
  }
  return 0;
}
