// Closed-form hand-eye methods (closed_form.hpp), each behind its own guard: OpenCV's issues report NaN from
// Andreff and exceptions on near-degenerate data, and one failing method must not hide the others.
#include <humanpt/handeye/closed_form.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include <fcntl.h>
#include <unistd.h>
#include <stdexcept>

namespace humanpt::handeye {
namespace {

// A result is usable when every entry is finite and the rotation is one (OpenCV's Andreff can return an
// unnormalised matrix or NaN without saying so).
std::string pose_problem(const Pose& p) {
  if (!p.matrix().allFinite()) return "returned non-finite numbers (NaN)";
  const Mat3 R = p.linear();
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.5)
    return "returned a matrix that is not a rotation";
  if (p.translation().norm() > 1e7) return "returned a translation beyond 10 km";
  return "";
}

}  // namespace

std::vector<int> stations_with_rotation(const std::vector<Pose>& bTf, double min_rotation_deg) {
  std::vector<int> kept;
  for (int i = 0; i < static_cast<int>(bTf.size()); ++i) {
    bool far = true;
    for (int k : kept)
      if (rotation_angle_deg(bTf[k].linear(), bTf[i].linear()) < min_rotation_deg) far = false;
    if (far) kept.push_back(i);
  }
  return kept;
}

std::vector<ClosedFormResult> closed_form_solutions(const std::vector<Pose>& bTf, const std::vector<Pose>& cTo) {
  if (bTf.size() != cTo.size()) throw std::invalid_argument("closed_form_solutions: bTf and cTo differ in size");
  if (bTf.size() < 3) throw std::invalid_argument("closed_form_solutions: fewer than 3 stations");
  std::vector<cv::Mat> R_g2b, t_g2b, R_t2c, t_t2c;
  std::vector<vpHomogeneousMatrix> rMe, cMo;
  for (std::size_t i = 0; i < bTf.size(); ++i) {
    cv::Mat R, t;
    cv::eigen2cv(Mat3(bTf[i].linear()), R), cv::eigen2cv(Vec3(bTf[i].translation()), t);
    R_g2b.push_back(R.clone()), t_g2b.push_back(t.clone());
    cv::eigen2cv(Mat3(cTo[i].linear()), R), cv::eigen2cv(Vec3(cTo[i].translation()), t);
    R_t2c.push_back(R.clone()), t_t2c.push_back(t.clone());
    // ViSP's tools work in metres; its VVS stage has thresholds in those units.
    vpHomogeneousMatrix a, b;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a[r][c] = bTf[i].linear()(r, c), b[r][c] = cTo[i].linear()(r, c);
      a[r][3] = bTf[i].translation()(r) / 1000.0, b[r][3] = cTo[i].translation()(r) / 1000.0;
    }
    rMe.push_back(a), cMo.push_back(b);
  }
  const std::pair<const char*, cv::HandEyeCalibrationMethod> methods[] = {
      {"opencv-tsai", cv::CALIB_HAND_EYE_TSAI},         {"opencv-park", cv::CALIB_HAND_EYE_PARK},
      {"opencv-horaud", cv::CALIB_HAND_EYE_HORAUD},     {"opencv-andreff", cv::CALIB_HAND_EYE_ANDREFF},
      {"opencv-daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS}};
  std::vector<ClosedFormResult> out;
  for (const auto& [name, method] : methods) {
    ClosedFormResult r;
    r.method = name;
    try {
      cv::Mat R, t;
      cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R, t, method);
      if (R.rows != 3 || R.cols != 3 || t.total() != 3) {
        r.failure = "returned no 3x3 rotation";
      } else {
        Mat3 Re;
        Vec3 te;
        cv::Mat R64, t64;
        R.convertTo(R64, CV_64F), t.reshape(1, 3).convertTo(t64, CV_64F);
        cv::cv2eigen(R64, Re), cv::cv2eigen(t64, te);
        r.fTc.linear() = Re, r.fTc.translation() = te;
        r.failure = pose_problem(r.fTc);
        r.ok = r.failure.empty();
      }
    } catch (const cv::Exception& e) {
      r.failure = std::string("threw: ") + e.err;
    }
    out.push_back(r);
  }
  ClosedFormResult v;
  v.method = "visp";
  try {
    vpHomogeneousMatrix eMc;
    // ViSP 3.5 prints its intermediate residuals on stdout (iostream and stdio); the report has them, so the
    // process's stdout is pointed at /dev/null for the call.
    std::fflush(stdout);
    std::cout.flush();
    const int saved = ::dup(STDOUT_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved >= 0 && null_fd >= 0) ::dup2(null_fd, STDOUT_FILENO);
    auto restore = [&] {
      std::cout.flush();
      std::fflush(stdout);
      if (saved >= 0) ::dup2(saved, STDOUT_FILENO), ::close(saved);
      if (null_fd >= 0) ::close(null_fd);
    };
    int status = -1;
    try {
      status = vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
    } catch (...) {
      restore();
      throw;
    }
    restore();
    Pose p = Pose::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.linear()(r, c) = eMc[r][c];
      p.translation()(r) = eMc[r][3] * 1000.0;
    }
    v.fTc = p;
    if (status != 0) v.failure = "vpHandEyeCalibration::calibrate returned " + std::to_string(status);
    else v.failure = pose_problem(p);
    v.ok = v.failure.empty();
  } catch (const std::exception& e) {
    v.failure = std::string("threw: ") + e.what();
  }
  out.push_back(v);
  return out;
}

}  // namespace humanpt::handeye
