#pragma once
// The programs as a user runs them: start a process with its output in files, signal it, wait for it
// with a time limit, and read what it left (integration tests).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace humanpt::test {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// How a process ended: exit code, or the signal that killed it (then exit_code = -1).
struct Ended {
  int exit_code = -1;
  int term_signal = 0;
  std::string out, err;
  bool timed_out = false;
};

class Process {
 public:
  /// Starts argv[0] with stdout and stderr to files in `dir`.
  Process(const std::vector<std::string>& argv, const std::filesystem::path& dir, const std::string& tag = "proc")
      : out_(dir / (tag + ".out")), err_(dir / (tag + ".err")) {
    pid_ = fork();
    if (pid_ == 0) {
      if (!std::freopen(out_.c_str(), "w", stdout) || !std::freopen(err_.c_str(), "w", stderr)) _exit(126);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !done_) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
  }
  pid_t pid() const { return pid_; }
  void signal(int sig) const { kill(pid_, sig); }

  /// Waits until `ready()` is true or the process ends (false) or `timeout_s` passes (false).
  template <class F>
  bool wait_until(F&& ready, double timeout_s) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
      if (ready()) return true;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true, status_ = status;
        return ready();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  /// Waits for the end (SIGKILL after timeout_s, reported as timed_out).
  Ended wait(double timeout_s) {
    Ended e;
    if (!done_ && !wait_until([] { return false; }, timeout_s) && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
      done_ = true;
      e.timed_out = true;
    }
    if (WIFEXITED(status_)) e.exit_code = WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) e.term_signal = WTERMSIG(status_);
    e.out = read_text(out_);
    e.err = read_text(err_);
    return e;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
  std::filesystem::path out_, err_;
};

/// Runs to the end.
inline Ended run_process(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                         double timeout_s = 120, const std::string& tag = "proc") {
  Process p(argv, dir, tag);
  return p.wait(timeout_s);
}

/// What a shell command line printed (stdout and stderr together) and its exit code (-1 for a signal).
struct Shell {
  int code = -1;
  std::string out;
};
/// Runs `command_line` through the shell with stderr merged into stdout.
inline Shell run_shell(const std::string& command_line) {
  Shell r;
  FILE* p = popen((command_line + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = p ? pclose(p) : -1;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// Data lines of a recorded CSV (after the '#' comments and the header), and how many of them do
/// not have the header's field count (torn lines).
struct CsvCheck {
  int rows = 0, torn = 0;
  bool has_header = false;
};
inline CsvCheck check_csv(const std::filesystem::path& path) {
  CsvCheck c;
  std::stringstream ss(read_text(path));
  std::string line;
  long fields = -1;
  while (std::getline(ss, line)) {
    if (line.empty() || line[0] == '#') continue;
    const long n = static_cast<long>(std::count(line.begin(), line.end(), ',')) + 1;
    if (fields < 0) {
      fields = n, c.has_header = true;
      continue;
    }
    ++c.rows;
    if (n != fields) ++c.torn;
  }
  // A last line without its newline was cut while being written.
  const std::string all = read_text(path);
  if (!all.empty() && all.back() != '\n') ++c.torn;
  return c;
}

/// Lines of a text file equal to `what`.
inline int count_lines(const std::filesystem::path& path, const std::string& what) {
  std::stringstream ss(read_text(path));
  std::string line;
  int n = 0;
  while (std::getline(ss, line)) n += line == what;
  return n;
}

}  // namespace humanpt::test
