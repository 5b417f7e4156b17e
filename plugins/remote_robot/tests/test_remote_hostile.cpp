// Whatever a socket can deliver to the server, through real sockets: multipart, empty, oversized,
// malformed envelopes, raw TCP bytes and floods. Each is answered or dropped; the server goes on
// serving the real client, no garbage moves the robot, and the refusals are logged at a bounded rate.
#include "test_remote_client.hpp"
#include "test_remote_mock.hpp"

#include <gtest/gtest.h>
#include <zmq.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <random>
#include <sys/socket.h>
#include <unistd.h>

using namespace humanpt;
using namespace humanpt::remote;
using humanpt::test::LogLines;
using humanpt::test::MockRobot;
using humanpt::test::ServerThread;
using Clock = std::chrono::steady_clock;

namespace {

// A raw client socket: REQ (sends the empty delimiter itself) or DEALER (the test builds the envelope).
zmq::socket_t peer(zmq::context_t& ctx, zmq::socket_type type, const std::string& endpoint, int timeout_ms = 2000) {
  zmq::socket_t s(ctx, type);
  s.set(zmq::sockopt::rcvtimeo, timeout_ms);
  s.set(zmq::sockopt::sndtimeo, timeout_ms);
  s.set(zmq::sockopt::linger, 0);
  s.connect(endpoint);
  return s;
}

std::vector<std::uint8_t> command_bytes(double vx_mm_s) {
  Request q;
  q.type = MsgType::Command;
  q.seq = 7;
  q.twist.v_mm_s = Vec3(vx_mm_s, 0, 0);
  return encode(q);
}

// The reply to a refused message: Fault, type stop, seq 0, and the reason.
void expect_refusal(zmq::message_t& msg, const std::string& reason) {
  const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
  ASSERT_TRUE(d.value) << d.message;
  EXPECT_EQ(d.value->status, RobotStatus::Fault);
  EXPECT_EQ(d.value->type, MsgType::Stop);
  EXPECT_EQ(d.value->seq, 0u);
  EXPECT_NE(d.value->error.find(reason), std::string::npos) << d.value->error;
}

// The real client still gets through: start, a command that reaches the robot, a read.
void expect_served(const std::string& endpoint, MockRobot& robot) {
  RemoteRobot client(test::client_params(endpoint));
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  const int before = robot.commands();
  FlangeTwist fV;
  fV.v_mm_s = Vec3(5, 0, 0);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok) << client.last_error();
  EXPECT_EQ(robot.commands(), before + 1);
  EXPECT_EQ(robot.last().v_mm_s, fV.v_mm_s);
  RobotState s;
  EXPECT_EQ(client.read(s), RobotStatus::Ok) << client.last_error();
}

}  // namespace

TEST(RemoteHostile, MultipartRequestsAreAnsweredOnceAndMoveNothing) {
  MockRobot robot;
  LogLines log;
  ServerThread st(robot, test::loopback_params(), log.sink());
  zmq::context_t ctx;
  auto s = peer(ctx, zmq::socket_type::req, st.endpoint());
  for (const int frames : {2, 3, 100}) {
    const auto cmd = command_bytes(50);  // a valid command in every frame: still not one request
    for (int k = 0; k < frames; ++k)
      ASSERT_TRUE(s.send(zmq::buffer(cmd), k + 1 < frames ? zmq::send_flags::sndmore : zmq::send_flags::none));
    zmq::message_t msg;
    ASSERT_TRUE(s.recv(msg)) << frames << " frames: no reply";
    EXPECT_FALSE(msg.more());
    expect_refusal(msg, "a message of " + std::to_string(frames) + " frames (" + std::to_string(frames * cmd.size()) +
                            " bytes): expected one frame");
  }
  EXPECT_EQ(robot.commands(), 0);
  EXPECT_EQ(st.server().stats().bad_requests, 3u);
  EXPECT_EQ(st.server().stats().socket_resets, 0u);
  expect_served(st.endpoint(), robot);
  EXPECT_EQ(log.count("refused request"), 3u);
}

