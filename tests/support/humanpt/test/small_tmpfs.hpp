#pragma once
// A tiny tmpfs for tests of full-disk behaviour: a real file system that answers ENOSPC. Mounting needs
// root (or CAP_SYS_ADMIN); without it the test says SKIPPED with the reason.
#include <gtest/gtest.h>

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace humanpt::test {

class SmallTmpfs {
 public:
  /// Mounts a tmpfs of `size` (e.g. "64k") on a new folder under the test's temporary folder.
  explicit SmallTmpfs(const std::string& size = "64k") {
    dir_ = ::testing::TempDir() + "/humanpt_tmpfs_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++);
    std::filesystem::create_directories(dir_);
    const std::string opts = "size=" + size;
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) != 0) {
      why_ = "cannot mount a " + size + " tmpfs on " + dir_ + ": " + std::strerror(errno) +
             " (needs root or CAP_SYS_ADMIN)";
      std::filesystem::remove(dir_);
      return;
    }
    mounted_ = true;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why_not() const { return why_; }
  const std::string& dir() const { return dir_; }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  /// Fills the file system up (a file of zeros until ENOSPC), so that the next write fails at once.
  void fill() const {
    const std::string f = file("filler");
    FILE* p = std::fopen(f.c_str(), "w");
    if (!p) return;
    static const char zeros[4096] = {};
    while (std::fwrite(zeros, 1, sizeof zeros, p) == sizeof zeros && std::fflush(p) == 0) {
    }
    std::fclose(p);
  }
  /// Names of the files in the folder (to check that no temporary is left).
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    return out;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::string dir_, why_;
  bool mounted_ = false;
};

}  // namespace humanpt::test

/// GTEST_SKIP()s the current test when the tmpfs could not be mounted.
#define HUMANPT_REQUIRE_TMPFS(fs) \
  if (!(fs).mounted()) GTEST_SKIP() << (fs).why_not()
