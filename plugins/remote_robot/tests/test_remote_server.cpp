// The server's own guarantees, whatever the client does: speed limits, the watchdog, refused
// requests, and the SimulatedRobot capability forwarded only for a simulated robot.
#include "test_remote_client.hpp"
#include "test_remote_mock.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <gtest/gtest.h>
#include <zmq.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace humanpt;
using namespace humanpt::remote;
using humanpt::test::MockRobot;
using humanpt::test::ServerThread;
using Clock = std::chrono::steady_clock;

namespace {

// A bare REQ socket, for requests the client would never send.
zmq::socket_t raw_req(zmq::context_t& ctx, const std::string& endpoint) {
  zmq::socket_t s(ctx, zmq::socket_type::req);
  s.set(zmq::sockopt::rcvtimeo, 2000);
  s.set(zmq::sockopt::linger, 0);
  s.connect(endpoint);
  return s;
}

}  // namespace

TEST(RemoteServer, SaturatesEveryTwistToItsLimits) {
  MockRobot robot;
  ServerThread st(robot, test::loopback_params());
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  FlangeTwist fV;
  fV.v_mm_s = Vec3(1e6, 0, -1e6);
  fV.w_rad_s = Vec3(0, 1e3, 0);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok) << client.last_error();
  const FlangeTwist got = robot.last();
  EXPECT_NEAR(got.v_mm_s.norm(), 100.0, 1e-9);                    // server.max_linear_mm_s
  EXPECT_NEAR(got.w_rad_s.norm(), 60.0 * M_PI / 180, 1e-12);      // server.max_angular_deg_s
  EXPECT_NEAR(got.v_mm_s.normalized().dot(fV.v_mm_s.normalized()), 1.0, 1e-12);  // direction kept
  RobotState s;
  ASSERT_EQ(client.read(s), RobotStatus::Ok);
  EXPECT_TRUE(s.flags & kSpeedClamped);
  fV.v_mm_s = Vec3(10, 0, 0), fV.w_rad_s.setZero();  // within the limits: passed through untouched
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);
  EXPECT_EQ(robot.last().v_mm_s, fV.v_mm_s);
  ASSERT_EQ(client.read(s), RobotStatus::Ok);
  EXPECT_FALSE(s.flags & kSpeedClamped);
  EXPECT_EQ(st.server().stats().clamped, 1u);
}

TEST(RemoteServer, WatchdogStopsTheRobotOnceAndUntilCommanded) {
  MockRobot robot(0.01);
  ServerThread st(robot, test::loopback_params(5));  // 5 cycles of 10 ms
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  FlangeTwist fV;
  fV.v_mm_s = Vec3(20, 0, 0);
  // The server receives the command between these two times; its watchdog counts from the receipt.
  // Bound it from both sides: on a loaded machine (or under a sanitizer) the reply can reach the client
  // tens of ms after the server has it, so a time taken after the reply is no lower bound.
  const auto t_sent = Clock::now();
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);
  const auto t_answered = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(robot.stops(), 1);
  const auto ms_since = [&](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(robot.stop_time() - t).count();
  };
  std::printf("watchdog: robot stopped %.1f-%.1f ms after the last command (limit 5 x 10 ms)\n",
              ms_since(t_answered), ms_since(t_sent));
  EXPECT_GE(ms_since(t_sent), 50.0 - 1);       // not before watchdog_cycles * period
  EXPECT_LE(ms_since(t_answered), 50.0 + 40);  // within a poll period or so (measured about 60 ms)
  EXPECT_FALSE(robot.moving());
  RobotState s;  // reads do not feed the watchdog, and a stopped robot is not stopped again
  for (int i = 0; i < 10; ++i) ASSERT_EQ(client.read(s), RobotStatus::Ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(robot.stops(), 1);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);  // commanding again re-arms it
  EXPECT_TRUE(robot.moving());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(robot.stops(), 2);
  EXPECT_EQ(st.server().stats().watchdog_stops, 2u);
}

