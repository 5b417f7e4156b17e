#pragma once
// ZeroMQ CURVE key files: one Z85 line (40 characters) per file, '#' lines are comments. A secret key
// file "NAME.key" (mode 0600) and its public key "NAME.pub" are written by `humanpt keygen`.
// Public API of remote_robot: `humanpt keygen` (apps/humanpt) writes key files with it.
#include <string>

namespace humanpt::remote {

struct KeyPair {
  std::string public_z85, secret_z85;
};

/// A fresh key pair (zmq_curve_keypair). @throws std::runtime_error when libzmq lacks CURVE.
KeyPair generate_keypair();
/// Reads one Z85 key. @throws ConfigError "key file F: ..." when unreadable or not a 40-char Z85 key.
std::string read_key_file(const std::string& path);
/// read_key_file for a secret key, refused first (as ssh refuses a private key) when the file's mode
/// gives group or others any access. @throws ConfigError "key file F: mode 0644 ..." naming the mode.
std::string read_secret_key_file(const std::string& path);
/// The public key of a Z85 secret key (zmq_curve_public). @throws ConfigError on a bad key.
std::string public_from_secret(const std::string& secret_z85, const std::string& path);
/// Writes DIR/NAME.key (0600) and DIR/NAME.pub, each to a temporary name renamed when complete.
/// @throws InputError naming the file and the OS reason when a file cannot be written.
void write_keypair(const KeyPair& keys, const std::string& dir, const std::string& name);
/// True when libzmq was built with CURVE (zmq_has("curve")).
bool curve_available();

}  // namespace humanpt::remote
