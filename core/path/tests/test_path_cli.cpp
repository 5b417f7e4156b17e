// `humanpt path` as a user runs it, with bad options, a bad states.csv and a full disk. Paths come from
// CMake (HUMANPT_BIN); the full-disk case mounts a 64 kB tmpfs (SKIPPED when mounting is not allowed).
#include <humanpt/report/recorder.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include "synthetic.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace humanpt;

namespace {

struct CmdResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

CmdResult run(const std::string& args) {
  CmdResult r;
  FILE* p = popen((std::string(HUMANPT_BIN) + " path " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class PathCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("humanpt_path_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A recorded-like trapezium written by the real recorder: the file `humanpt run` writes.
    const path::RawPath raw = path::test::recorded_like_trapezium(7);
    report::StateRecorder rec(file("states.csv"), false, "test");
    for (std::size_t i = 0; i < raw.p_mm.size(); ++i) {
      Pose pose = Pose::Identity();
      pose.linear() = raw.q[i].toRotationMatrix();
      pose.translation() = raw.p_mm[i];
      report::RecordRow row;
      row.t_s = 0.28 * double(i);
      row.cycle = i;
      row.flags = "ok";
      row.X_WG = to_state(pose);
      rec.append(row);
    }
    rec.close();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string base() const {
    return "--in " + file("states.csv") + " --out " + dir_.string() + " --val2 " + file("SEAM.PG") +
           " --urscript " + file("seam.script");
  }
  fs::path dir_;
};

}  // namespace

TEST_F(PathCli, GoodRecordingWritesFinitePrograms) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  const CmdResult r = run(base());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "wrote " + file("path.csv"))) << r.out;
  for (const char* f : {"path.csv", "SEAM.PG", "seam.script", "path_segments.json", "path.png", "path.csv-metadata.json"}) {
    std::ifstream in(file(f));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_FALSE(contains(text, "nan") || contains(text, "inf")) << f;
  }
}

// Every one of these exited 0 and wrote a program with -nan locations or "SPEED nan".
TEST_F(PathCli, NonFiniteOrOutOfRangeOptionsAreRefusedByName) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  const struct { const char* option; const char* value; const char* expected; } cases[] = {
      {"--smooth-mm", "-1", "expected a number in [0, 10000], got '-1'"},
      {"--smooth-mm", "nan", "expected a number in [0, 10000], got 'nan'"},
      {"--speed-mm-s", "nan", "expected a number in [0.1, 2000], got 'nan'"},
      {"--speed-mm-s", "inf", "expected a number in [0.1, 2000], got 'inf'"},
      {"--corner-deg", "-5", "expected a number in (0, 180], got '-5'"},
      {"--corner-deg", "nan", "expected a number in (0, 180], got 'nan'"},
      {"--outlier-mm", "nan", "expected a number in (0, 10000], got 'nan'"},
      {"--spacing-mm", "0", "expected a number in (0, 10000], got '0'"},
      {"--tolerance-mm", "1e400", "expected a number in (0, 1000], got '1e400'"},
  };
  for (const auto& c : cases) {
    const CmdResult r = run(base() + " " + c.option + " " + c.value);
    EXPECT_EQ(r.exit_code, 2) << "a usage error: " << c.option << " " << c.value << ": " << r.out;
    EXPECT_TRUE(contains(r.out, c.option)) << r.out;
    EXPECT_TRUE(contains(r.out, c.expected)) << r.out;
    EXPECT_FALSE(fs::exists(file("SEAM.PG"))) << c.option << " " << c.value;
  }
}

TEST_F(PathCli, HugeValueInStatesIsRefusedAtItsLine) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  // Line 10 of the file (the header, then data): its y_mm becomes 1e308.
  std::ifstream in(file("states.csv"));
  std::string text, line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (no == 10) {  // t_s,cycle,n_sources,flags,x_mm,y_mm,...: the 6th field
      std::size_t from = 0;
      for (int k = 0; k < 5; ++k) from = line.find(',', from) + 1;
      line.replace(from, line.find(',', from) - from, "1e308");
    }
    text += line + "\n";
  }
  std::ofstream(file("states.csv")) << text;
  const CmdResult r = run(base());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, file("states.csv") + ":10: column 'y_mm': expected a number in [-1000000, 1000000], got '1e308'"))
      << r.out;
  EXPECT_FALSE(fs::exists(file("SEAM.PG")));
  EXPECT_FALSE(contains(r.out, "wrote"));
}

