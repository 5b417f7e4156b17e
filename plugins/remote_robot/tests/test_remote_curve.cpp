// CURVE authentication on a server bound to 127.0.0.1 with server.require_auth: a client without keys
// and a client with a key not in allowed_clients get no reply (Fault after the timeout); a client
// with an allowed key is served.
#include "test_remote_client.hpp"
#include "test_remote_mock.hpp"

#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace humanpt;
using namespace humanpt::remote;
namespace fs = std::filesystem;

namespace {

struct Keys {
  fs::path dir;
  Keys() : dir(fs::temp_directory_path() / ("humanpt_curve_" + std::to_string(getpid()))) {
    write_keypair(generate_keypair(), dir.string(), "server");
    write_keypair(generate_keypair(), dir.string(), "client");
    write_keypair(generate_keypair(), dir.string(), "stranger");
  }
  ~Keys() { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

class RemoteCurve : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!curve_available()) GTEST_SKIP() << "SKIPPED: libzmq without CURVE (zmq_has(\"curve\") is false)";
  }
  ServerParams auth_params() const {
    ServerParams p = test::loopback_params();
    p.require_auth = true;
    p.secret_key_file = keys_.file("server.key");
    p.allowed_client_key_files = {keys_.file("client.pub")};
    return p;
  }
  RemoteParams client(const std::string& endpoint, const std::string& key) const {
    RemoteParams c = test::client_params(endpoint, 400);
    if (!key.empty()) c.secret_key_file = keys_.file(key + ".key"), c.server_key_file = keys_.file("server.pub");
    return c;
  }
  Keys keys_;
};

}  // namespace

TEST_F(RemoteCurve, ClientWithoutKeysIsRefused) {
  test::MockRobot robot;
  test::ServerThread st(robot, auth_params());
  RemoteRobot c(client(st.endpoint(), ""));
  EXPECT_EQ(c.start(), RobotStatus::Fault);
  EXPECT_NE(c.last_error().find("no reply from " + st.endpoint()), std::string::npos) << c.last_error();
  EXPECT_EQ(st.server().stats().requests, 0u);
}

TEST_F(RemoteCurve, ClientWithAnUnknownKeyIsRefusedByTheZapHandler) {
  test::MockRobot robot;
  test::ServerThread st(robot, auth_params());
  RemoteRobot c(client(st.endpoint(), "stranger"));
  EXPECT_EQ(c.start(), RobotStatus::Fault);
  EXPECT_EQ(st.server().stats().requests, 0u);
  EXPECT_GE(st.server().stats().refused_clients, 1u);
}

TEST_F(RemoteCurve, ClientWithAnAllowedKeyIsServed) {
  test::MockRobot robot;
  test::ServerThread st(robot, auth_params());
  RemoteRobot c(client(st.endpoint(), "client"));
  ASSERT_EQ(c.start(), RobotStatus::Ok) << c.last_error();
  FlangeTwist fV;
  fV.v_mm_s = Vec3(1e6, 0, 0);
  ASSERT_EQ(c.command(fV), RobotStatus::Ok);
  EXPECT_NEAR(robot.last().v_mm_s.norm(), 100.0, 1e-9);
  EXPECT_EQ(st.server().stats().refused_clients, 0u);
}