TEST(RemoteHostile, EmptyAndShortMessagesAreRefusedWithTheReason) {
  MockRobot robot;
  ServerThread st(robot, test::loopback_params());
  zmq::context_t ctx;
  auto s = peer(ctx, zmq::socket_type::req, st.endpoint());
  zmq::message_t msg;
  ASSERT_TRUE(s.send(zmq::buffer(std::string())));
  ASSERT_TRUE(s.recv(msg));
  expect_refusal(msg, "message of 0 bytes, expected a 16-byte header");
  ASSERT_TRUE(s.send(zmq::buffer(std::string("HPTR"))));
  ASSERT_TRUE(s.recv(msg));
  expect_refusal(msg, "message of 4 bytes");
  // Two empty frames: a multipart message, refused as such.
  ASSERT_TRUE(s.send(zmq::buffer(std::string()), zmq::send_flags::sndmore));
  ASSERT_TRUE(s.send(zmq::buffer(std::string())));
  ASSERT_TRUE(s.recv(msg));
  expect_refusal(msg, "a message of 2 frames (0 bytes)");
  EXPECT_EQ(robot.commands(), 0);
  expect_served(st.endpoint(), robot);
}

TEST(RemoteHostile, AnOversizedFrameIsDroppedWithItsConnection) {
  MockRobot robot;
  ServerThread st(robot, test::loopback_params());
  zmq::context_t ctx;
  auto s = peer(ctx, zmq::socket_type::req, st.endpoint(), 300);
  // A command whose length field and bytes are one past the largest frame libzmq accepts (2064 bytes).
  std::vector<std::uint8_t> big(kHeaderBytes + kMaxPayloadBytes + 1, 0);
  const auto cmd = command_bytes(50);
  std::copy(cmd.begin(), cmd.begin() + kHeaderBytes, big.begin());
  ASSERT_TRUE(s.send(zmq::buffer(big)));
  zmq::message_t msg;
  EXPECT_FALSE(s.recv(msg));  // libzmq closed the connection: no reply, and nothing decoded
  EXPECT_EQ(st.server().stats().requests, 0u);
  EXPECT_EQ(st.server().stats().bad_requests, 0u);
  EXPECT_EQ(robot.commands(), 0);
  expect_served(st.endpoint(), robot);
}

TEST(RemoteHostile, MalformedEnvelopesAndRawTcpBytesAreDropped) {
  MockRobot robot;
  ServerThread st(robot, test::loopback_params());
  zmq::context_t ctx;
  {  // DEALER without the empty delimiter frame: REP discards it
    auto d = peer(ctx, zmq::socket_type::dealer, st.endpoint(), 200);
    const auto cmd = command_bytes(50);
    ASSERT_TRUE(d.send(zmq::buffer(cmd)));
    zmq::message_t msg;
    EXPECT_FALSE(d.recv(msg));
  }
  // Raw bytes on the TCP port: random, then a ZMTP greeting with a wrong version, then a half greeting.
  const std::string ep = st.endpoint();  // tcp://127.0.0.1:PORT
  const int port = std::stoi(ep.substr(ep.rfind(':') + 1));
  std::mt19937 rng(11);
  std::vector<std::vector<std::uint8_t>> payloads(3);
  for (int i = 0; i < 4096; ++i) payloads[0].push_back(static_cast<std::uint8_t>(rng()));
  payloads[1] = {0xFF, 0, 0, 0, 0, 0, 0, 0, 1, 0x7F, 9, 9};
  payloads[2] = {0xFF, 0, 0};
  for (const auto& bytes : payloads) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    (void)::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::close(fd);
  }
  EXPECT_EQ(st.server().stats().requests, 0u);
  EXPECT_EQ(robot.commands(), 0);
  expect_served(st.endpoint(), robot);
}

