// The command line as a user meets it: --version, a mistyped command, usage errors mapped to exit 2,
// keygen refusing to replace a key pair.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {
const std::string kBin = std::string(HUMANPT_BIN_DIR) + "/humanpt";
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Cli, VersionNamesTheVersionAndTheGitRevision) {
  const auto e = run_process({kBin, "--version"}, fresh_dir("version"), 30);
  EXPECT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("humanpt 0."), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("(git "), std::string::npos) << e.out;
}

TEST(Cli, AMistypedCommandSuggestsTheNearestAndExits2) {
  const auto e = run_process({kBin, "rnu", "--config", "x.yaml"}, fresh_dir("rnu"), 30);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("unknown command 'rnu' (did you mean 'run'?)"), std::string::npos) << e.err;
  const auto far = run_process({kBin, "teleport"}, fresh_dir("far"), 30);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  EXPECT_NE(far.err.find("calibrate-tip"), std::string::npos) << far.err;  // the list of commands
}

TEST(Cli, AMistypedOptionSuggestsTheNearestOfThatCommand) {
  const auto e = run_process({kBin, "detect", "--confg", "x.yaml"}, fresh_dir("confg"), 30);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("unknown option --confg (did you mean --config?)"), std::string::npos) << e.err;
  // An option of another command is not suggested for this one; a far word gets no suggestion.
  const auto p = run_process({kBin, "path", "x.csv", "--smoth-mm", "3"}, fresh_dir("smoth"), 30);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("(did you mean --smooth-mm?)"), std::string::npos) << p.err;
  const auto c = run_process({kBin, "calibrate-camera", "--bord", "chessboard"}, fresh_dir("bord"), 30);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("(did you mean --board?)"), std::string::npos) << c.err;
  const auto far = run_process({kBin, "detect", "--config", "x.yaml", "--teleport"}, fresh_dir("tele"), 30);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("unknown option --teleport"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(Cli, UsageErrorsExit2) {
  const auto missing = run_process({kBin, "run"}, fresh_dir("usage"), 30);  // --config is required
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("--config"), std::string::npos) << missing.err;
  const auto unknown = run_process({kBin, "run", "--config", "x.yaml", "--frobnicate"}, fresh_dir("usage2"), 30);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
}

TEST(Cli, KeygenRefusesToReplaceAKeyPairWithoutForce) {
  const fs::path dir = fresh_dir("keygen");
  const auto first = run_process({kBin, "keygen", "--out", (dir / "keys/").string()}, dir, 30);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(first.out.find("//"), std::string::npos) << first.out;  // no "keys//humanpt.key"
  const std::string secret = read_text(dir / "keys" / "humanpt.key");
  const auto again = run_process({kBin, "keygen", "--out", (dir / "keys").string()}, dir, 30);
  EXPECT_EQ(again.exit_code, 4);
  EXPECT_NE(again.err.find("humanpt.key exists"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(dir / "keys" / "humanpt.key"), secret);  // untouched
  const auto forced = run_process({kBin, "keygen", "--force", "--out", (dir / "keys").string()}, dir, 30);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(read_text(dir / "keys" / "humanpt.key"), secret);
}
