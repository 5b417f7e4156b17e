// psvs.yaml and OpenCV's stereo files (psvs_files.hpp).
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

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
  const CameraModel& r = s.right.camera;
  const CameraModel& l = s.left.camera;
  std::ostringstream os;
  os << std::setprecision(10);
  os << "# humanpt calibrate-psvs: the two virtual cameras from " << s.pairs << " board pairs (RMS "
     << std::setprecision(3) << s.rms_px << " px).\n"
     << "# Relative pose, X_left = R X_right + T: T = (" << s.T_mm[0] << ", " << s.T_mm[1] << ", " << s.T_mm[2]
     << ") mm, SD (" << s.sd[3] << ", " << s.sd[4] << ", " << s.sd[5] << ") mm\n"
     << "# rotation about x y z: " << check.rx_deg << " " << check.ry_deg << " " << check.rz_deg << " deg (SD " << s.sd[0]
     << " " << s.sd[1] << " " << s.sd[2] << ")\n"
     << "# measured   b + m = T.x = " << s.T_mm[0] << " mm, l = -T.z = " << -s.T_mm[2] << " mm, vertical offset T.y = "
     << s.T_mm[1] << " mm\n"
     << "# eq. 5-6    d = " << sp.thickness_mm << " mm, n = " << sp.refraction_index << ", omega1 = " << sp.omega1_deg
     << " deg: m = " << pred.m_mm << " mm, l = " << pred.l_mm << " mm; so b = T.x - m\n"
     << "# mirror check at " << check.working_distance_mm << " mm: vertical disparity " << check.vertical_disparity_px
     << " px, parallel model " << (check.parallel_model_holds ? "holds" : "does NOT hold") << " within "
     << check.tolerance_px << " px\n"
     << "# distortion: the right view's lens about its own centre (u0, v0); the left view's own estimate:\n#   ["
     << l.dist[0] << ", " << l.dist[1] << ", " << l.dist[2] << ", " << l.dist[3] << ", " << l.dist[4] << "]\n";
  os << std::setprecision(10) << "psvs:\n"
     << "  image_width: " << r.width << "\n  image_height: " << r.height << "\n"
     << "  au: " << r.fx << "\n  av: " << r.fy << "\n"
     << "  au_left: " << l.fx << "\n  av_left: " << l.fy << "\n"
     << "  u0R: " << r.cx << "\n  v0R: " << r.cy << "\n"
     << "  u0L: " << l.cx << "\n  v0L: " << l.cy << "\n"
     << "  b: " << s.T_mm[0] - pred.m_mm << "\n"
     << "  mirror_thickness: " << sp.thickness_mm << "\n  refraction_index: " << sp.refraction_index << "\n"
     << "  omega1_deg: " << sp.omega1_deg << "\n"
     << "  distortion: [" << r.dist[0] << ", " << r.dist[1] << ", " << r.dist[2] << ", " << r.dist[3] << ", " << r.dist[4] << "]\n"
     << "  u0: " << r.cx << "\n  v0: " << r.cy << "\n"
     // The measured rotation, always: with it the model is the general two-view one (psvs_model.hpp), so a rig
     // whose mirrors are out of tolerance still pairs and triangulates right; aligned mirrors give ~0.
     << "  left_rotation_deg: [" << -check.rx_deg << ", " << -check.ry_deg << ", " << -check.rz_deg << "]\n";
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
  auto open = [](const std::string& p) {
    cv::FileStorage fs;
    if (!std::filesystem::exists(p)) throw std::runtime_error(p + ": no such file");
    try {
      if (!fs.open(p, cv::FileStorage::READ)) throw std::runtime_error(p + ": cannot open");
    } catch (const cv::Exception& e) {
      throw std::runtime_error(p + ": not an OpenCV YAML/XML file: " + e.what());
    }
    return fs;
  };
  auto mat = [](cv::FileStorage& fs, const std::string& p, const char* key, int rows, int cols) {
    cv::Mat m;
    fs[key] >> m;
    if (int(m.total()) != rows * cols)
      throw std::runtime_error(p + ": " + key + ": expected " + std::to_string(rows) + "x" + std::to_string(cols) + " values");
    m.convertTo(m, CV_64F);
    return m.reshape(1, rows);
  };
  StereoResult s;
  cv::FileStorage in = open(ipath);
  int w = 0, h = 0;
  in["image_width"] >> w;
  in["image_height"] >> h;
  if (w <= 0 || h <= 0) throw std::runtime_error(ipath + ": image_width, image_height: expected positive sizes");
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat K = mat(in, ipath, cam ? "M2" : "M1", 3, 3), D = mat(in, ipath, cam ? "D2" : "D1", 1, 5);
    CameraModel& c = cam ? s.left.camera : s.right.camera;
    c.width = w, c.height = h;
    c.fx = K.at<double>(0, 0), c.fy = K.at<double>(1, 1), c.cx = K.at<double>(0, 2), c.cy = K.at<double>(1, 2);
    for (int k = 0; k < 5; ++k) c.dist[size_t(k)] = D.at<double>(k);
  }
  cv::FileStorage ex = open(epath);
  const cv::Mat R = mat(ex, epath, "R", 3, 3), T = mat(ex, epath, "T", 3, 1);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s.R(i, j) = R.at<double>(i, j);
    s.T_mm[i] = T.at<double>(i);
  }
  return s;
}

}  // namespace humanpt::calib