TEST(RemoteHostile, AFloodFromManyPeersMovesNothingAndTheClientIsStillServed) {
  MockRobot robot(0.01);
  LogLines log;
  ServerThread st(robot, test::loopback_params(), log.sink());
  constexpr int kPeers = 4, kEach = 2000;
  std::atomic<bool> go{false}, done{false};
  std::vector<std::thread> flooders;
  for (int p = 0; p < kPeers; ++p)
    flooders.emplace_back([&, p] {
      zmq::context_t ctx;
      auto d = peer(ctx, zmq::socket_type::dealer, st.endpoint());
      d.set(zmq::sockopt::sndhwm, 0);  // queue all of them; replies are never read
      while (!go) std::this_thread::yield();
      for (int k = 0; k < kEach; ++k) {
        // Alternating kinds of garbage, each in a well-formed envelope so that REP must answer it.
        std::vector<std::uint8_t> g = command_bytes(1e3);
        if (k % 3 == 0) g[4] = 9;           // wrong version
        if (k % 3 == 1) g.resize(10);       // truncated
        if (k % 3 == 2) g[12] = 47;         // length field beyond the data
        d.send(zmq::buffer(std::string()), zmq::send_flags::sndmore);
        d.send(zmq::buffer(g), zmq::send_flags::none);
      }
      while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // connected until all served
    });
  go = true;
  // Meanwhile the real client runs its loop: every call answered within its timeout.
  RemoteRobot client(test::client_params(st.endpoint(), 1000));
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  FlangeTwist fV;
  fV.v_mm_s = Vec3(5, 0, 0);
  int ok = 0;
  double worst_ms = 0;
  for (int k = 0; k < 50; ++k) {
    RobotState s;
    const auto t0 = Clock::now();
    ok += client.read(s) == RobotStatus::Ok;
    ok += client.command(fV) == RobotStatus::Ok;
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (st.server().stats().bad_requests < kPeers * kEach && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  done = true;
  for (auto& t : flooders) t.join();
  std::printf("flood of %d garbage messages from %d peers: client %d/100 calls Ok, worst read+command %.1f ms, "
              "server refused %llu\n", kPeers * kEach, kPeers, ok, worst_ms,
              static_cast<unsigned long long>(st.server().stats().bad_requests));
  EXPECT_EQ(ok, 100);
  EXPECT_EQ(robot.commands(), 50);          // the client's, and none from the flood
  EXPECT_EQ(robot.last().v_mm_s, fV.v_mm_s);
  EXPECT_EQ(st.server().stats().bad_requests, static_cast<std::uint64_t>(kPeers * kEach));
  EXPECT_EQ(st.server().stats().socket_resets, 0u);
  // 8000 refusals, 5 lines in full (the summary comes every 10 s, so none yet).
  EXPECT_EQ(log.count("refused request"), 5u);
}

TEST(RemoteHostile, GarbageDoesNotFeedTheWatchdog) {
  MockRobot robot(0.01);
  ServerThread st(robot, test::loopback_params(5));  // 50 ms
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  FlangeTwist fV;
  fV.v_mm_s = Vec3(20, 0, 0);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);
  ASSERT_TRUE(robot.moving());
  const auto t_command = Clock::now();
  zmq::context_t ctx;
  auto s = peer(ctx, zmq::socket_type::req, st.endpoint());
  while (Clock::now() - t_command < std::chrono::milliseconds(300)) {  // garbage, answered, every 2 ms
    ASSERT_TRUE(s.send(zmq::buffer(std::string("not a request"))));
    zmq::message_t msg;
    ASSERT_TRUE(s.recv(msg));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(robot.stops(), 1);
  EXPECT_FALSE(robot.moving());
  const double after_ms = std::chrono::duration<double, std::milli>(robot.stop_time() - t_command).count();
  EXPECT_GE(after_ms, 50.0 - 1);
  EXPECT_LE(after_ms, 50.0 + 40);
  EXPECT_EQ(robot.commands(), 1);
}

TEST(RemoteHostile, RefusalsAreLoggedFiveInFullThenSummarised) {
  using C = RateLimitedLog::Clock;
  std::vector<std::string> lines;
  RateLimitedLog log("srv: ", "refused clients", 5, 10.0, [&](const std::string& l) { lines.push_back(l); });
  const C::time_point t0{};
  for (int k = 0; k < 100; ++k) log.event("client " + std::to_string(k), t0 + std::chrono::milliseconds(10 * k));
  ASSERT_EQ(lines.size(), 5u);  // 100 events in 1 s
  EXPECT_EQ(lines[0], "srv: client 0");
  EXPECT_EQ(lines[4], "srv: client 4");
  log.tick(t0 + std::chrono::seconds(5));
  EXPECT_EQ(lines.size(), 5u);  // not due yet: 10 s after the fifth line
  log.tick(t0 + std::chrono::milliseconds(10040));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_NE(lines[5].find("srv: 95 more refused clients in the last 10.0 s"), std::string::npos) << lines[5];
  EXPECT_NE(lines[5].find("last: client 99"), std::string::npos) << lines[5];
  log.tick(t0 + std::chrono::seconds(30));
  EXPECT_EQ(lines.size(), 6u);  // nothing counted, nothing to say
  // After a quiet interval a new incident is logged in full again.
  log.event("client again", t0 + std::chrono::seconds(40));
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[6], "srv: client again");
  EXPECT_EQ(log.events(), 101u);
  // flush() says what is still counted at shutdown.
  for (int k = 0; k < 10; ++k) log.event("late " + std::to_string(k), t0 + std::chrono::seconds(41));
  EXPECT_EQ(lines.size(), 11u);  // 4 more in full, 6 counted
  log.flush(t0 + std::chrono::seconds(42));
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_NE(lines[11].find("6 more refused clients"), std::string::npos) << lines[11];
}
