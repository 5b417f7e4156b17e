// psvs.yaml and OpenCV's stereo files (psvs_files.hpp).
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace humanpt::calib {
namespace {
cv::Mat K_of(const CameraModel& c) { return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1); }
cv::Mat D_of(const CameraModel& c) {
  cv::Mat D(1, 5, CV_64F);
  for (int k = 0; k < 5; ++k) D.at<double>(k) = c.dist[size_t(k)];
  return D;
}
}  // namespace

std::string psvs_yaml(const StereoResult& s, const SplitterSpec& sp, const MirrorCheck& check) {
  const RefractionShift pred = refraction_shift(sp.thickness_mm, sp.refraction_index, sp.omega1_deg);
  // The numbers of the PSVS's one-lens fit when there is one (stereo.hpp), else the per-view models'.
  const bool one_lens = s.psvs.fitted;
  const CameraModel& r = one_lens ? s.psvs.right : s.right.camera;
  const CameraModel& l = one_lens ? s.psvs.left : s.left.camera;
  const cv::Vec3d T = one_lens ? s.psvs.T_mm : s.T_mm;
  const cv::Vec3d rvec = rotation_vector(one_lens ? s.psvs.R : s.R);
  const double kDeg = 180.0 / M_PI;
  std::array<double, 5> dist;
  for (size_t k = 0; k < 5; ++k) dist[k] = one_lens ? s.psvs.dist[k] : r.dist[k];
  std::ostringstream os;
  os << std::setprecision(10);
  os << "# humanpt calibrate-psvs: the two virtual cameras from " << s.pairs << " board pairs (RMS "
     << std::setprecision(3) << s.rms_px << " px with a lens per view";
  if (one_lens) os << ", " << s.psvs.rms_px << " px with the PSVS's one lens, whose numbers follow";
  os << ").\n"
     << "# Relative pose, X_left = R X_right + T: T = (" << T[0] << ", " << T[1] << ", " << T[2]
     << ") mm, SD (" << s.sd[3] << ", " << s.sd[4] << ", " << s.sd[5] << ") mm\n"
     << "# rotation about x y z: " << rvec[0] * kDeg << " " << rvec[1] * kDeg << " " << rvec[2] * kDeg << " deg (SD "
     << s.sd[0] << " " << s.sd[1] << " " << s.sd[2] << ")\n"
     << "# measured   b + m = T.x = " << T[0] << " mm, l = -T.z = " << -T[2] << " mm, vertical offset T.y = "
     << T[1] << " mm\n"
     << "# eq. 5-6    d = " << sp.thickness_mm << " mm, n = " << sp.refraction_index << ", omega1 = " << sp.omega1_deg
     << " deg: m = " << pred.m_mm << " mm, l = " << pred.l_mm << " mm; so b = T.x - m\n"
     << "# mirror check at " << check.working_distance_mm << " mm: vertical disparity " << check.vertical_disparity_px
     << " px, parallel model " << (check.parallel_model_holds ? "holds" : "does NOT hold") << " within "
     << check.tolerance_px << " px\n"
     << "# each view's own lens (OpenCV, about its own centre): right [" << s.right.camera.dist[0] << ", "
     << s.right.camera.dist[1] << ", " << s.right.camera.dist[2] << ", " << s.right.camera.dist[3] << ", "
     << s.right.camera.dist[4] << "], left [" << s.left.camera.dist[0] << ", " << s.left.camera.dist[1] << ", "
     << s.left.camera.dist[2] << ", " << s.left.camera.dist[3] << ", " << s.left.camera.dist[4] << "]\n";
  os << std::setprecision(10) << "psvs:\n"
     << "  image_width: " << r.width << "\n  image_height: " << r.height << "\n"
     << "  au: " << r.fx << "\n  av: " << r.fy << "\n"
     << "  au_left: " << l.fx << "\n  av_left: " << l.fy << "\n"
     << "  u0R: " << r.cx << "\n  v0R: " << r.cy << "\n"
     << "  u0L: " << l.cx << "\n  v0L: " << l.cy << "\n"
     << "  b: " << T[0] - pred.m_mm << "\n"
     << "  mirror_thickness: " << sp.thickness_mm << "\n  refraction_index: " << sp.refraction_index << "\n"
     << "  omega1_deg: " << sp.omega1_deg << "\n"
     << "  distortion: [" << dist[0] << ", " << dist[1] << ", " << dist[2] << ", " << dist[3] << ", " << dist[4] << "]\n"
     << "  u0: " << (one_lens ? s.psvs.u0 : r.cx) << "\n  v0: " << (one_lens ? s.psvs.v0 : r.cy) << "\n"
     // The measured rotation, always: with it the model is the general two-view one (psvs_model.hpp), so a rig
     // whose mirrors are out of tolerance still pairs and triangulates right; aligned mirrors give ~0.
     << "  left_rotation_deg: [" << -rvec[0] * kDeg << ", " << -rvec[1] * kDeg << ", " << -rvec[2] * kDeg << "]\n";
  // The numbers' SDs, so that a later calibration of the same rig (calibrate-cell's cross-check) can say
  // whether the two agree within both uncertainties. Beside the psvs section, which alone is read as the model.
  std::array<double, 12> sd{};  // au av au_left av_left u0R v0R u0L v0L b, then the rotation about x y z (deg)
  bool have = false;
  const auto& C = s.psvs.covariance;
  constexpr int n = PsvsLensFit::kParams;
  if (one_lens && C.size() == size_t(n * n)) {
    const int index[9] = {0, 1, 2, 3, 4, 5, 6, 7, 16};  // stereo.hpp's order; b = T.x - m with m fixed
    const int order[9] = {0, 1, 4, 5, 2, 3, 6, 7, 8};   // au av au_left av_left u0R v0R u0L v0L b
    for (int k = 0; k < 9; ++k) sd[size_t(order[k])] = std::sqrt(std::max(0.0, C[size_t(index[k] * n + index[k])]));
    for (int k = 0; k < 3; ++k) sd[size_t(9 + k)] = kDeg * std::sqrt(std::max(0.0, C[size_t((13 + k) * n + 13 + k)]));
    have = true;
  } else if (!one_lens) {
    // Each view's own calibration's SDs (the numbers above are its values), and the pair's for T and R.
    const auto& R = s.right.sd;
    const auto& L = s.left.sd;
    sd = {R[0], R[1], L[0], L[1], R[2], R[3], L[2], L[3], s.sd[3], s.sd[0], s.sd[1], s.sd[2]};
    have = true;
  }
  // Only SDs that were computed: a covariance that failed leaves zeros, which a reader would take as exact.
  bool finite = have;
  for (double v : sd) finite = finite && std::isfinite(v) && v > 0;
  if (finite) {
    const char* names[8] = {"au", "av", "au_left", "av_left", "u0R", "v0R", "u0L", "v0L"};
    os << std::setprecision(6) << "# standard deviations of the numbers above (px, mm, deg), from the fit's covariance\n"
       << "psvs_sd:\n";
    for (int k = 0; k < 8; ++k) os << "  " << names[k] << ": " << sd[size_t(k)] << "\n";
    os << "  b: " << sd[8] << "\n"
       << "  left_rotation_deg: [" << sd[9] << ", " << sd[10] << ", " << sd[11] << "]\n";
  }
  return os.str();
}

