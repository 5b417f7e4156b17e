#include "curve_keys.hpp"

#include <humanpt/errors.hpp>

#include <zmq.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>

namespace humanpt::remote {

bool curve_available() { return zmq_has("curve") != 0; }

KeyPair generate_keypair() {
  char pub[41] = {}, sec[41] = {};
  if (zmq_curve_keypair(pub, sec) != 0)
    throw std::runtime_error(std::string("zmq_curve_keypair failed (libzmq without CURVE?): ") + zmq_strerror(zmq_errno()));
  return {pub, sec};
}

std::string read_key_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("key file " + path + ": cannot be read");
  std::string line, key;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    key = line;
    break;
  }
  std::uint8_t raw[32];
  if (key.size() != 40 || zmq_z85_decode(raw, key.c_str()) == nullptr)
    throw ConfigError("key file " + path + ": expected one 40-character Z85 CURVE key (from humanpt keygen)");
  return key;
}

std::string public_from_secret(const std::string& secret_z85, const std::string& path) {
  char pub[41] = {};
  if (zmq_curve_public(pub, secret_z85.c_str()) != 0)
    throw ConfigError("key file " + path + ": not a valid CURVE secret key");
  return pub;
}

void write_keypair(const KeyPair& keys, const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  const std::string sec = dir + "/" + name + ".key", pub = dir + "/" + name + ".pub";
  auto write = [](const std::string& file, const std::string& text, mode_t mode) {
    // The mode is set on the empty file, before the key is in it.
    if (!std::ofstream(file, std::ios::trunc) || ::chmod(file.c_str(), mode) != 0)
      throw InputError("keygen: cannot write " + file);
    std::ofstream out(file, std::ios::trunc);
    if (!out) throw InputError("keygen: cannot write " + file);
    out << text;
    out.close();
    if (!out || ::chmod(file.c_str(), mode) != 0) throw InputError("keygen: cannot write " + file);
  };
  write(sec, "# HumanPT CURVE secret key: keep private\n" + keys.secret_z85 + "\n", 0600);
  write(pub, "# HumanPT CURVE public key\n" + keys.public_z85 + "\n", 0644);
}

}  // namespace humanpt::remote
