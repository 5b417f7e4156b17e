// Peers that die: a killed client leaves the robot stopped by the server's watchdog; a killed server
// makes the client's calls return Fault (no crash, no hang beyond the timeout), and the client
// reconnects by itself when a new server comes up on the same endpoint.
#include "test_remote_client.hpp"
#include "test_remote_mock.hpp"

#include <gtest/gtest.h>
#include <zmq.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace humanpt;
using namespace humanpt::remote;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;

pid_t spawn(const std::vector<std::string>& args, const std::string& stderr_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen(stderr_file.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

void kill_and_reap(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A robot-server process hosting sim_robot on a loopback port of its own.
struct ServerProcess {
  fs::path dir;
  std::string endpoint, config, log;
  pid_t pid = -1;
  ServerProcess() {
    dir = fs::temp_directory_path() / ("humanpt_remote_proc_" + std::to_string(getpid()));
    fs::create_directories(dir);
    endpoint = "tcp://127.0.0.1:" + std::to_string(20000 + getpid() % 20000);
    config = (dir / "server.yaml").string();
    std::ofstream(config) << "plugins:\n  search_path: [" << HUMANPT_PLUGIN_DIR << "]\n  robot: sim_robot:puma762\n"
                          << "server:\n  bind: " << endpoint << "\n  watchdog_cycles: 5\n";
  }
  void start(int n) {
    log = (dir / ("server" + std::to_string(n) + ".log")).string();
    pid = spawn({kBin + "/humanpt", "robot-server", "--config", config}, log);
  }
  ~ServerProcess() {
    if (pid > 0) kill_and_reap(pid);
    fs::remove_all(dir);
  }
};

// Calls until Ok or the deadline (the server process needs a moment to load the plugin and bind).
bool read_within(RemoteRobot& c, RobotState& s, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end)
    if (c.read(s) == RobotStatus::Ok) return true;
  return false;
}

}  // namespace

TEST(RemoteProcess, KilledServerGivesFaultsThenTheClientReconnects) {
  ServerProcess server;
  server.start(1);
  RemoteRobot client(test::client_params(server.endpoint, 300));
  RobotState s;
  ASSERT_TRUE(read_within(client, s, 10)) << client.last_error() << "\n" << read_file(server.log);
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  ASSERT_EQ(client.command(FlangeTwist{}), RobotStatus::Ok);
  const auto reconnects_before = client.reconnects();

  kill_and_reap(server.pid);
  server.pid = -1;
  const auto t0 = Clock::now();
  EXPECT_EQ(client.read(s), RobotStatus::Fault);
  EXPECT_EQ(client.command(FlangeTwist{}), RobotStatus::Fault);
  const double faults_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_LE(faults_ms, 2 * 300 + 200);  // each call gives up after its timeout
  EXPECT_GE(client.reconnects(), reconnects_before + 2);
  EXPECT_NE(client.last_error().find(server.endpoint), std::string::npos) << client.last_error();

  server.start(2);
  ASSERT_TRUE(read_within(client, s, 10)) << client.last_error() << "\n" << read_file(server.log);
  EXPECT_TRUE(s.wTf.matrix().allFinite());
  EXPECT_EQ(client.start(), RobotStatus::Ok);
  EXPECT_EQ(client.command(FlangeTwist{}), RobotStatus::Ok);
}

TEST(RemoteProcess, KilledClientLeavesTheRobotStoppedByTheWatchdog) {
  test::MockRobot robot(0.01);
  test::ServerThread st(robot, test::loopback_params(5));  // 50 ms
  const std::string log = (fs::temp_directory_path() / ("humanpt_helper_" + std::to_string(getpid()))).string();
  const pid_t client = spawn({kBin + "/test_remote_client_helper", st.endpoint()}, log);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (robot.commands() < 20 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(robot.commands(), 20) << read_file(log);
  EXPECT_EQ(robot.stops(), 0);
  EXPECT_TRUE(robot.moving());
  kill_and_reap(client);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(robot.stops(), 1);
  EXPECT_FALSE(robot.moving());
  const int commands = robot.commands();
  // Consistent afterwards: no motion without commands, and a new client takes over.
  RemoteRobot next(test::client_params(st.endpoint()));
  RobotState a, b;
  ASSERT_EQ(next.read(a), RobotStatus::Ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(next.read(b), RobotStatus::Ok);
  EXPECT_TRUE(a.wTf.isApprox(b.wTf, 0));
  EXPECT_EQ(robot.commands(), commands);
  ASSERT_EQ(next.start(), RobotStatus::Ok);
  EXPECT_EQ(next.command(FlangeTwist{}), RobotStatus::Ok);
  std::remove(log.c_str());
}

TEST(RemoteProcess, KeygenWritesAPrivateSecretAndAPublicKey) {
  const fs::path dir = fs::temp_directory_path() / ("humanpt_keygen_" + std::to_string(getpid()));
  const pid_t pid = spawn({kBin + "/humanpt", "keygen", "--out", dir.string(), "--name", "cell"}, "/dev/null");
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  ASSERT_TRUE(fs::exists(dir / "cell.key"));
  ASSERT_TRUE(fs::exists(dir / "cell.pub"));
  EXPECT_EQ(fs::status(dir / "cell.key").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  EXPECT_NE(read_file((dir / "cell.pub").string()), read_file((dir / "cell.key").string()));
  fs::remove_all(dir);
}

TEST(RemoteProcess, ServerRefusesToBindAPublicAddressWithoutKeys) {
  ServerProcess server;
  std::ofstream(server.config) << "plugins:\n  search_path: [" << HUMANPT_PLUGIN_DIR
                               << "]\n  robot: sim_robot:puma762\nserver:\n  bind: tcp://0.0.0.0:5599\n";
  server.start(1);
  int status = 0;
  waitpid(server.pid, &status, 0);
  server.pid = -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = read_file(server.log);
  EXPECT_NE(err.find("server.bind"), std::string::npos) << err;
  EXPECT_NE(err.find("not a loopback address"), std::string::npos) << err;
}

TEST(RemoteProcess, ServerProcessSurvivesMultipartEmptyAndOversizedMessages) {
  // The message that used to end `humanpt robot-server` (exit 3, "Operation cannot be accomplished
  // in current state"), then the other kinds; the process must still serve afterwards.
  ServerProcess server;
  server.start(1);
  RemoteRobot client(test::client_params(server.endpoint, 300));
  RobotState s;
  ASSERT_TRUE(read_within(client, s, 10)) << client.last_error() << "\n" << read_file(server.log);
  zmq::context_t ctx;
  auto req = [&] {
    zmq::socket_t q(ctx, zmq::socket_type::req);
    q.set(zmq::sockopt::rcvtimeo, 1000);
    q.set(zmq::sockopt::linger, 0);
    q.connect(server.endpoint);
    return q;
  };
  Request cmd;
  cmd.type = MsgType::Command;
  cmd.twist.v_mm_s = Vec3(50, 0, 0);
  const auto bytes = encode(cmd);
  zmq::message_t msg;
  {
    auto q = req();
    ASSERT_TRUE(q.send(zmq::buffer(bytes), zmq::send_flags::sndmore));
    ASSERT_TRUE(q.send(zmq::buffer(bytes), zmq::send_flags::none));
    ASSERT_TRUE(q.recv(msg)) << read_file(server.log);
    const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
    ASSERT_TRUE(d.value) << d.message;
    EXPECT_EQ(d.value->status, RobotStatus::Fault);
    EXPECT_NE(d.value->error.find("a message of 2 frames"), std::string::npos) << d.value->error;
    ASSERT_TRUE(q.send(zmq::buffer(std::string())));  // empty
    ASSERT_TRUE(q.recv(msg));
  }
  {
    auto q = req();
    ASSERT_TRUE(q.send(zmq::buffer(std::vector<std::uint8_t>(5000, 0x48))));  // oversized: dropped
    EXPECT_FALSE(q.recv(msg));
  }
  int status = 0;
  ASSERT_EQ(waitpid(server.pid, &status, WNOHANG), 0) << "the server exited: " << read_file(server.log);
  RobotState a;  // sim_robot moves only on a command: the refused 50 mm/s one did not reach it
  ASSERT_EQ(client.read(a), RobotStatus::Ok) << client.last_error();
  EXPECT_EQ((a.wTf.translation() - s.wTf.translation()).norm(), 0.0);
  ASSERT_EQ(client.start(), RobotStatus::Ok) << client.last_error();
  ASSERT_EQ(client.command(FlangeTwist{}), RobotStatus::Ok) << client.last_error();
  EXPECT_NE(read_file(server.log).find("refused request"), std::string::npos) << read_file(server.log);
}