TEST(RemoteServer, SteadyCommandsKeepTheWatchdogQuiet) {
  MockRobot robot(0.01);
  ServerThread st(robot, test::loopback_params(5));
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  FlangeTwist fV;
  fV.v_mm_s = Vec3(1, 0, 0);
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(client.command(fV), RobotStatus::Ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(robot.stops(), 0);
}

TEST(RemoteServer, RefusesAWrongSchemaVersionWithAClearError) {
  MockRobot robot;
  ServerThread st(robot, test::loopback_params());
  zmq::context_t ctx;
  zmq::socket_t s = raw_req(ctx, st.endpoint());
  Request q;
  q.type = MsgType::Command;
  auto bytes = encode(q);
  bytes[4] = 9;  // schema_version 9
  ASSERT_TRUE(s.send(zmq::buffer(bytes)));
  zmq::message_t msg;
  ASSERT_TRUE(s.recv(msg));
  const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
  ASSERT_TRUE(d.value) << d.message;
  EXPECT_EQ(d.value->status, RobotStatus::Fault);
  EXPECT_NE(d.value->error.find("wrong schema version: schema_version 9, this build speaks " +
                                std::to_string(kSchemaVersion)),
            std::string::npos)
      << d.value->error;
  EXPECT_EQ(robot.commands(), 0);
  EXPECT_EQ(st.server().stats().bad_requests, 1u);
  ASSERT_TRUE(s.send(zmq::buffer(std::string("garbage"))));  // and it keeps serving
  ASSERT_TRUE(s.recv(msg));
  EXPECT_EQ(st.server().stats().bad_requests, 2u);
}

TEST(RemoteServer, PlaceFlangeOnlyForASimulatedRobot) {
  MockRobot real(0.01, false), sim(0.01, true);
  {
    ServerThread st(real, test::loopback_params());
    RemoteRobot client(test::client_params(st.endpoint()));
    ASSERT_EQ(client.start(), RobotStatus::Ok);
    EXPECT_EQ(client.simulated_robot(), nullptr);
    EXPECT_EQ(client.period_s(), 0.01);  // the served robot's period
    EXPECT_FALSE(client.place_flange(Pose::Identity()));
    EXPECT_NE(client.last_error().find("not simulated"), std::string::npos) << client.last_error();
  }
  ServerThread st(sim, test::loopback_params());
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  ASSERT_NE(client.simulated_robot(), nullptr);
  Pose goal = Pose::Identity();
  goal.translation() = Vec3(900, 100, 400);
  EXPECT_TRUE(client.simulated_robot()->place_flange(goal));
  RobotState s;
  ASSERT_EQ(client.read(s), RobotStatus::Ok);
  EXPECT_TRUE(s.wTf.isApprox(goal));
}

TEST(RemoteServer, ConfigRefusesANonLoopbackBindWithoutKeys) {
  const Config c = Config::from_string("server:\n  bind: tcp://0.0.0.0:5555\n", "srv.yaml");
  try {
    ServerParams::from_config(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a loopback address"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("server.bind"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ServerParams::from_config(Config::from_string("server:\n  require_auth: true\n")), ConfigError);
  EXPECT_THROW(ServerParams::from_config(Config::from_string("server:\n  bnid: tcp://127.0.0.1:1\n")), ConfigError);
  EXPECT_TRUE(is_loopback("tcp://127.0.0.1:5555"));
  EXPECT_TRUE(is_loopback("tcp://localhost:5555"));
  EXPECT_FALSE(is_loopback("tcp://192.168.1.2:5555"));
  EXPECT_FALSE(is_loopback("tcp://*:5555"));
  EXPECT_FALSE(is_loopback("tcp://127.evil.example.com:5555"));
  EXPECT_TRUE(is_loopback("tcp://127.0.0.1:*"));
  EXPECT_TRUE(is_loopback("inproc://humanpt"));  // this process only
}

TEST(RemoteServer, IpcEndpointsNeedCurveLikeNetworkOnes) {
  // Any local process (of any user, for an abstract socket) can connect to an ipc:// endpoint.
  EXPECT_FALSE(is_loopback("ipc:///tmp/humanpt.sock"));
  EXPECT_FALSE(is_loopback("ipc://@humanpt"));
  for (const std::string bind : {"ipc:///tmp/humanpt_test.sock", "ipc://@humanpt_test"}) {
    try {
      ServerParams::from_config(Config::from_string("server:\n  bind: " + bind + "\n", "srv.yaml"));
      FAIL() << bind << ": expected ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("server.bind"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"" + bind + "\" is not a loopback address"), std::string::npos) << e.what();
    }
    MockRobot robot;
    ServerParams p;
    p.bind = bind;
    EXPECT_THROW(RobotServer(robot, p), ConfigError) << bind;
  }
}

TEST(RemoteServer, LocalhostBindsAs127001AndServes) {
  EXPECT_EQ(bind_address("tcp://localhost:5555"), "tcp://127.0.0.1:5555");
  EXPECT_EQ(bind_address("tcp://localhost:*"), "tcp://127.0.0.1:*");
  EXPECT_EQ(bind_address("tcp://127.0.0.2:5555"), "tcp://127.0.0.2:5555");
  EXPECT_EQ(bind_address("tcp://lo:5555"), "tcp://lo:5555");  // an interface: libzmq binds it itself
  const ServerParams from_yaml =
      ServerParams::from_config(Config::from_string("server:\n  bind: tcp://localhost:5555\n", "srv.yaml"));
  EXPECT_EQ(from_yaml.bind, "tcp://localhost:5555");
  MockRobot robot;
  ServerParams p = test::loopback_params();
  p.bind = "tcp://localhost:*";
  ServerThread st(robot, p);
  const std::string ep = st.endpoint();
  ASSERT_EQ(ep.rfind("tcp://127.0.0.1:", 0), 0u) << ep;
  // The client names it localhost too (connect resolves host names).
  RemoteRobot client(test::client_params("tcp://localhost:" + ep.substr(ep.rfind(':') + 1)));
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  FlangeTwist fV;
  fV.v_mm_s = Vec3(3, 0, 0);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);
  EXPECT_EQ(robot.last().v_mm_s, fV.v_mm_s);
}

