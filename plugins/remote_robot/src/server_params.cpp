// The `server` section, strictly: an unsafe combination is refused before anything is bound.
#include <humanpt/remote/curve_keys.hpp>
#include <humanpt/remote/robot_server.hpp>

#include <humanpt/config.hpp>

#include <regex>

namespace humanpt::remote {

bool is_loopback(const std::string& e) {
  // inproc:// reaches only threads of this process. ipc:// is not loopback in this sense: any local
  // process can connect to it (an abstract socket has no file permissions at all), as on the network.
  if (e.rfind("inproc://", 0) == 0) return true;
  // tcp://HOST:PORT with HOST a numeric 127.x.x.x, localhost, [::1] or the loopback interface "lo".
  static const std::regex tcp(R"(tcp://(127\.\d{1,3}\.\d{1,3}\.\d{1,3}|localhost|\[::1\]|lo):(\d+|\*))");
  return std::regex_match(e, tcp);
}

std::string bind_address(const std::string& e) {
  static const std::string localhost = "tcp://localhost:";
  if (e.rfind(localhost, 0) == 0) return "tcp://127.0.0.1:" + e.substr(localhost.size());
  return e;
}

ServerParams ServerParams::from_config(const Config& config) {
  ServerParams p;
  const ConfigNode s = config.section("server");
  if (!s.defined()) return p;
  s.check_keys({"bind", "max_linear_mm_s", "max_angular_deg_s", "watchdog_cycles", "require_auth", "secret_key_file",
                "allowed_clients"});
  p.bind = s.get<std::string>("bind", p.bind);
  if (p.bind.find("://") == std::string::npos)
    s.child("bind").fail("expected a ZeroMQ endpoint such as tcp://127.0.0.1:5555, got \"" + p.bind + "\"");
  p.max_linear_mm_s = s.get<double>("max_linear_mm_s", p.max_linear_mm_s);
  if (!(p.max_linear_mm_s > 0)) s.child("max_linear_mm_s").fail("expected > 0 mm/s");
  p.max_angular_deg_s = s.get<double>("max_angular_deg_s", p.max_angular_deg_s);
  if (!(p.max_angular_deg_s > 0)) s.child("max_angular_deg_s").fail("expected > 0 deg/s");
  p.watchdog_cycles = s.get<int>("watchdog_cycles", p.watchdog_cycles);
  if (p.watchdog_cycles < 1) s.child("watchdog_cycles").fail("expected >= 1 cycle");
  p.require_auth = s.get<bool>("require_auth", p.require_auth);
  if (s.has("secret_key_file")) p.secret_key_file = config.resolve_path(s.require<std::string>("secret_key_file"));
  if (s.has("allowed_clients"))
    for (const auto& f : s.require<std::vector<std::string>>("allowed_clients"))
      p.allowed_client_key_files.push_back(config.resolve_path(f));
  const bool keys = !p.secret_key_file.empty();
  if (!is_loopback(p.bind) && !keys)
    s.child("bind").fail("\"" + p.bind + "\" is not a loopback address: set server.secret_key_file and "
                         "server.allowed_clients (CURVE authentication, see docs/remote.md)");
  if (p.require_auth && !keys) s.child("require_auth").fail("true needs server.secret_key_file and allowed_clients");
  if (keys && p.allowed_client_key_files.empty())
    s.child("secret_key_file").fail("CURVE is on but server.allowed_clients is empty: every client would be refused");
  if (!keys && !p.allowed_client_key_files.empty())
    s.child("allowed_clients").fail("needs server.secret_key_file");
  if (keys && !curve_available())
    s.child("secret_key_file").fail("this libzmq has no CURVE support (zmq_has(\"curve\") is false)");
  // Read now, so that a bad key file stops the start-up with its name.
  if (keys) read_secret_key_file(p.secret_key_file);
  for (const auto& f : p.allowed_client_key_files) read_key_file(f);
  return p;
}

}  // namespace humanpt::remote
