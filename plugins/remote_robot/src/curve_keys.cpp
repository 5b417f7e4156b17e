#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/errors.hpp>

#include <zmq.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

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

std::string read_secret_key_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ConfigError("key file " + path + ": cannot be read: " + std::strerror(errno));
  if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw ConfigError("key file " + path + ": mode " + mode +
                      " gives group or others access to this secret key; it must be private: chmod 600 " + path);
  }
  return read_key_file(path);
}

std::string public_from_secret(const std::string& secret_z85, const std::string& path) {
  char pub[41] = {};
  if (zmq_curve_public(pub, secret_z85.c_str()) != 0)
    throw ConfigError("key file " + path + ": not a valid CURVE secret key");
  return pub;
}

namespace {

// DIR/FILE written as FILE.tmp (created with its final mode, so the key is never readable by others),
// then renamed over FILE once every byte is written and closed.
void write_file(const std::string& file, const std::string& text, mode_t mode) {
  const std::string tmp = file + ".tmp";
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError("keygen: cannot write " + file + ": " + what + ": " + reason);
  };
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) fail("open");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      errno = n == 0 ? EIO : e;
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, mode) != 0) {  // the umask may have taken bits of `mode` away: set it exactly
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("chmod");
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("fsync");
  }
  if (::close(fd) != 0) fail("close");
  if (::rename(tmp.c_str(), file.c_str()) != 0) fail("rename");
}

}  // namespace

void write_keypair(const KeyPair& keys, const std::string& dir, const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("keygen: cannot create the folder " + dir + ": " + ec.message());
  write_file(dir + "/" + name + ".key", "# HumanPT CURVE secret key: keep private\n" + keys.secret_z85 + "\n", 0600);
  write_file(dir + "/" + name + ".pub", "# HumanPT CURVE public key\n" + keys.public_z85 + "\n", 0644);
}

}  // namespace humanpt::remote