TEST(RemoteServer, Ipv6LoopbackBindsAndServes) {
  std::ifstream if6("/proc/net/if_inet6");
  std::string line;
  bool lo6 = false;
  while (std::getline(if6, line)) lo6 = lo6 || line.rfind("00000000000000000000000000000001", 0) == 0;
  if (!lo6) GTEST_SKIP() << "SKIPPED: no IPv6 loopback address (::1) on this machine";
  MockRobot robot;
  ServerParams p = test::loopback_params();
  p.bind = "tcp://[::1]:*";
  ServerThread st(robot, p);
  ASSERT_EQ(st.endpoint().rfind("tcp://[::1]:", 0), 0u) << st.endpoint();
  zmq::context_t ctx;  // RemoteRobot's socket has IPv6 off; a raw REQ with it on
  zmq::socket_t s(ctx, zmq::socket_type::req);
  s.set(zmq::sockopt::ipv6, 1);
  s.set(zmq::sockopt::rcvtimeo, 2000);
  s.set(zmq::sockopt::linger, 0);
  s.connect(st.endpoint());
  Request q;
  q.type = MsgType::Read;
  q.seq = 3;
  ASSERT_TRUE(s.send(zmq::buffer(encode(q))));
  zmq::message_t msg;
  ASSERT_TRUE(s.recv(msg));
  const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
  ASSERT_TRUE(d.value) << d.message;
  EXPECT_EQ(d.value->status, RobotStatus::Ok);
  EXPECT_EQ(d.value->seq, 3u);
}

TEST(RemoteServer, ARobotWithoutKinematicsIsServedWithoutThem) {
  MockRobot robot;  // offers no ArmKinematics
  ServerThread st(robot, test::loopback_params());
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  EXPECT_EQ(client.arm_kinematics(), nullptr);  // the host then refuses a replay's dry run by name
  // Asked anyway (a client of another build): a Fault with the reason, nothing moved.
  zmq::context_t ctx;
  zmq::socket_t s = raw_req(ctx, st.endpoint());
  Request q;
  q.type = MsgType::Kinematics;
  q.kin_op = KinematicsOp::Forward;
  q.q_rad = {0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(s.send(zmq::buffer(encode(q))));
  zmq::message_t msg;
  ASSERT_TRUE(s.recv(msg));
  const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
  ASSERT_TRUE(d.value) << d.message;
  EXPECT_EQ(d.value->status, RobotStatus::Fault);
  EXPECT_NE(d.value->error.find("offers no arm kinematics"), std::string::npos) << d.value->error;
  EXPECT_EQ(robot.commands(), 0);
}
