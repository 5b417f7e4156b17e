// Real eye-in-hand data (ViSP's Franka set, tests/data/visp_franka_eye_in_hand, GPL-2.0+): the board is
// found in every image, and the board's pose in the base seen from each station spreads no more with our fTc
// than with the best closed-form method (the real-data target).
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/handeye/solver.hpp>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <Eigen/Geometry>

#include <cstdio>
#include <filesystem>

namespace humanpt::handeye {
namespace {

const std::string kDir = HUMANPT_SOURCE_DIR "/tests/data/visp_franka_eye_in_hand";

// The 8 stations of the set (the board found in every image), with the board's square as stated or as given.
std::vector<Station> franka_stations(double square_mm = 23.6) {
  calib::BoardSpec board;
  board.cols = 9, board.rows = 6, board.square_mm = square_mm;
  std::vector<std::string> images;
  for (int i = 1; i <= 8; ++i) images.push_back(kDir + "/franka_image-" + std::to_string(i) + ".png");
  cv::Size size;
  const auto views = calib::detect_in_images(images, board, size);
  std::vector<Station> st;
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_TRUE(views[i].problem.empty()) << views[i].name << ": " << views[i].problem;
    if (!views[i].problem.empty()) continue;
    Station s;
    s.name = views[i].name;
    s.bTf = read_visp_pose(kDir + "/franka_pose_rPe_" + std::to_string(i + 1) + ".yaml");
    for (std::size_t j = 0; j < views[i].image_px.size(); ++j)
      s.target_mm.emplace_back(views[i].object_mm[j].x, views[i].object_mm[j].y, 0), s.image_px.emplace_back(views[i].image_px[j].x, views[i].image_px[j].y);
    st.push_back(s);
  }
  return st;
}

void print_held_out(const HandEyeResult& r) {
  for (const auto& m : r.methods)
    if (m.solution.ok && m.held_out.done)
      std::printf("  held out %-18s %.3f mm %.4f deg %.3f px\n", m.solution.method.c_str(), m.held_out.rms_mm, m.held_out.rms_deg, m.held_out.rms_residual);
  std::printf("  held out %-18s %.3f mm %.4f deg %.3f px\n", "refined", r.refined_held_out.rms_mm, r.refined_held_out.rms_deg,
              r.refined_held_out.rms_residual);
}

TEST(RealData, FrankaEyeInHandBoardSpreadsNoMoreThanWithAnyClosedForm) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  EXPECT_EQ(cam.width, 640);
  const std::vector<Station> st = franka_stations();
  ASSERT_EQ(st.size(), 8u);
  const HandEyeResult r = calibrate_hand_eye(st, &cam);
  double best_mm = 1e9, best_deg = 1e9;
  for (const auto& m : r.methods)
    if (m.solution.ok) best_mm = std::min(best_mm, m.spread_mm), best_deg = std::min(best_deg, m.spread_deg);
  for (const auto& m : r.methods)
    std::printf("%-18s %s spread %.3f mm %.4f deg\n", m.solution.method.c_str(), m.solution.ok ? "ok" : "FAILED", m.spread_mm, m.spread_deg);
  std::printf("%-18s    spread %.3f mm %.4f deg, rms %.3f px\n", "refined", r.refined_spread_mm, r.refined_spread_deg, r.rms);
  print_held_out(r);
  // The poses taken as exact, the fit trades 3 deg of rotation for the arm's position errors, and a left-out
  // station's board is seen 1.8 deg from where it predicts (0.7 with the closed forms): the report says so.
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || (w.reason.find("predicts a station left out") != std::string::npos &&
                                                       w.remedy.find("--exact-poses") != std::string::npos);
  EXPECT_TRUE(warned);
  EXPECT_LE(r.refined_spread_mm, best_mm);
  // The residual is dominated by the arm's own pose error (millimetres at the flange), not by the corners.
  EXPECT_LT(r.rms, 10.0);
  EXPECT_TRUE(r.leave_one_out.done);
  EXPECT_TRUE(r.shuffled.done);
}

