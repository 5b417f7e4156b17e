// `humanpt run --publish`: a real ZeroMQ subscriber follows the cell. Each message is [topic, JSON]
// with the schema of docs/pose_stream.md; the published TOB pose agrees with the simulator's truth
// that travels in the same message, and the cycles count up.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
const std::string kBin = HUMANPT_BIN_DIR "/humanpt";
const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";
}  // namespace

TEST(PoseStream, ASubscriberReceivesEveryKeyAndPosesThatMatchTheTruth) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pose_stream_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string endpoint = "ipc://" + (dir / "pose.ipc").string();

  zmq::context_t ctx;
  zmq::socket_t sub(ctx, zmq::socket_type::sub);
  sub.set(zmq::sockopt::subscribe, "humanpt.cycle");
  sub.set(zmq::sockopt::rcvtimeo, 200);
  sub.set(zmq::sockopt::rcvhwm, 100000);
  sub.connect(endpoint);  // before the publisher binds: ZeroMQ reconnects until it is there

  humanpt::test::Process run({kBin, "run", "--quiet", "--config", kConfigs + "sim_static.yaml", "--out",
                              (dir / "out").string(), "--publish", "--publish-endpoint", endpoint},
                             dir, "run");
  int messages = 0, compared = 0;
  std::uint64_t last_cycle = 0;
  double worst_mm = 0;
  // Until 300 messages came or the publisher was silent for 3 s (the run may end first: 106 vectors).
  for (int idle = 0; messages < 300 && idle < 15;) {
    zmq::message_t topic, body;
    if (!sub.recv(topic)) {
      ++idle;
      continue;
    }
    idle = 0;
    ASSERT_TRUE(topic.more());
    ASSERT_TRUE(sub.recv(body));
    EXPECT_EQ(topic.to_string(), "humanpt.cycle");
    const nlohmann::json j = nlohmann::json::parse(body.to_string());
    ASSERT_EQ(j.at("schema"), "humanpt.cycle/1") << j;
    for (const char* k : {"t_s", "cycle", "tob", "robot", "recording", "truth"}) ASSERT_TRUE(j.contains(k)) << k << j;
    const auto cycle = j["cycle"].get<std::uint64_t>();
    if (messages > 0) EXPECT_GT(cycle, last_cycle);
    last_cycle = cycle;
    EXPECT_TRUE(j["recording"]["active"].get<bool>());
    for (const char* k : {"x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg"})
      ASSERT_TRUE(j["robot"]["X_WF"].contains(k)) << j;
    if (j["tob"]["tracking"] == "ok" && !j["tob"]["X_WG"].is_null() && !j["truth"].is_null()) {
      const auto& m = j["tob"]["X_WG"];
      const auto& t = j["truth"]["X_WG"];
      const double d = std::hypot(m["x_mm"].get<double>() - t["x_mm"].get<double>(),
                                  m["y_mm"].get<double>() - t["y_mm"].get<double>(),
                                  m["z_mm"].get<double>() - t["z_mm"].get<double>());
      worst_mm = std::max(worst_mm, d);
      ++compared;
    }
    ++messages;
  }
  run.signal(SIGINT);
  const humanpt::test::Ended e = run.wait(60);
  EXPECT_TRUE(e.exit_code == 130 || e.exit_code == 0) << e.exit_code << e.out << e.err;
  EXPECT_GE(messages, 100) << e.out << e.err;
  EXPECT_GE(compared, messages / 2);
  // A single frame's pose at sigma = 2 noise is within a few tenths of a millimetre of the truth.
  EXPECT_LT(worst_mm, 1.0);
  EXPECT_NE(e.out.find("publishing each cycle on " + endpoint), std::string::npos) << e.out;
  fs::remove_all(dir);
}

TEST(PoseStream, AnEndpointThatCannotBeBoundIsAUsageErrorNamingIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pose_stream_bad_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const humanpt::test::Ended e = humanpt::test::run_process(
      {kBin, "run", "--quiet", "--config", kConfigs + "sim_static.yaml", "--out", (dir / "out").string(), "--publish",
       "--publish-endpoint", "tcp://256.1.1.1:5560"},
      dir, 60, "bad");
  EXPECT_EQ(e.exit_code, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("--publish-endpoint tcp://256.1.1.1:5560: cannot bind"), std::string::npos) << e.err;
  fs::remove_all(dir);
}
