// CURVE authentication on a server bound to 127.0.0.1 with server.require_auth: a client without keys
// and a client with a key not in allowed_clients get no reply (Fault after the timeout); a client
// with an allowed key is served.
#include "test_remote_mock.hpp"

#include <curve_keys.hpp>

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
