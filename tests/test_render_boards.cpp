// psvs_render --board, as a user runs it: board pairs through the PSVS's two virtual cameras with a mirror
// turned by 0.2 deg (the config's psvs.left_rotation_deg), then `humanpt calibrate-psvs` on those files. The
// truth is the config the images were rendered from and the truth file beside them; the figures are the
// issue's (the 0.2 deg misalignment measured within 0.02 deg). Also: what the truth file holds, a full
// disk, and bad arguments.
#include <humanpt/test/process.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>

namespace fs = std::filesystem;
using humanpt::test::run_shell;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kExample = std::string(HUMANPT_SOURCE_DIR) + "/configs/psvs_example.yaml";
const std::string kSquares = " --board squares --cols 7 --rows 5 --square-mm 20 --pitch-mm 30";

class RenderBoards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("humanpt_render_boards_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::string cfg = humanpt::test::read_text(kExample);
    const auto at = cfg.find("\npsvs:\n");
    ASSERT_NE(at, std::string::npos);
    cfg.insert(at + 7, "  left_rotation_deg: [0.2, 0, 0]\n");
    std::ofstream(dir_ / "turned.yaml") << cfg;
    render_ = run_shell(kBin + "/psvs_render --config " + (dir_ / "turned.yaml").string() + " --out " +
                        (dir_ / "pairs").string() + kSquares + " --count 12 --seed 5");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static humanpt::test::Shell render_;
};
fs::path RenderBoards::dir_;
humanpt::test::Shell RenderBoards::render_;

double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return NAN;
  return std::stod(m[1]);
}

}  // namespace

TEST_F(RenderBoards, TheTruthFileHoldsTheCamerasAndEveryCornerOfEveryView) {
  ASSERT_EQ(render_.code, 0) << render_.out;
  EXPECT_NE(render_.out.find("rendered 12/12 pairs"), std::string::npos) << "no progress shown";
  std::ifstream in(dir_ / "pairs" / "boards_truth.json");
  const nlohmann::json t = nlohmann::json::parse(in);
  EXPECT_EQ(t["board"]["kind"], "squares");
  for (const char* cam : {"right", "left"}) {
    EXPECT_EQ(t["cameras"][cam]["width"], 1280);
    EXPECT_DOUBLE_EQ(t["cameras"][cam]["fx"].get<double>(), 1400.0) << cam;  // the config's au
  }
  EXPECT_DOUBLE_EQ(t["cameras"]["right"]["cx"].get<double>(), 636.2);  // u0R
  EXPECT_DOUBLE_EQ(t["cameras"]["left"]["cx"].get<double>(), 645.8);   // u0L
  // The left camera's axes: turned by 0.2 deg about x.
  EXPECT_NEAR(t["cameras"]["left"]["axes"][2][1].get<double>(), std::sin(0.2 * M_PI / 180), 1e-12);
  ASSERT_EQ(t["views"].size(), 12u);
  for (const auto& v : t["views"]) {
    for (const char* cam : {"right", "left"}) {
      EXPECT_TRUE(fs::exists(dir_ / "pairs" / v[cam]["image"].get<std::string>())) << v[cam]["image"];
      ASSERT_EQ(v[cam]["feature_px"].size(), 140u);  // 35 squares x 4 corners
      for (const auto& p : v[cam]["feature_px"]) {
        EXPECT_GE(p[0].get<double>(), 3.0);
        EXPECT_LE(p[0].get<double>(), 1276.0);
        EXPECT_GE(p[1].get<double>(), 3.0);
        EXPECT_LE(p[1].get<double>(), 1020.0);
      }
    }
    // The board in front of the camera, at 600 mm +- 15 % (its origin is a corner, so allow the board's size).
    EXPECT_GT(v["cTb"][2][3].get<double>(), 600 * 0.85 - 150);
    EXPECT_LT(v["cTb"][2][3].get<double>(), 600 * 1.15 + 150);
  }
}

