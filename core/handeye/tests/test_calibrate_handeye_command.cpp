// `humanpt calibrate-handeye` as a process on rendered board images with known fTc: the files it writes, the
// refusals of degenerate input (each named with its file), its exit codes.
#include "handeye_scenes.hpp"

#include <humanpt/build_speed.hpp>
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/config.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/psvs/board_render.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace humanpt::handeye {
namespace {

namespace fs = std::filesystem;
const std::string kBin = HUMANPT_BIN_DIR "/humanpt";

humanpt::test::Shell run(const std::string& args) { return humanpt::test::run_shell(kBin + " " + args); }

fs::path temp(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("calibrate_handeye_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

BoardCamera board_camera(const calib::CameraModel& c) {
  BoardCamera b;
  b.width = c.width, b.height = c.height, b.fx = c.fx, b.fy = c.fy, b.cx = c.cx, b.cy = c.cy;
  b.distortion.assign(c.dist.begin(), c.dist.end());
  return b;
}

struct Written {
  std::string images, poses, camera;
  std::vector<std::string> image_files, pose_files;
  std::vector<Pose> bTf;
};

// The station views (cTo) rendered with blur and noise, in memory.
std::vector<cv::Mat> render_views(const testing::Cell& c, const std::vector<Pose>& cTo) {
  BoardPattern pat;
  pat.cols = c.board.cols, pat.rows = c.board.rows, pat.square_mm = c.board.square_mm;
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.7, ro.noise_sigma = 2.0;
  std::vector<cv::Mat> out;
  for (std::size_t i = 0; i < cTo.size(); ++i) {
    ro.seed = i + 1;
    out.push_back(render_board(pat, board_camera(c.camera), cTo[i], ro).image);
  }
  return out;
}

// Writes image-N.png (rendered, or from `rendered`), pose_fPe_N.yaml and camera.yaml.
Written write_stations(const fs::path& d, const testing::Cell& c, const std::vector<Pose>& cTo,
                       const std::vector<cv::Mat>* rendered = nullptr) {
  Written w;
  const std::vector<cv::Mat> views = rendered ? *rendered : render_views(c, cTo);
  for (std::size_t i = 0; i < cTo.size(); ++i) {
    const std::string img = (d / ("image-" + std::to_string(i + 1) + ".png")).string();
    const std::string pose = (d / ("pose_fPe_" + std::to_string(i + 1) + ".yaml")).string();
    EXPECT_TRUE(cv::imwrite(img, views[i]));
    const Pose bTf = c.bTo * cTo[i].inverse() * c.fTc.inverse();
    std::ofstream(pose) << visp_pose_yaml(bTf);
    w.images += " " + img, w.poses += " " + pose;
    w.image_files.push_back(img), w.pose_files.push_back(pose), w.bTf.push_back(bTf);
  }
  calib::CalibrationResult cal;
  cal.camera = c.camera;
  w.camera = (d / "camera.yaml").string();
  calib::write_opencv_camera(w.camera, cal, c.board);
  return w;
}

std::string board_args(const Written& w) {
  return "calibrate-handeye --camera " + w.camera + " --board chessboard --cols 9 --rows 6 --square-mm 23.6";
}

class CalibrateHandEyeCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell_ = testing::default_cell();
    testing::pixel_stations(cell_, 12, 0.0, 21, &cTo_);
    // Rendered once per process, in memory (ctest runs the tests in parallel processes: no shared folder).
    images_ = render_views(cell_, cTo_);
  }
  static Written write(const fs::path& d) { return write_stations(d, cell_, cTo_, &images_); }
  static testing::Cell cell_;
  static std::vector<Pose> cTo_;
  static std::vector<cv::Mat> images_;
};
testing::Cell CalibrateHandEyeCommand::cell_;
std::vector<Pose> CalibrateHandEyeCommand::cTo_;
std::vector<cv::Mat> CalibrateHandEyeCommand::images_;

TEST_F(CalibrateHandEyeCommand, WritesHandEyeYamlEmcAndTheReportCloseToTheTruth) {
  const fs::path d = temp("ok");
  const Written w = write(d);
  const fs::path out = d / "out";
  const auto r = run(board_args(w) + " --images" + w.images + " --poses" + w.poses + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node y = YAML::LoadFile((out / "hand_eye.yaml").string());
  ASSERT_TRUE(y["cell"]["fTc"].IsSequence());
  ASSERT_EQ(y["cell"]["fTc"].size(), 6u);
  StateVector s;
  s.x_mm = y["cell"]["fTc"][0].as<double>(), s.y_mm = y["cell"]["fTc"][1].as<double>(), s.z_mm = y["cell"]["fTc"][2].as<double>();
  s.yaw_deg = y["cell"]["fTc"][3].as<double>(), s.pitch_deg = y["cell"]["fTc"][4].as<double>(), s.roll_deg = y["cell"]["fTc"][5].as<double>();
  const Pose fTc = from_state(s);
  EXPECT_LT(pose_difference(fTc, cell_.fTc).first, 1.0) << r.out;
  EXPECT_LT(pose_difference(fTc, cell_.fTc).second, 0.1) << r.out;
  const Pose eMc = read_visp_pose((out / "eMc.yaml").string());
  EXPECT_LT(pose_difference(eMc, fTc).first, 1e-3);
  const std::string report = humanpt::test::read_text(out / "report.txt");
  for (const char* m : {"opencv-tsai", "opencv-park", "opencv-horaud", "opencv-andreff", "opencv-daniilidis", "visp", "refined (this)",
                        "leave-one-out", "shuffled order", "image-12.png", "== Held out", "ho_mm"})
    EXPECT_NE(report.find(m), std::string::npos) << m;
  const auto j = nlohmann::json::parse(humanpt::test::read_text(out / "report.json"));
  EXPECT_EQ(j["stations"].size(), 12u);
  EXPECT_EQ(j["methods"].size(), 6u);
  // Every station predicted from the other 11; the refined's figure is the RMS of the stations' own.
  ASSERT_TRUE(j["refined_held_out"]["done"].get<bool>());
  EXPECT_EQ(j["refined_held_out"]["stations"].get<int>(), 12);
  double ss = 0;
  for (const auto& st : j["stations"]) ss += std::pow(st["held_out_mm"].get<double>(), 2);
  EXPECT_NEAR(std::sqrt(ss / 12), j["refined_held_out"]["rms_mm"].get<double>(), 1e-9);
  for (const auto& m : j["methods"]) EXPECT_TRUE(m["held_out"]["done"].get<bool>()) << m["method"];
  EXPECT_TRUE(fs::exists(out / "stations.png"));
}

TEST_F(CalibrateHandEyeCommand, RefineIntrinsicsCorrectsAWrongPrincipalPointAndReportsItBesideTheFiles) {
  const fs::path d = temp("intrinsics");
  const Written w = write(d);
  // The camera file 3 px off in cx and -2 px in cy, with SDs of 3 px for the four (the prior the error is within).
  calib::CalibrationResult cal;
  cal.camera = cell_.camera;
  cal.camera.cx += 3.0, cal.camera.cy -= 2.0;
  for (int k = 0; k < 4; ++k) cal.covariance[std::size_t(k * 9 + k)] = 9.0, cal.sd[std::size_t(k)] = 3.0;
  calib::write_opencv_camera(w.camera, cal, cell_.board);
  const std::string common = board_args(w) + " --images" + w.images + " --poses" + w.poses + " --shuffles 1";
  const auto fixed = run(common + " --out " + (d / "fixed").string());
  ASSERT_EQ(fixed.code, 0) << fixed.out;
  const auto r = run(common + " --refine-intrinsics pinhole --out " + (d / "joint").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto jf = nlohmann::json::parse(humanpt::test::read_text(d / "fixed" / "report.json"));
  const auto jj = nlohmann::json::parse(humanpt::test::read_text(d / "joint" / "report.json"));
  EXPECT_EQ(jf["intrinsics"]["mode"], "off");
  EXPECT_TRUE(jf["intrinsics"]["propagated"].get<bool>());
  EXPECT_EQ(jj["intrinsics"]["mode"], "pinhole");
  const double cx = jj["intrinsics"]["used"][2].get<double>(), cy = jj["intrinsics"]["used"][3].get<double>();
  EXPECT_DOUBLE_EQ(jj["intrinsics"]["file"][2].get<double>(), cal.camera.cx);
  EXPECT_LT(std::abs(cx - cell_.camera.cx), 1.0) << r.out;
  EXPECT_LT(std::abs(cy - cell_.camera.cy), 1.0) << r.out;
  EXPECT_LT(std::abs(cx - cell_.camera.cx), 3 * jj["intrinsics"]["used_sd"][2].get<double>() + 0.05) << r.out;
  auto fTc_of = [](const nlohmann::json& j) {
    const auto v = j["fTc"].get<std::array<double, 6>>();
    return from_state({v[0], v[1], v[2], v[3], v[4], v[5]});
  };
  const auto [fmm, fdeg] = pose_difference(fTc_of(jf), cell_.fTc);
  const auto [jmm, jdeg] = pose_difference(fTc_of(jj), cell_.fTc);
  EXPECT_LT(jdeg, fdeg) << r.out;
  EXPECT_LT(jmm, fmm) << r.out;
  const std::string report = humanpt::test::read_text(d / "joint" / "report.txt");
  for (const char* m : {"== Intrinsics (--refine-intrinsics pinhole)", "camera file", "refined", "the SDs include the intrinsics' uncertainty"})
    EXPECT_NE(report.find(m), std::string::npos) << m;
  const auto bad = run(common + " --refine-intrinsics yes --out " + (d / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--refine-intrinsics"), std::string::npos) << bad.out;
}

// The default, --refine-intrinsics auto: a camera.yaml with the intrinsics' full covariance (as calibrate-camera
// writes it) has them refined with the prior, the same result as `all`; a camera file without one (only four SDs
// here, or a ViSP camera.xml) keeps them fixed, the same result as `off`.
TEST_F(CalibrateHandEyeCommand, AutoRefinesTheIntrinsicsWhenTheCameraFileGivesTheirCovariance) {
  const fs::path d = temp("auto");
  const Written w = write(d);
  calib::CalibrationResult cal;
  cal.camera = cell_.camera;
  const double sd[9] = {0.8, 0.8, 0.5, 0.5, 2e-3, 5e-3, 1e-4, 1e-4, 5e-3};
  for (int k = 0; k < 9; ++k) cal.covariance[std::size_t(k * 9 + k)] = sd[k] * sd[k], cal.sd[std::size_t(k)] = sd[k];
  cal.covariance[0 * 9 + 1] = cal.covariance[1 * 9 + 0] = 0.9 * sd[0] * sd[1];  // fx and fy correlated, as calibrations give
  calib::write_opencv_camera(w.camera, cal, cell_.board);
  const std::string common = board_args(w) + " --images" + w.images + " --poses" + w.poses + " --shuffles 0";
  auto fTc_of = [](const fs::path& out) {
    const auto v = nlohmann::json::parse(humanpt::test::read_text(out / "report.json"))["fTc"].get<std::array<double, 6>>();
    return from_state({v[0], v[1], v[2], v[3], v[4], v[5]});
  };
  auto mode_of = [](const fs::path& out) {
    return nlohmann::json::parse(humanpt::test::read_text(out / "report.json"))["intrinsics"]["mode"].get<std::string>();
  };
  const auto def = run(common + " --out " + (d / "default").string());
  ASSERT_EQ(def.code, 0) << def.out;
  EXPECT_NE(def.out.find("--refine-intrinsics auto: all"), std::string::npos) << def.out;
  EXPECT_EQ(mode_of(d / "default"), "all");
  EXPECT_NE(humanpt::test::read_text(d / "default" / "report.txt").find("--refine-intrinsics auto chose all"), std::string::npos);
  const auto all = run(common + " --refine-intrinsics all --out " + (d / "all").string());
  ASSERT_EQ(all.code, 0) << all.out;
  EXPECT_LT(pose_difference(fTc_of(d / "default"), fTc_of(d / "all")).first, 1e-9);
  EXPECT_LT(pose_difference(fTc_of(d / "default"), fTc_of(d / "all")).second, 1e-9);
  // Four SDs only (no full covariance): held fixed.
  calib::CalibrationResult four;
  four.camera = cell_.camera;
  for (int k = 0; k < 4; ++k) four.covariance[std::size_t(k * 9 + k)] = 1.0, four.sd[std::size_t(k)] = 1.0;
  calib::write_opencv_camera(w.camera, four, cell_.board);
  const auto partial = run(common + " --out " + (d / "partial").string());
  ASSERT_EQ(partial.code, 0) << partial.out;
  EXPECT_NE(partial.out.find("--refine-intrinsics auto: off"), std::string::npos) << partial.out;
  EXPECT_EQ(mode_of(d / "partial"), "off");
  const auto off = run(common + " --refine-intrinsics off --out " + (d / "off").string());
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_LT(pose_difference(fTc_of(d / "partial"), fTc_of(d / "off")).first, 1e-9);
  // A camera file whose fx and fy are 2 % off with SDs of 0.8 px: the stations move them some 20 SD, far
  // beyond what the file allows, so auto holds them at the file's values (the result of `off`) and says why.
  calib::CalibrationResult wrong = cal;
  wrong.camera.fx *= 1.02, wrong.camera.fy *= 1.02;
  calib::write_opencv_camera(w.camera, wrong, cell_.board);
  const auto held = run(common + " --out " + (d / "held").string());
  ASSERT_EQ(held.code, 0) << held.out;
  EXPECT_NE(held.out.find("beyond its uncertainty (27.9): held at the file's values instead"), std::string::npos) << held.out;
  EXPECT_EQ(mode_of(d / "held"), "off");
  const std::string held_report = humanpt::test::read_text(d / "held" / "report.txt");
  EXPECT_NE(held_report.find("auto chose off (the stations disagree with the camera file's"), std::string::npos) << held_report;
  const auto held_off = run(common + " --refine-intrinsics off --out " + (d / "held_off").string());
  ASSERT_EQ(held_off.code, 0) << held_off.out;
  EXPECT_LT(pose_difference(fTc_of(d / "held"), fTc_of(d / "held_off")).first, 1e-9);
}

TEST_F(CalibrateHandEyeCommand, AnImageWithoutTheBoardAndABadPoseFileAreNamedAndTheRestGoesOn) {
  const fs::path d = temp("partial");
  Written w = write(d);
  cv::imwrite(w.image_files[2], cv::Mat(cell_.camera.height, cell_.camera.width, CV_8UC1, cv::Scalar(128)));
  std::ofstream(w.pose_files[5]) << "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [zero]\n  - [0]\n  - [0]\n  - [0]\n  - [0]\n";
  const fs::path out = d / "out";
  const auto r = run(board_args(w) + " --images" + w.images + " --poses" + w.poses + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("image-3.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pose_fPe_6.yaml:5: data[1]"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(humanpt::test::read_text(out / "report.json"));
  EXPECT_EQ(j["stations"].size(), 10u);
  ASSERT_EQ(j["refused"].size(), 2u);
}

TEST_F(CalibrateHandEyeCommand, ReadsTheProjectsCsvNamingTheImages) {
  const fs::path d = temp("csv");
  const Written w = write(d);
  std::ofstream csv(d / "poses.csv");
  csv << "image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n";
  for (std::size_t i = 0; i < w.bTf.size(); ++i) {
    const auto s = to_state(w.bTf[i]).as_array();
    char buf[256];
    std::snprintf(buf, sizeof buf, "image-%zu.png,%.6f,%.6f,%.6f,%.8f,%.8f,%.8f\n", i + 1, s[0], s[1], s[2], s[3], s[4], s[5]);
    csv << buf;
  }
  csv.close();
  const fs::path out = d / "out";
  const auto r = run(board_args(w) + " --poses " + (d / "poses.csv").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Pose eMc = read_visp_pose((out / "eMc.yaml").string());
  EXPECT_LT(pose_difference(eMc, cell_.fTc).first, 1.0);
}

TEST_F(CalibrateHandEyeCommand, MismatchedCountsAndBadFilesAreRefusedWithTheirNames) {
  const fs::path d = temp("refuse");
  const Written w = write(d);
  const std::string out = " --out " + (d / "out").string();
  auto r = run(board_args(w) + " --images" + w.images + " --poses " + w.pose_files[0] + " " + w.pose_files[1] + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("12 images but 2 pose files"), std::string::npos) << r.out;
  r = run(board_args(w) + " --images " + w.image_files[0] + " " + w.image_files[1] + " --poses " + w.pose_files[1] + " " + w.pose_files[0] + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is paired with"), std::string::npos) << r.out;
  std::ofstream(d / "bad.yaml") << "nothing: here\n";
  r = run("calibrate-handeye --camera " + (d / "bad.yaml").string() + " --cols 9 --rows 6 --square-mm 23.6 --images" + w.images + " --poses" + w.poses + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "hand_eye.yaml"));
}

TEST_F(CalibrateHandEyeCommand, FewerThanThreeStationsAreRefused) {
  const fs::path d = temp("two");
  std::vector<cv::Mat> two{images_[0], images_[1]};
  const Written w = write_stations(d, cell_, {cTo_[0], cTo_[1]}, &two);
  const auto r = run(board_args(w) + " --images" + w.images + " --poses" + w.poses + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("at least 3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "hand_eye.yaml"));
}

TEST_F(CalibrateHandEyeCommand, StationsRotatedAboutParallelAxesAreRefused) {
  // The camera only rolls about its optical axis (and slides along it): every motion's axis is the same.
  const fs::path d = temp("parallel");
  std::vector<Pose> cTo;
  for (int k = 0; k < 6; ++k) {
    Pose roll = Pose::Identity();
    roll.linear() = rotation_from_vector(Vec3(0, 0, deg2rad(8.0 * k - 20)));
    roll.translation() = Vec3(0, 0, 10.0 * k - 25);
    cTo.push_back(roll.inverse() * cTo_[0]);
  }
  const Written w = write_stations(d, cell_, cTo);
  const auto r = run(board_args(w) + " --images" + w.images + " --poses" + w.poses + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("parallel axes"), std::string::npos) << r.out;
}

Pose fTc_of(const fs::path& hand_eye_yaml) {
  const YAML::Node y = YAML::LoadFile(hand_eye_yaml.string());
  const auto v = y["cell"]["fTc"];
  if (v.size() != 6) throw std::runtime_error(hand_eye_yaml.string() + ": no cell.fTc of 6 numbers");
  return from_state({v[0].as<double>(), v[1].as<double>(), v[2].as<double>(), v[3].as<double>(), v[4].as<double>(), v[5].as<double>()});
}

// The camera mount as built in the shipped live configs (cell_calibration.truth.fTc); nominal [0, 0, 120, 0, 0, 0].
const Pose kMountAsBuilt = from_state({1.5, -2.0, 121.2, 0.35, -0.4, 0.25});

// The live TOB mode on a shipped config: exit 0 and the mount as built within the issue's 0.2 mm and 0.02 deg,
// and within 0.015 mm and 0.0015 deg: each source weighted by the PSVS's triangulation covariance (its depth
// less precise) gives 0.005 mm and 0.0003 deg where the isotropic weighting gave 0.023 mm and 0.0027 deg.
humanpt::test::Shell live_tob_run(const char* config, const char* name) {
  const fs::path d = temp(name);
  const auto r = run(std::string("calibrate-handeye --config " HUMANPT_SOURCE_DIR "/configs/") + config + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 0) << r.out;
  if (r.code != 0) return r;
  const auto [mm, deg] = pose_difference(fTc_of(d / "out" / "hand_eye.yaml"), kMountAsBuilt);
  std::printf("[ figures ] live TOB (%s): fTc %.4f mm, %.5f deg from the truth\n", config, mm, deg);
  EXPECT_LT(mm, 0.015) << r.out;
  EXPECT_LT(deg, 0.0015) << r.out;
  EXPECT_NE(r.out.find("from the truth"), std::string::npos);
  return r;
}

TEST(CalibrateHandEyeLive, TheSimulatedArmThroughGeneratedStationsFindsTheMountAsBuilt) {
  live_tob_run("sim_calibrate_handeye.yaml", "live");
}

// One live board run of the shipped config, shared by the tests that read its output.
const fs::path& live_board_run(humanpt::test::Shell* result = nullptr) {
  static const fs::path d = temp("live_board");
  static const humanpt::test::Shell r =
      run("calibrate-handeye --config " HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_board.yaml --out " + (d / "out").string());
  if (result) *result = r;
  return d;
}

TEST(CalibrateHandEyeLive, TheBoardOnTheSimulatedArmFindsTheMountAsBuilt) {
  // configs/sim_calibrate_handeye_board.yaml: the paper's square grid where sim_calibrate_handeye.yaml has the TOB,
  // a plain flange camera (800 x 600, k1 -0.28) rendering it; the same nominal and as-built mounts as the TOB's.
  humanpt::test::Shell r;
  const fs::path d = live_board_run(&r);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto [mm, deg] = pose_difference(fTc_of(d / "out" / "hand_eye.yaml"), kMountAsBuilt);
  // The rendered benchmark's set-up b) (intrinsics known, corners through the lens): 0.002-0.003 mm, 0.0006 deg.
  EXPECT_LT(mm, 0.02) << r.out;
  EXPECT_LT(deg, 0.005) << r.out;
  std::printf("[ figures ] live board: fTc %.4f mm, %.5f deg from the truth\n", mm, deg);
  EXPECT_NE(r.out.find("15 stations visited, 15 with the board"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the robot stopped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from the truth"), std::string::npos) << r.out;
  for (const char* f : {"hand_eye.yaml", "eMc.yaml", "report.txt", "report.json", "stations.png"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(d / "out" / "report.json"));
  EXPECT_EQ(j["stations"].size(), 15u) << j.dump().substr(0, 400);

  // The frames and flange poses it wrote, through the offline mode: the same stations, so the same fTc (the pose
  // files' 12 digits and the PNG are exact).
  const fs::path st = d / "out" / "stations";
  std::string images, poses;
  for (int k = 1; k <= 15; ++k) {
    images += " " + (st / ("station-" + std::to_string(k) + ".png")).string();
    poses += " " + (st / ("pose_fPe_" + std::to_string(k) + ".yaml")).string();
  }
  const auto off = run("calibrate-handeye --camera " HUMANPT_SOURCE_DIR "/configs/sim_board_camera.yaml --board squares --cols 7 --rows 5 "
                       "--square-mm 20 --pitch-mm 30 --images" + images + " --poses" + poses + " --out " + (d / "offline").string());
  ASSERT_EQ(off.code, 0) << off.out;
  const auto [off_mm, off_deg] = pose_difference(fTc_of(d / "offline" / "hand_eye.yaml"), fTc_of(d / "out" / "hand_eye.yaml"));
  EXPECT_LT(off_mm, 1e-4) << off.out;
  EXPECT_LT(off_deg, 1e-5) << off.out;
}

// configs/sim_calibrate_handeye_psvs_board.yaml: the PSVS on the flange with its left light path covered, the
// board rendered through the right virtual camera (its optical centre 50 mm beside C's, the lens about the real
// camera's centre). The mount comes out for C within what the plain camera's run gives; taken as the view's own
// centre it would be off by that 50 mm.
TEST(CalibrateHandEyeLive, ThePsvsThroughOneCoveredLightPathFindsTheMountOfC) {
  const fs::path d = temp("live_psvs_board");
  const auto r = run("calibrate-handeye --config " HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_psvs_board.yaml --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("cover the left light path"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("15 stations visited, 15 with the board"), std::string::npos) << r.out;
  const Pose fTc = fTc_of(d / "out" / "hand_eye.yaml");
  const auto [mm, deg] = pose_difference(fTc, kMountAsBuilt);
  std::printf("[ figures ] live board through the PSVS's right view: fTc %.4f mm, %.5f deg from the truth\n", mm, deg);
  EXPECT_LT(mm, 0.02) << r.out;
  EXPECT_LT(deg, 0.005) << r.out;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(d / "out" / "report.json"));
  EXPECT_LT(j["corner_sigma_px"].get<double>(), 0.1);  // the stations' PnP residual, in the view's frame
  // Not the right view's own mount, which is the view's centre (b/2, 0, -b/2) away from C's.
  const humanpt::PsvsModel model(humanpt::PsvsParams::from_config(
      humanpt::Config::load(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_psvs_board.yaml").section("psvs")));
  Pose cTv = Pose::Identity();
  cTv.translation() = model.right_centre();
  EXPECT_GT(pose_difference(fTc, kMountAsBuilt * cTv).first, 60.0);
  // A board given through the PSVS needs the psvs section it names.
  std::string text;
  {
    std::ifstream in(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_psvs_board.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const auto a = text.find("\npsvs:"), b = text.find("\nimage_source:");
  // The same PSVS from a psvs.yaml with its SDs (calibrate-psvs's psvs_sd): they are propagated into fTc's SDs.
  {
    std::ofstream(d / "psvs.yaml") << text.substr(a + 1, b - a) << "psvs_sd: {au: 0.04, av: 0.04, au_left: 0.04, av_left: 0.04, u0R: 0.06, "
                                                                 "v0R: 0.04, u0L: 0.06, v0L: 0.04, b: 0.003, left_rotation_deg: [0.001, 0.001, 0.001]}\n";
    std::string from = text;
    from.replace(a + 1, b - a, "psvs: {from: psvs.yaml}\n");
    std::ofstream(d / "from.yaml") << from;
    const auto f = run("calibrate-handeye --config " + (d / "from.yaml").string() + " --out " + (d / "from").string());
    ASSERT_EQ(f.code, 0) << f.out;
    const nlohmann::json jf = nlohmann::json::parse(std::ifstream(d / "from" / "report.json"));
    const double z_sd = jf["fTc_sd_flange"][2].get<double>(), z_alone = jf["intrinsics"]["fTc_sd_flange_hand_eye_only"][2].get<double>();
    std::printf("[ figures ] with psvs_sd: z SD %.4f mm (the hand-eye alone %.4f mm)\n", z_sd, z_alone);
    EXPECT_GT(z_sd, 3 * z_alone);  // au's 0.003 % is 0.017 mm at 560 mm: more than the corners give
    EXPECT_LT(pose_difference(fTc_of(d / "from" / "hand_eye.yaml"), kMountAsBuilt).first, 0.02);
  }
  text.erase(a + 1, b - a);
  const fs::path cfg = d / "no_psvs.yaml";
  std::ofstream(cfg) << text;
  const auto bad = run("calibrate-handeye --config " + cfg.string() + " --out " + (d / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("cell_calibration.board.camera: psvs_right is the right virtual camera of the psvs section"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(d / "bad" / "hand_eye.yaml"));
}

// The operator's own stations (cell_calibration.stations.flange_poses) through the command: eight of the
// stations the generated run visited (its DIR/stations/ pose files, ^W T_F), every other one in reverse order,
// given as the list. The arm visits them in the given order, at the given poses, and finds the mount as built.
TEST(CalibrateHandEyeLive, TheOperatorsStationsAreVisitedInTheirOrderAndFindTheMount) {
  humanpt::test::Shell first;
  const fs::path d = live_board_run(&first);
  ASSERT_EQ(first.code, 0) << first.out;
  std::vector<Pose> given;
  for (int k = 15; k >= 1; k -= 2)
    given.push_back(read_visp_pose((d / "out" / "stations" / ("pose_fPe_" + std::to_string(k) + ".yaml")).string()));
  YAML::Node cfg = YAML::LoadFile(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_board.yaml");
  cfg["cell_calibration"]["board"]["camera"] = HUMANPT_SOURCE_DIR "/configs/sim_board_camera.yaml";  // was relative
  YAML::Node list(YAML::NodeType::Sequence);
  for (const Pose& p : given) {
    const StateVector v = to_state(p);
    YAML::Node row(YAML::NodeType::Sequence);
    for (double x : {v.x_mm, v.y_mm, v.z_mm, v.yaw_deg, v.pitch_deg, v.roll_deg}) row.push_back(x);
    row.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(row);
  }
  cfg["cell_calibration"]["stations"] = YAML::Node(YAML::NodeType::Map);
  cfg["cell_calibration"]["stations"]["flange_poses"] = list;
  const fs::path config = d / "operator_stations.yaml";
  {
    YAML::Emitter e;
    e.SetDoublePrecision(12);
    e << cfg;
    std::ofstream(config) << e.c_str() << "\n";
  }
  const auto r = run("calibrate-handeye --config " + config.string() + " --out " + (d / "operator").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("8 stations visited, 8 with the board"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the robot stopped"), std::string::npos) << r.out;
  for (std::size_t i = 0; i < given.size(); ++i) {  // where the arm was at station i: the i-th given pose
    const Pose at = read_visp_pose((d / "operator" / "stations" / ("pose_fPe_" + std::to_string(i + 1) + ".yaml")).string());
    const auto [mm, deg] = pose_difference(at, given[i]);
    EXPECT_LT(mm, 0.5) << "station " << i + 1;
    EXPECT_LT(deg, 0.05) << "station " << i + 1;
  }
  const auto [mm, deg] = pose_difference(fTc_of(d / "operator" / "hand_eye.yaml"), kMountAsBuilt);
  std::printf("[ figures ] the operator's 8 stations: fTc %.4f mm, %.5f deg from the truth\n", mm, deg);
  EXPECT_LT(mm, 0.05) << r.out;
  EXPECT_LT(deg, 0.01) << r.out;
}

TEST(CalibrateHandEyeLive, ACameraThatIsNotSimulatedGivesTheSameResult) {
  // The live run's frames replayed by a source that is not a simulated scene (psvs_camera:files, as a real camera
  // would deliver them: no truth, the board's rough pose required), the simulated arm through the same stations.
  humanpt::test::Shell first;
  const fs::path d = live_board_run(&first);
  ASSERT_EQ(first.code, 0) << first.out;
  YAML::Node c = YAML::LoadFile(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_board.yaml");
  c["plugins"]["image_source"] = "psvs_camera:files";
  c["image_source"] = YAML::Node(YAML::NodeType::Map);
  for (int k = 1; k <= 15; ++k) c["image_source"]["files"].push_back((d / "out" / "stations" / ("station-" + std::to_string(k) + ".png")).string());
  // psvs_camera's sources take their image size from the psvs section (the rest of it is not used here).
  c["psvs"] = YAML::Load("{image_width: 800, image_height: 600, au: 820, av: 815, u0R: 403.2, v0R: 296.7, u0L: 403.2, v0L: 296.7, b: 100}");
  c["cell_calibration"]["board"]["camera"] = HUMANPT_SOURCE_DIR "/configs/sim_board_camera.yaml";
  const fs::path cfg = d / "replay.yaml";
  {
    YAML::Emitter e;
    e << c;
    std::ofstream(cfg) << e.c_str();
  }
  const auto r = run("calibrate-handeye --config " + cfg.string() + " --out " + (d / "replay").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("15 stations visited, 15 with the board"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("from the truth"), std::string::npos) << "a real camera has no truth";
  const auto [mm, deg] = pose_difference(fTc_of(d / "replay" / "hand_eye.yaml"), fTc_of(d / "out" / "hand_eye.yaml"));
  EXPECT_LT(mm, 1e-3) << r.out;
  EXPECT_LT(deg, 1e-4) << r.out;
  // Without the board's rough pose a real camera's run is refused before anything moves.
  c["cell_calibration"].remove("target");
  {
    YAML::Emitter e;
    e << c;
    std::ofstream(cfg) << e.c_str();
  }
  const auto no_target = run("calibrate-handeye --config " + cfg.string() + " --out " + (d / "replay2").string());
  EXPECT_EQ(no_target.code, 2) << no_target.out;
  EXPECT_NE(no_target.out.find("cell_calibration.target: missing required key (expected the board's rough pose"), std::string::npos) << no_target.out;
  EXPECT_EQ(no_target.out.find("moving the arm"), std::string::npos) << no_target.out;
}

TEST(CalibrateHandEyeLive, ABadBoardSectionIsRefusedWithTheFileLineAndKey) {
  const fs::path d = temp("live_board_bad");
  std::ifstream in(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye_board.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("rows: 5"), 7, "rows: five");
  text.replace(text.find("camera: sim_board_camera.yaml"), 29, "camera: " HUMANPT_SOURCE_DIR "/configs/sim_board_camera.yaml");
  const int line = 1 + int(std::count(text.begin(), text.begin() + long(text.find("rows: five")), '\n'));
  const fs::path cfg = d / "board.yaml";
  std::ofstream(cfg) << text;
  const auto r = run("calibrate-handeye --config " + cfg.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(cfg.string() + ":" + std::to_string(line) + ": cell_calibration.board.rows: expected"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "hand_eye.yaml"));
}

// The PUMA's path: the same stations through the ALTER serial protocol (puma_alter <-> pty <-> alter_emulator
// <-> ODE), configs/alter_calibrate_handeye.yaml. Measured: 0.023 mm and 0.0025 deg from the truth, 3006
// reports, none late or bad (the simulator's direct run: 0.023 mm, 0.0027 deg).
TEST(CalibrateHandEyeLive, ThroughAlterTheEmulatedPumaFindsTheMountAsBuilt) {
  const auto r = live_tob_run("alter_calibrate_handeye.yaml", "live_alter");
  // Real time: the simulated camera renders inside the ALTER cycle, which a sanitizer build (5-13 times
  // slower) misses; the controller applies zero then, and the result (asserted above) is the same.
  if (!humanpt::kSanitizerBuild)
    EXPECT_NE(r.out.find("late answers 0, missed reports 0, checksum errors 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missed reports 0, checksum errors 0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("station 14: three sources"), r.out.rfind("station 14: three sources")) << r.out;
}

// The line dies at the emulator's cycle 800 (station 4 of 15): a fault, exit 3 naming the port, no result
// file written from a part of the stations.
TEST(CalibrateHandEyeLive, ALineLostMidwayIsAFaultAndWritesNothing) {
  const fs::path d = temp("live_alter_closed");
  std::string cfg = humanpt::test::read_text(HUMANPT_SOURCE_DIR "/configs/alter_calibrate_handeye.yaml");
  const std::string args = R"(emulator_args: ["--time-scale", "0"])";
  const auto at = cfg.find(args);
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, args.size(), R"(emulator_args: ["--time-scale", "0", "--close-at-cycle", "800"])");
  const fs::path file = d / "closed.yaml";
  std::ofstream(file) << cfg;
  const auto r = run("calibrate-handeye --config " + file.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("line closed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ended early"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "hand_eye.yaml"));
}

TEST(CalibrateHandEyeLive, TheLiveModeRefusesOfflineInputs) {
  const fs::path d = temp("live_mixed");
  const auto r = run("calibrate-handeye --config " HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye.yaml --images a.png --poses a.yaml --out " +
                     (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("takes no --images"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace humanpt::handeye