void write_opencv_stereo(const std::string& ipath, const std::string& epath, const StereoResult& s) {
  const CameraModel& r = s.right.camera;
  const CameraModel& l = s.left.camera;
  {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "image_width" << r.width << "image_height" << r.height;
    fs << "M1" << K_of(r) << "D1" << D_of(r) << "M2" << K_of(l) << "D2" << D_of(l);
    write_file_atomic(ipath, fs.releaseAndGetString());
  }
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K_of(r), D_of(r), K_of(l), D_of(l), cv::Size(r.width, r.height), cv::Mat(s.R), cv::Mat(s.T_mm), R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, -1);
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "R" << cv::Mat(s.R) << "T" << cv::Mat(s.T_mm) << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
  write_file_atomic(epath, fs.releaseAndGetString());
}

StereoResult read_opencv_stereo(const std::string& ipath, const std::string& epath) {
  // OpenCV asserts on malformed nodes (a root that is not a map, a key that is not a matrix): each key is
  // read on its own, so that the error names the file and the key; every value must be finite.
  auto mat = [](cv::FileStorage& fs, const std::string& p, const char* key, int rows, int cols) {
    cv::Mat m = read_small_matrix(fs, p, key, rows * cols);
    if (int(m.total()) != rows * cols || m.channels() != 1)
      throw std::runtime_error(p + ": " + key + ": expected " + std::to_string(rows) + "x" + std::to_string(cols) + " values");
    m.convertTo(m, CV_64F);
    if (!cv::checkRange(m)) throw std::runtime_error(p + ": " + key + ": expected finite numbers");
    return m.reshape(1, rows);
  };
  StereoResult s;
  cv::FileStorage in = open_file_storage(ipath);
  const int w = read_int(in, ipath, "image_width"), h = read_int(in, ipath, "image_height");
  if (w <= 0 || h <= 0) throw std::runtime_error(ipath + ": image_width, image_height: expected positive sizes");
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat K = mat(in, ipath, cam ? "M2" : "M1", 3, 3), D = mat(in, ipath, cam ? "D2" : "D1", 1, 5);
    CameraModel& c = cam ? s.left.camera : s.right.camera;
    c.width = w, c.height = h;
    c.fx = K.at<double>(0, 0), c.fy = K.at<double>(1, 1), c.cx = K.at<double>(0, 2), c.cy = K.at<double>(1, 2);
    if (!(c.fx > 0 && c.fy > 0)) throw std::runtime_error(ipath + ": " + (cam ? "M2" : "M1") + ": expected positive fx, fy");
    for (int k = 0; k < 5; ++k) c.dist[size_t(k)] = D.at<double>(k);
  }
  cv::FileStorage ex = open_file_storage(epath);
  const cv::Mat R = mat(ex, epath, "R", 3, 3), T = mat(ex, epath, "T", 3, 1);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s.R(i, j) = R.at<double>(i, j);
    s.T_mm[i] = T.at<double>(i);
  }
  return s;
}

}  // namespace humanpt::calib