TEST_F(RemoteCurve, KeygenFilesAreZ85AndTheSecretIsPrivate) {
  const std::string secret = read_key_file(keys_.file("client.key"));
  EXPECT_EQ(secret.size(), 40u);
  EXPECT_EQ(public_from_secret(secret, "client.key"), read_key_file(keys_.file("client.pub")));
  const auto perms = fs::status(keys_.file("client.key")).permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  std::ofstream(keys_.file("bad.pub")) << "not a key\n";
  try {
    read_key_file(keys_.file("bad.pub"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(keys_.file("bad.pub")), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("40-character Z85"), std::string::npos) << e.what();
  }
}

TEST_F(RemoteCurve, ConfigAcceptsANonLoopbackBindOnlyWithKeys) {
  const std::string yaml = "server:\n  bind: tcp://0.0.0.0:5555\n  secret_key_file: " + keys_.file("server.key") +
                           "\n  allowed_clients: [" + keys_.file("client.pub") + "]\n";
  const ServerParams p = ServerParams::from_config(Config::from_string(yaml));
  EXPECT_EQ(p.allowed_client_key_files.size(), 1u);
  const std::string no_clients = "server:\n  bind: tcp://0.0.0.0:5555\n  secret_key_file: " + keys_.file("server.key") + "\n";
  EXPECT_THROW(ServerParams::from_config(Config::from_string(no_clients)), ConfigError);
}

TEST_F(RemoteCurve, ASecretKeyReadableByOthersIsRefusedWithItsPathAndMode) {
  const std::string key = keys_.file("server.key");
  const std::string yaml = "server:\n  bind: tcp://0.0.0.0:5555\n  secret_key_file: " + key + "\n  allowed_clients: [" +
                           keys_.file("client.pub") + "]\n";
  for (const auto& [mode, text] : {std::pair{fs::perms(0640), "0640"}, std::pair{fs::perms(0604), "0604"},
                                   std::pair{fs::perms(0644), "0644"}}) {
    fs::permissions(key, mode);
    try {
      ServerParams::from_config(Config::from_string(yaml));
      FAIL() << text << ": expected ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("key file " + key + ": mode " + text), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
    }
    test::MockRobot robot;
    EXPECT_THROW(RobotServer(robot, auth_params()), ConfigError) << text;
  }
  fs::permissions(key, fs::perms(0600));
  EXPECT_NO_THROW(ServerParams::from_config(Config::from_string(yaml)));
  // The client's secret key likewise; public keys may be read by anyone.
  fs::permissions(keys_.file("client.key"), fs::perms(0644));
  EXPECT_THROW(RemoteRobot(client("tcp://127.0.0.1:1", "client")), ConfigError);
  const std::string client_yaml = "remote:\n  secret_key_file: " + keys_.file("client.key") +
                                  "\n  server_key_file: " + keys_.file("server.pub") + "\n";
  EXPECT_THROW(RemoteParams::from_config(Config::from_string(client_yaml)), ConfigError);
  fs::permissions(keys_.file("client.key"), fs::perms(0600));
  EXPECT_NO_THROW(RemoteParams::from_config(Config::from_string(client_yaml)));
  EXPECT_EQ(fs::status(keys_.file("server.pub")).permissions() & fs::perms::others_read, fs::perms::others_read);
}

TEST_F(RemoteCurve, RefusedClientsAreLoggedAtABoundedRate) {
  test::MockRobot robot;
  test::LogLines log;
  std::uint64_t refused = 0;
  {
    test::ServerThread st(robot, auth_params(), log.sink());
    // libzmq does not retry a handshake the server refused; the client's new socket after each
    // timeout does: one refusal per call.
    RemoteParams quick = client(st.endpoint(), "stranger");
    quick.timeout_ms = quick.slow_timeout_ms = 100;
    RemoteRobot stranger(quick);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(stranger.start(), RobotStatus::Fault);
    refused = st.server().stats().refused_clients;
    EXPECT_EQ(log.count("robot-server: refused client"), 5u);
  }
  std::printf("stranger key, 20 calls: %llu refusals, %zu log lines\n", static_cast<unsigned long long>(refused),
              log.lines().size());
  EXPECT_GE(refused, 8u);
  EXPECT_EQ(robot.commands(), 0);
  // At shutdown the rest is summarised in one line.
  EXPECT_EQ(log.count("robot-server: refused client"), 5u);
  EXPECT_EQ(log.count(std::to_string(refused - 5) + " more refused clients"), 1u);
}

TEST_F(RemoteCurve, IpcEndpointsServeWithCurve) {
  const std::string path_ep = "ipc://" + keys_.file("server.sock");
  const std::string abstract_ep = "ipc://@humanpt_curve_" + std::to_string(getpid());
  for (const std::string& ep : {path_ep, abstract_ep}) {
    test::MockRobot robot;
    ServerParams p = auth_params();
    p.bind = ep;
    test::ServerThread st(robot, p);
    RemoteRobot stranger(client(ep, "stranger"));
    EXPECT_EQ(stranger.start(), RobotStatus::Fault) << ep;
    RemoteRobot c(client(ep, "client"));
    ASSERT_EQ(c.start(), RobotStatus::Ok) << ep << ": " << c.last_error();
    FlangeTwist fV;
    fV.v_mm_s = Vec3(2, 0, 0);
    ASSERT_EQ(c.command(fV), RobotStatus::Ok) << ep;
    EXPECT_EQ(robot.commands(), 1) << ep;
  }
}

TEST_F(RemoteCurve, KeygenThatCannotWriteSaysWhereAndWhy) {
  // A folder under a regular file cannot be created (whoever runs the test, root included).
  std::ofstream(keys_.file("plain")) << "x\n";
  const std::string dir = keys_.file("plain") + "/keys";
  try {
    write_keypair(generate_keypair(), dir, "cell");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("keygen: cannot create the folder " + dir), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Not a directory"), std::string::npos) << e.what();
  }
  // A key file name that is a folder: the rename over it fails, and no temporary file is left behind.
  fs::create_directories(keys_.dir / "busy.key");
  try {
    write_keypair(generate_keypair(), keys_.dir.string(), "busy");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + keys_.file("busy.key") + ": rename: "), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(keys_.file("busy.key.tmp")));
  EXPECT_FALSE(fs::exists(keys_.file("busy.pub")));  // the secret key failed first: nothing after it
}