// On a full disk the program said "wrote SEAM.PG" for a file of 0 bytes and exited 0.
TEST_F(PathCli, FullDiskFailsWithThePathAndTheReasonAndLeavesNoFile) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  test::SmallTmpfs disk("64k");
  HUMANPT_REQUIRE_TMPFS(disk);
  disk.fill();
  const std::string prog = disk.file("SEAM.PG");
  const CmdResult r = run("--in " + file("states.csv") + " --out " + dir_.string() + " --val2 " + prog);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, prog + ": cannot write: No space left on device")) << r.out;
  EXPECT_TRUE(contains(r.out, "wrote " + file("path.csv"))) << "the files that were written say so: " << r.out;
  EXPECT_FALSE(contains(r.out, prog + "\n")) << "SEAM.PG is not listed as written: " << r.out;
  EXPECT_EQ(disk.files(), std::vector<std::string>{"filler"}) << "no partial program and no temporary";
  // And when the first output is on the full disk, nothing says "wrote".
  const CmdResult first = run("--in " + file("states.csv") + " --out " + fs::path(disk.file("path.csv")).parent_path().string());
  EXPECT_EQ(first.exit_code, 1) << first.out;
  // The sidecar is written first: a path.csv never exists without what its columns mean.
  EXPECT_TRUE(contains(first.out, disk.file("path.csv-metadata.json") + ": cannot write: No space left on device"))
      << first.out;
  EXPECT_FALSE(contains(first.out, "wrote")) << first.out;
  EXPECT_EQ(disk.files(), std::vector<std::string>{"filler"});
}

TEST_F(PathCli, OutIsAFolderAndTheInputMayBePositional) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  const CmdResult old = run("--in " + file("states.csv") + " --out " + file("path.csv"));
  EXPECT_EQ(old.exit_code, 2) << old.out;
  EXPECT_TRUE(contains(old.out, "--out is the output folder (it gets path.csv)")) << old.out;
  EXPECT_FALSE(fs::exists(file("path.csv")));
  const CmdResult r = run(file("states.csv"));  // positional, --out defaults to the input's folder
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"path.csv", "path_segments.json", "path.png"}) EXPECT_TRUE(fs::exists(file(f))) << f;
}

TEST_F(PathCli, UrScriptOptionsReachTheProgramAndBadOnesAreRefused) {
  if (!fs::exists(HUMANPT_BIN)) GTEST_SKIP() << HUMANPT_BIN << " not built";
  const CmdResult r = run(base() + " --ur-base 1000,-500,200,90,0,0 --tcp 0,0,300,0,90,0 --accel-mm-s2 500");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(file("seam.script"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "set_tcp(p[0.0000000, 0.0000000, 0.3000000, 0.0000000, 1.5707963, 0.0000000])")) << text;
  EXPECT_TRUE(contains(text, "^B T_W = [1000.000, -500.000, 200.000 mm, 90.0000")) << text;
  EXPECT_TRUE(contains(text, "a=0.5000, v=0.0200")) << text;
  fs::remove(file("seam.script"));
  const struct { const char* args; int code; const char* expected; } bad[] = {
      {"--ur-base 1,2,3", 2, "--ur-base"},
      {"--ur-base 0,0,nan,0,0,0", 2, "got 'nan'"},
      {"--tcp 0,0,inf,0,0,0", 2, "got 'inf'"},
      {"--tcp 0,0,300,0,400,0", 1, "write_urscript: tcp pitch_deg: expected a number in [-360, 360], got 400"},
      {"--accel-mm-s2 nan", 2, "--accel-mm-s2"},
  };
  for (const auto& c : bad) {
    const CmdResult b = run(base() + " " + c.args);
    EXPECT_EQ(b.exit_code, c.code) << c.args << ": " << b.out;
    EXPECT_TRUE(contains(b.out, c.expected)) << c.args << ": " << b.out;
    EXPECT_FALSE(fs::exists(file("seam.script"))) << c.args;
  }
}