// The corners' and the arm's SDs estimated from the data (variance components): the same from two starts,
// and the board's position spreads less than with any closed form (its orientation: docs/calibration.md).
TEST(RealData, FrankaVarianceComponentsDoNotDependOnTheStart) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  const std::vector<Station> st = franka_stations();
  ASSERT_EQ(st.size(), 8u);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false, o.estimate_variances = true;
  o.robot_sd_mm = 1, o.robot_sd_deg = 0.1;
  const HandEyeResult a = calibrate_hand_eye(st, &cam, o);
  o.robot_sd_mm = 5, o.robot_sd_deg = 0.5;
  const HandEyeResult b = calibrate_hand_eye(st, &cam, o);
  ASSERT_TRUE(a.variances.converged && b.variances.converged) << a.variances.note << " / " << b.variances.note;
  std::printf("estimated: corners %.4f px, arm %.3f mm %.4f deg; spread %.3f mm %.4f deg\n", a.variances.observation_sd, a.variances.robot_sd_mm,
              a.variances.robot_sd_deg, a.refined_spread_mm, a.refined_spread_deg);
  EXPECT_NEAR(a.variances.robot_sd_mm, b.variances.robot_sd_mm, 0.01 * a.variances.robot_sd_mm);
  EXPECT_NEAR(a.variances.robot_sd_deg, b.variances.robot_sd_deg, 0.01 * a.variances.robot_sd_deg);
  EXPECT_NEAR(a.variances.observation_sd, b.variances.observation_sd, 1e-3);
  EXPECT_LT(pose_difference(a.fTc, b.fTc).first, 0.01);
  double best_mm = 1e9;
  for (const auto& m : a.methods)
    if (m.solution.ok) best_mm = std::min(best_mm, m.spread_mm);
  EXPECT_LE(a.refined_spread_mm, best_mm);
}

// Why the orientation spread cannot rank a method that uses the corners' positions: it is, to second order,
// the quantity Horaud's method minimises (the sum over all station pairs of the squared angle between the
// target orientations they imply, which is n times the squared spread about the mean). Found independently here:
// each station's board pose by cv::solvePnP, the spread minimised over fRc by a coordinate search.
TEST(RealData, TheOrientationSpreadIsWhatHoraudsRotationMinimises) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  const std::vector<Station> st = franka_stations();
  ASSERT_EQ(st.size(), 8u);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  const HandEyeResult r = calibrate_hand_eye(st, &cam, o);
  std::vector<Mat3> bRf, cRo;
  for (const Station& s : st) {
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (std::size_t j = 0; j < s.target_mm.size(); ++j)
      obj.emplace_back(s.target_mm[j].x(), s.target_mm[j].y(), 0), img.emplace_back(s.image_px[j].x(), s.image_px[j].y());
    const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    cv::Mat rvec, tvec, R;
    ASSERT_TRUE(cv::solvePnP(obj, img, K, cv::Mat(cam.dist), rvec, tvec));
    cv::Rodrigues(rvec, R);
    Mat3 m;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m(a, b) = R.at<double>(a, b);
    bRf.push_back(s.bTf.linear()), cRo.push_back(m);
  }
  // RMS angle of bRf X cRo to their mean (the normalised sum of quaternions, signs aligned with the first).
  auto spread = [&](const Mat3& X) {
    std::vector<Eigen::Quaterniond> q;
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < bRf.size(); ++i) {
      q.emplace_back(bRf[i] * X * cRo[i]);
      if (q.back().coeffs().dot(q.front().coeffs()) < 0) q.back().coeffs() *= -1;
      sum += q.back().coeffs();
    }
    const Eigen::Quaterniond mean(sum.normalized());
    double ss = 0;
    for (const auto& qi : q) ss += std::pow(rad2deg(qi.angularDistance(mean)), 2);
    return std::sqrt(ss / double(q.size()));
  };
  auto minimise = [&](Mat3 X) {
    double best = spread(X);
    for (double step = deg2rad(0.5); step > 1e-10;) {
      bool better = false;
      for (int a = 0; a < 3; ++a)
        for (double sign : {-1.0, 1.0}) {
          const Mat3 Y = rotation_from_vector(sign * step * Vec3::Unit(a)) * X;
          const double v = spread(Y);
          if (v < best) best = v, X = Y, better = true;
        }
      if (!better) step *= 0.5;
    }
    return X;
  };
  const Mat3 from_refined = minimise(r.fTc.linear());
  const Mat3 from_far = minimise(rotation_from_vector(deg2rad(3.0) * Vec3(1, 1, 0).normalized()) * r.fTc.linear());
  EXPECT_LT(rotation_angle_deg(from_refined, from_far), 1e-3);  // one minimum
  const double least = spread(from_refined);
  const MethodResult* horaud = nullptr;
  for (const auto& m : r.methods)
    if (m.solution.method == "opencv-horaud") horaud = &m;
  ASSERT_TRUE(horaud && horaud->solution.ok);
  const double horaud_deg = spread(horaud->solution.fTc.linear()), refined_deg = spread(r.fTc.linear());
  std::printf("orientation spread: least %.5f deg; Horaud's rotation %.5f deg (%.5f deg from the minimiser); the refined %.5f deg (%.4f deg from it)\n",
              least, horaud_deg, rotation_angle_deg(horaud->solution.fTc.linear(), from_refined), refined_deg,
              rotation_angle_deg(r.fTc.linear(), from_refined));
  EXPECT_NEAR(horaud_deg, horaud->spread_deg, 1e-3);  // the solver's spread, computed the same way
  EXPECT_LT(horaud_deg - least, 1e-4);
  EXPECT_LT(rotation_angle_deg(horaud->solution.fTc.linear(), from_refined), 0.01);
  EXPECT_GT(rotation_angle_deg(r.fTc.linear(), from_refined), 0.1);  // the corners' positions pull the refinement off it
}

