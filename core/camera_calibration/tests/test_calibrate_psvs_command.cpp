// `humanpt calibrate-psvs` and `humanpt check-mirrors` as processes on rendered pairs through the PSVS's two
// virtual cameras: the files, psvs.yaml read by the model, the mirror check's exit codes.
#include "board_scenes.hpp"

#include <humanpt/config.hpp>

#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <sys/wait.h>

namespace humanpt::calib {
namespace {

namespace fs = std::filesystem;
using namespace testing;

const std::string kBin = HUMANPT_BIN_DIR "/humanpt";

using Result = humanpt::test::Shell;
Result run(const std::string& args) { return humanpt::test::run_shell(kBin + " " + args); }

// Writes n pairs (right_i.png, left_i.png) of a square grid; the left camera's axes turned by tilt_deg about x.
std::pair<std::string, std::string> write_pairs(const fs::path& dir, int n, double tilt_deg) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const PsvsModel model{PsvsParams{}};
  const BoardCamera rc = BoardCamera::psvs_view(model, false);
  BoardCamera lc = BoardCamera::psvs_view(model, true);
  lc.axes = rotation_from_vector(Vec3(deg2rad(tilt_deg), 0, 0));
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  const auto views = calibration_views(spec, rc, n, ro, 31, 750);
  std::string r, l;
  for (size_t i = 0; i < views.size(); ++i) {
    const BoardView lv = render_board(pattern_of(spec), lc, views[i].cTb, ro);
    const fs::path rf = dir / ("right_" + std::to_string(i) + ".png"), lf = dir / ("left_" + std::to_string(i) + ".png");
    EXPECT_TRUE(cv::imwrite(rf.string(), views[i].view.image) && cv::imwrite(lf.string(), lv.image));
    r += " " + rf.string(), l += " " + lf.string();
  }
  return {r, l};
}

const char* kBoard = "--board squares --cols 7 --rows 5 --square-mm 20 --pitch-mm 30";

// A fresh folder `name` under the test's temporary one, n rendered pairs in it (the left camera turned by
// tilt_deg), and calibrate-psvs run on them into name/out.
struct Calibrated {
  fs::path out;
  Result res;
};
Calibrated calibrate_pairs(const std::string& name, int n, double tilt_deg) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  const auto [r, l] = write_pairs(d, n, tilt_deg);
  return {d / "out", run(std::string("calibrate-psvs ") + kBoard + " --right" + r + " --left" + l + " --out " + (d / "out").string())};
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(CalibratePsvsCommand, WritesPsvsYamlAndStereoFilesAndTheMirrorsPass) {
  const auto [out, res] = calibrate_pairs("calibrate_psvs_ok", 12, 0.0);
  ASSERT_EQ(res.code, 0) << res.out;
  for (const char* f : {"psvs.yaml", "intrinsics.yml", "extrinsics.yml", "report.txt", "right_residuals.png", "left_residuals.png",
                        "right_uncertainty.png", "left_uncertainty.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  {
    // The report names the plots it refers to, each virtual camera its own.
    const std::string text = read_text(out / "report.txt");
    EXPECT_NE(text.find("right_uncertainty.png maps it"), std::string::npos);
    EXPECT_NE(text.find("left_uncertainty.png maps it"), std::string::npos);
    // What the fit's uncertainty costs a TOB point at the working distance, against this calibration's actual
    // error there (one draw of a 3-D error: within a wide factor of its predicted RMS).
    const size_t at = text.find("mm at the right view's centre");
    ASSERT_NE(at, std::string::npos) << text;
    const size_t from = text.rfind("; ", at);
    ASSERT_NE(from, std::string::npos);
    const double predicted = std::stod(text.substr(from + 2, at - from - 2));
    const PsvsModel truth{PsvsParams{}};
    const PsvsModel rec(PsvsParams::from_config(Config::load((out / "psvs.yaml").string()).section("psvs")));
    const Vec3 X = truth.right_centre() + Vec3(0, 0, 600 - truth.right_centre().z());
    const auto sp = truth.project(X);
    ASSERT_TRUE(sp);
    const auto Y = rec.triangulate_ml({rec.undistort(sp->right), rec.undistort(sp->left)});
    ASSERT_TRUE(Y);
    std::printf("TOB point at the right view's centre, 600 mm: predicted RMS %.4f mm from the report, actual %.4f mm\n",
                predicted, (*Y - X).norm());
    EXPECT_GT(predicted, 0.2 * (*Y - X).norm());
    EXPECT_LT(predicted, 20 * (*Y - X).norm());
    EXPECT_NE(res.out.find("TOB point at 600 mm:"), std::string::npos) << res.out;
  }
  const PsvsParams p = PsvsParams::from_config(Config::load((out / "psvs.yaml").string()).section("psvs"));
  const PsvsParams truth;
  EXPECT_NEAR(p.au, truth.au, 2.0);
  EXPECT_NEAR(p.u0L, truth.u0L, 1.0);
  EXPECT_NEAR(p.b_mm, truth.b_mm, 0.2);
  const Result chk = run("check-mirrors --from " + out.string());
  EXPECT_EQ(chk.code, 0) << chk.out;
  EXPECT_NE(chk.out.find("holds"), std::string::npos) << chk.out;
}

TEST(CalibratePsvsCommand, AMisalignedMirrorFailsTheCheck) {
  const auto [out, res] = calibrate_pairs("calibrate_psvs_tilted", 12, 0.3);
  ASSERT_EQ(res.code, 0) << res.out;
  const Result chk = run("check-mirrors --from " + out.string());
  EXPECT_EQ(chk.code, 1) << chk.out;
  EXPECT_NE(chk.out.find("does NOT hold"), std::string::npos) << chk.out;
}

// Mirrors far out (6 deg about x: more than psvs.left_rotation_deg's 5 deg) still give the whole report and the
// mirror check's advice; only the TOB figure, whose model refuses such a rig, says why it is missing.
TEST(CalibratePsvsCommand, MirrorsFarOutStillGiveTheWholeReport) {
  const auto [out, res] = calibrate_pairs("calibrate_psvs_far_out", 10, 6.0);
  ASSERT_EQ(res.code, 0) << res.out;
  EXPECT_NE(res.out.find("does NOT hold"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find("run and detect refuse such a psvs.yaml"), std::string::npos) << res.out;
  for (const char* f : {"psvs.yaml", "report.txt", "right_residuals.png", "left_uncertainty.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string text = read_text(out / "report.txt");
  const size_t at = text.find("TOB triangulation: not computed (");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NE(text.find("left_rotation_deg", at), std::string::npos) << text.substr(at, 300);
}

TEST(CalibratePsvsCommand, BadArgumentsAreExitTwo) {
  EXPECT_EQ(run(std::string("calibrate-psvs ") + kBoard + " --right a.png b.png --left a.png --out X").code, 2);
  EXPECT_EQ(run(std::string("calibrate-psvs ") + kBoard + " --right a.png --left a.png").code, 2);
  const Result r = run("check-mirrors --from /nonexistent_humanpt_dir");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("intrinsics.yml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace humanpt::calib