TEST_F(RenderBoards, CalibratePsvsRecoversTheRenderedCamerasAndTheTurnedMirror) {
  ASSERT_EQ(render_.code, 0) << render_.out;
  const std::string p = (dir_ / "pairs").string();
  const auto r = run_shell(kBin + "/humanpt calibrate-psvs" + kSquares + " --right " + p + "/right_*.png --left " + p +
                           "/left_*.png --out " + (dir_ / "cal").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("PSVS from 12 pairs"), std::string::npos) << r.out;
  // Truth: psvs_example.yaml (au 1400, u0R 636.2, v0R 509.1, u0L 645.8, v0L 511.4). Tolerances: a few SDs
  // of 12 pairs at noise sigma 2 (docs/calibration.md: au 0.01-0.02 %, principal points 0.2-0.5 px).
  EXPECT_NEAR(number_after(r.out, R"(au ([0-9.]+))"), 1400.0, 1400 * 0.001) << r.out;
  EXPECT_NEAR(number_after(r.out, R"(u0R ([0-9.]+))"), 636.2, 1.0) << r.out;
  EXPECT_NEAR(number_after(r.out, R"(v0R ([0-9.]+))"), 509.1, 1.0) << r.out;
  EXPECT_NEAR(number_after(r.out, R"(u0L ([0-9.]+))"), 645.8, 1.0) << r.out;
  // The issue's figure: a 0.2 deg misalignment measured within 0.02 deg (psvs.yaml's convention).
  const std::string yaml = humanpt::test::read_text(dir_ / "cal" / "psvs.yaml");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(yaml, m, std::regex(R"(left_rotation_deg: \[([-+.0-9e]+), ([-+.0-9e]+), ([-+.0-9e]+)\])")))
      << yaml;
  EXPECT_NEAR(std::stod(m[1]), 0.2, 0.02) << yaml;
  EXPECT_NEAR(std::stod(m[2]), 0.0, 0.02) << yaml;
  EXPECT_NEAR(std::stod(m[3]), 0.0, 0.02) << yaml;
  EXPECT_NE(r.out.find("does NOT hold"), std::string::npos) << "0.2 deg about x is ~6 px of rows: out of tolerance";
}

TEST_F(RenderBoards, OneLightPathOnlyAndCirclesAndChessboards) {
  for (const std::string& board :
       {std::string(" --board chessboard --cols 9 --rows 6 --square-mm 25"), std::string(" --board circles --cols 6 --rows 6 --square-mm 34")}) {
    const fs::path out = dir_ / "right_only";
    fs::remove_all(out);
    const auto r = run_shell(kBin + "/psvs_render --config " + kExample + " --out " + out.string() + board +
                             " --views right --count 2 --blur-px 0.5 --noise-sigma 0");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(out / "right_000.png"));
    EXPECT_TRUE(fs::exists(out / "right_001.png"));
    EXPECT_FALSE(fs::exists(out / "left_000.png"));
    std::ifstream in(out / "boards_truth.json");
    const nlohmann::json t = nlohmann::json::parse(in);
    EXPECT_FALSE(t["cameras"].contains("left"));
    EXPECT_EQ(t["views"][0]["right"]["feature_px"].size(), board.find("chessboard") != std::string::npos ? 54u : 36u);
  }
}

TEST_F(RenderBoards, AFullDiskIsAnErrorNamingTheFileAndNoTruthIsLeft) {
  humanpt::test::SmallTmpfs fs_small("300k");  // a few images' room
  if (!fs_small.mounted()) GTEST_SKIP() << fs_small.why_not();
  const auto r = run_shell(kBin + "/psvs_render --config " + kExample + " --out " + fs_small.dir() + kSquares + " --count 12");
  EXPECT_EQ(r.code, 3) << r.out;  // could not finish: a full disk (docs/cli.md)
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(fs::path(fs_small.dir()) / "boards_truth.json"));
  for (const auto& e : fs::directory_iterator(fs_small.dir()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "a temporary file was left: " << e.path();
}

TEST_F(RenderBoards, BadArgumentsNameTheOption) {
  const std::string base = kBin + "/psvs_render --config " + kExample + " --out " + (dir_ / "bad").string();
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{" --board squares --cols 7 --rows 5 --square-mm 20", "--pitch-mm"},
                        Case{kSquares + " --noise-sigma nan", "--noise-sigma"},
                        Case{kSquares + " --distance-mm -600", "--distance-mm"},
                        Case{kSquares + " --views both", "--views"},
                        Case{kSquares + " --conditions nominal", "--conditions"},
                        Case{" --board hexagons", "--board"}}) {
    const auto r = run_shell(base + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << c.args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}