// The comparison the spread cannot make: each station predicted from the others. With the board's size that the
// robot's motion fits (what the scale warning says to use) and the arm's SDs estimated, the refined fTc
// predicts a left-out station's board better than every closed form: position, orientation and pixels.
TEST(RealData, WithTheBoardSizeThatFitsTheRefinedPredictsLeftOutStationsBest) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  SolverOptions o;
  o.shuffles = 0, o.estimate_variances = true;
  const HandEyeResult stated = calibrate_hand_eye(franka_stations(), &cam, o);
  const double fits_mm = 23.6 * stated.fitted_scale;
  std::printf("board stated 23.6 mm (the motion fits %.3f mm):\n", fits_mm);
  print_held_out(stated);
  EXPECT_GT(fits_mm, 25.5);  // the scale warning's 11-13 %
  const HandEyeResult r = calibrate_hand_eye(franka_stations(fits_mm), &cam, o);
  std::printf("board %.3f mm: fitted scale %.4f\n", fits_mm, r.fitted_scale);
  print_held_out(r);
  EXPECT_NEAR(r.fitted_scale, 1.0, 0.02);
  for (const auto& w : r.warnings) EXPECT_EQ(w.reason.find("predicts a station left out"), std::string::npos) << w.reason;
  ASSERT_TRUE(r.refined_held_out.done);
  EXPECT_EQ(r.refined_held_out.stations, 8);
  for (const auto& m : r.methods) {
    if (!m.solution.ok) continue;
    ASSERT_TRUE(m.held_out.done) << m.solution.method;
    EXPECT_LT(r.refined_held_out.rms_mm, m.held_out.rms_mm) << m.solution.method;
    EXPECT_LT(r.refined_held_out.rms_deg, m.held_out.rms_deg) << m.solution.method;
    EXPECT_LT(r.refined_held_out.rms_residual, m.held_out.rms_residual) << m.solution.method;
  }
}

}  // namespace
}  // namespace humanpt::handeye
