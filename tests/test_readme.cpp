// The README's "Using it" block, exactly as written, in order, in a temporary copy of the checkout
// (configs/, scripts/ and tests/data/ copied, build/ linked to this build): a command that fails on a fresh clone
// fails this test, with the block's output up to the failure.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {

const fs::path kSrc = HUMANPT_SOURCE_DIR;
const fs::path kBuild = HUMANPT_BUILD_DIR;

// The first ```sh block after the heading "## Using it".
std::string using_it_block(const std::string& readme) {
  const auto heading = readme.find("\n## Using it\n");
  if (heading == std::string::npos) return "";
  const auto open = readme.find("```sh\n", heading);
  const auto next_heading = readme.find("\n## ", heading + 1);
  if (open == std::string::npos || open > next_heading) return "";
  const auto close = readme.find("\n```", open + 6);
  return readme.substr(open + 6, close - open - 6 + 1);
}

}  // namespace

TEST(Readme, TheUsingItBlockRunsInOrderOnAFreshCopy) {
  const std::string block = using_it_block(read_text(kSrc / "README.md"));
  ASSERT_FALSE(block.empty()) << "README.md has no ```sh block under ## Using it";
  ASSERT_GT(std::count(block.begin(), block.end(), '\n'), 20) << block;
  if (block.find("opencv-doc") != std::string::npos && !fs::exists("/usr/share/doc/opencv-doc/examples/data/left01.jpg"))
    GTEST_SKIP() << "package opencv-doc is not installed: the block's camera calibration has no photographs";

  const fs::path dir = fs::temp_directory_path() / ("humanpt_readme_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(kSrc / "configs", dir / "configs", fs::copy_options::recursive);
  fs::copy(kSrc / "scripts", dir / "scripts", fs::copy_options::recursive);
  fs::create_directories(dir / "tests");
  fs::copy(kSrc / "tests" / "data", dir / "tests" / "data", fs::copy_options::recursive);  // the real hand-eye set
  fs::create_directory_symlink(kBuild, dir / "build");
  // -e: the first failing command ends the block; -x: the log shows which one it was.
  { std::ofstream(dir / "block.sh") << "set -e -o pipefail -x\n" << block; }
  // Run from the copy: every relative path of the block (configs/, results/, keys/) is inside it.
  const Ended e = run_process({"/bin/bash", "-c", "cd '" + dir.string() + "' && exec /bin/bash block.sh"}, dir, 1500, "block");
  const std::string log = e.out + e.err;
  ASSERT_FALSE(e.timed_out) << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  ASSERT_EQ(e.exit_code, 0) << "a README command failed; the end of its output:\n"
                            << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  // What the block says it makes is there.
  for (const char* f : {"results/trapezium/path.csv", "results/trapezium/seam.script", "results/trapezium/SEAM.PG",
                        "results/samples/truth.jsonl", "results/psvs/psvs.yaml", "results/camera/camera.yaml",
                        "keys/humanpt.key"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  fs::remove_all(dir);
}
