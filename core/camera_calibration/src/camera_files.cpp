// Camera files (OpenCV YAML, ViSP XML) and the text report.
#include <humanpt/camera_calibration/camera_files.hpp>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <new>
#include <stdexcept>

namespace humanpt::calib {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot create (" + std::strerror(errno) + ")");
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(tmp + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the finished file into place (" + why + ")");
  }
}

void write_opencv_camera(const std::string& path, const CalibrationResult& r, const BoardSpec& board) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  char when[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%c", std::gmtime(&now));
  fs << "calibration_time" << when;
  fs << "nr_of_frames" << r.used_views();
  fs << "image_width" << r.camera.width << "image_height" << r.camera.height;
  fs << "board_type" << to_string(board.kind);
  fs << "board_width" << board.cols << "board_height" << board.rows << "square_size" << board.square_mm;
  if (board.kind == BoardKind::squares) fs << "pitch" << board.pitch_mm;
  fs << "flags" << 0;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << r.camera.fx, 0, r.camera.cx, 0, r.camera.fy, r.camera.cy, 0, 0, 1);
  cv::Mat D(1, 5, CV_64F);
  for (int k = 0; k < 5; ++k) D.at<double>(k) = r.camera.dist[size_t(k)];
  fs << "camera_matrix" << K << "distortion_coefficients" << D;
  cv::Mat sd(1, 9, CV_64F);
  for (int k = 0; k < 9; ++k) sd.at<double>(k) = r.sd[size_t(k)];
  fs << kStdDevKey << sd;
  // The full covariance (the parameters are correlated: fx with fy, the principal point with the tilts'
  // distortion terms): what calibrate-handeye's prior on the intrinsics uses. An extra key that OpenCV's
  // readers of this layout ignore.
  const cv::Mat cov = cv::Mat(9, 9, CV_64F, const_cast<double*>(r.covariance.data())).clone();
  fs << kCovarianceKey << cov;
  fs << "avg_reprojection_error" << r.rms_px;
  cv::Mat per_view(r.used_views(), 1, CV_64F), ext(r.used_views(), 6, CV_64F);
  int row = 0;
  for (const auto& v : r.views) {
    if (!v.used) continue;
    per_view.at<double>(row) = v.rms_px;
    for (int k = 0; k < 3; ++k) ext.at<double>(row, k) = v.rvec[k], ext.at<double>(row, 3 + k) = v.tvec_mm[k];
    ++row;
  }
  fs << "per_view_reprojection_errors" << per_view;
  fs.writeComment("a set of 6-tuples (rotation vector + translation vector, mm) for each used view");
  fs << "extrinsic_parameters" << ext;
  fs << "view_names" << "[";
  for (const auto& v : r.views)
    if (v.used) fs << v.name;
  fs << "]";
  write_file_atomic(path, fs.releaseAndGetString());
}

cv::FileStorage open_file_storage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  {
    // A text format: OpenCV 4.6's XML parser reads past a NUL byte and faults (SIGSEGV in
    // FileStorage::Impl::open, found by fuzz_files), so a file with one is refused before it is parsed.
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.find('\0') != std::string::npos)
      throw std::runtime_error(path + ": not an OpenCV YAML/XML file (a NUL byte at offset " +
                               std::to_string(bytes.find('\0')) + ": not a text file)");
    // The same parser faults on malformed XML without one (`<?xml ...?>` then `>48  <`): only YAML is read.
    // Every file this project writes, and OpenCV's calibration samples', is YAML.
    const auto first = bytes.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && bytes[first] == '<')
      throw std::runtime_error(path + ": an OpenCV XML file is not read (OpenCV 4.6's XML parser faults on malformed "
                               "ones); write it as YAML (cv::FileStorage with a .yaml name)");
  }
  cv::FileStorage fs;
  bool open = false;
  try {
    open = fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not an OpenCV YAML/XML file (" + e.err + ")");
  } catch (const std::exception& e) {  // std::length_error, std::bad_alloc from the parser
    throw std::runtime_error(path + ": not an OpenCV YAML/XML file (" + e.what() + ")");
  }
  if (!open) throw std::runtime_error(path + ": cannot open");
  return fs;
}

namespace {
// Runs one read of a FileStorage node: OpenCV asserts (cv::Exception) on malformed nodes, and its parser
// throws std::length_error or std::bad_alloc on some hostile files; each becomes "<where>cannot read (...)".
template <class Read>
auto guarded_read(const std::string& where, Read read) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(where + "cannot read (" + e.err + ")");
  } catch (const std::length_error& e) {
    throw std::runtime_error(where + "cannot read (" + e.what() + ")");
  } catch (const std::bad_alloc& e) {
    throw std::runtime_error(where + "cannot read (" + e.what() + ")");
  }
}
}  // namespace

int read_int(const cv::FileStorage& fs, const std::string& path, const char* key) {
  return guarded_read(path + ": " + key + ": ", [&] {
    int v = 0;
    fs[key] >> v;
    return v;
  });
}

cv::Mat read_small_matrix(const cv::FileStorage& fs, const std::string& path, const char* key, int max_values) {
  const std::string where = path + ": " + key + ": ";
  return guarded_read(where, [&] {
    cv::Mat m;
    const cv::FileNode n = fs[key];
    if (n.empty() || n.isNone()) return m;
    if (!n.isMap()) throw std::runtime_error(where + "expected an !!opencv-matrix (rows, cols, dt, data)");
    const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
    if (!rows.isInt() || !cols.isInt()) throw std::runtime_error(where + "rows, cols: expected integers");
    const long long r = int(rows), c = int(cols);
    if (r < 0 || c < 0 || r * c > max_values)
      throw std::runtime_error(where + "expected at most " + std::to_string(max_values) + " values, the file states " +
                               std::to_string(r) + " x " + std::to_string(c));
    if (!data.isSeq() || (long long)data.size() != r * c)
      throw std::runtime_error(where + "data: expected " + std::to_string(r * c) + " values");
    n >> m;
    return m;
  });
}

CameraModel read_opencv_camera(const std::string& path) {
  cv::FileStorage fs = open_file_storage(path);
  CameraModel c;
  cv::Mat K, D;
  // OpenCV asserts on malformed nodes: each key read on its own, so that the error names the key.
  K = read_small_matrix(fs, path, "camera_matrix", 9);
  D = read_small_matrix(fs, path, "distortion_coefficients", 5);
  c.width = read_int(fs, path, "image_width");
  c.height = read_int(fs, path, "image_height");
  if (K.rows != 3 || K.cols != 3) throw std::runtime_error(path + ": camera_matrix: expected a 3x3 matrix");
  if (D.total() != 4 && D.total() != 5)
    throw std::runtime_error(path + ": distortion_coefficients: expected 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
  if (c.width <= 0 || c.height <= 0) throw std::runtime_error(path + ": image_width, image_height: expected positive sizes");
  if (K.channels() != 1 || D.channels() != 1) throw std::runtime_error(path + ": camera_matrix, distortion_coefficients: expected one channel");
  K.convertTo(K, CV_64F);
  D.convertTo(D, CV_64F);
  if (!cv::checkRange(K) || !cv::checkRange(D))
    throw std::runtime_error(path + ": camera_matrix, distortion_coefficients: expected finite numbers");
  c.fx = K.at<double>(0, 0), c.fy = K.at<double>(1, 1), c.cx = K.at<double>(0, 2), c.cy = K.at<double>(1, 2);
  if (!(c.fx > 0 && c.fy > 0)) throw std::runtime_error(path + ": camera_matrix: expected positive fx, fy");
  for (size_t k = 0; k < D.total(); ++k) c.dist[k] = D.at<double>(int(k));
  return c;
}

VispModels fit_visp_models(const CameraModel& c) {
  // Samples: pixels over the image and their rays under the five-coefficient model.
  std::vector<cv::Point2d> px, ray;
  const double step = std::max(4.0, std::min(c.width, c.height) / 40.0);
  for (double v = 0; v <= c.height - 1; v += step)
    for (double u = 0; u <= c.width - 1; u += step)
      if (const auto r = c.unproject_valid({u, v})) px.emplace_back(u, v), ray.push_back(*r);  // not where the lens folds
  VispModels m;
  // Best pinhole: u = u0 + px x, v = v0 + py y (two independent linear fits).
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::MatrixXd A(px.size(), 2);
    Eigen::VectorXd b(px.size());
    for (size_t i = 0; i < px.size(); ++i) {
      A(Eigen::Index(i), 0) = 1, A(Eigen::Index(i), 1) = axis ? ray[i].y : ray[i].x;
      b(Eigen::Index(i)) = axis ? px[i].y : px[i].x;
    }
    const Eigen::Vector2d s = A.colPivHouseholderQr().solve(b);
    (axis ? m.v0 : m.u0) = s(0);
    (axis ? m.py : m.px) = s(1);
  }
  // With distortion: ViSP's px, py, u0, v0 taken as ours, kud and kdu by linear least squares.
  m.pxd = c.fx, m.pyd = c.fy, m.u0d = c.cx, m.v0d = c.cy;
  double num = 0, den = 0, num2 = 0, den2 = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    const double x = ray[i].x, y = ray[i].y, r2 = x * x + y * y;
    // kud: u - u0 = px x (1 + kud r2)
    const double ax = c.fx * x * r2, ay = c.fy * y * r2;
    num += ax * (px[i].x - c.cx - c.fx * x) + ay * (px[i].y - c.cy - c.fy * y);
    den += ax * ax + ay * ay;
    // kdu: x = (u - u0) / px (1 + kdu r'2), r'2 from the distorted normalised point
    const double xd = (px[i].x - c.cx) / c.fx, yd = (px[i].y - c.cy) / c.fy, rd2 = xd * xd + yd * yd;
    num2 += xd * rd2 * (x - xd) + yd * rd2 * (y - yd);
    den2 += xd * rd2 * xd * rd2 + yd * rd2 * yd * rd2;
  }
  m.kud = den > 0 ? num / den : 0;
  m.kdu = den2 > 0 ? num2 / den2 : 0;
  for (size_t i = 0; i < px.size(); ++i) {
    const double x = ray[i].x, y = ray[i].y, r2 = x * x + y * y;
    m.max_error_without_px = std::max(m.max_error_without_px, std::hypot(m.u0 + m.px * x - px[i].x, m.v0 + m.py * y - px[i].y));
    m.max_error_kud_px = std::max(m.max_error_kud_px, std::hypot(c.cx + c.fx * x * (1 + m.kud * r2) - px[i].x,
                                                                 c.cy + c.fy * y * (1 + m.kud * r2) - px[i].y));
    const double xd = (px[i].x - c.cx) / c.fx, yd = (px[i].y - c.cy) / c.fy, rd2 = xd * xd + yd * yd;
    // The kdu error in px: the back-mapped ray against ours, scaled by the focal lengths.
    m.max_error_kdu_px = std::max(m.max_error_kdu_px, std::hypot(c.fx * (xd * (1 + m.kdu * rd2) - x), c.fy * (yd * (1 + m.kdu * rd2) - y)));
  }
  return m;
}

void write_visp_camera(const std::string& path, const CameraModel& c, const VispModels& m, const std::string& name) {
  std::ostringstream os;
  os << std::setprecision(12);
  os << "<?xml version=\"1.0\"?>\n<root>\n"
     << "  <!--Intrinsic camera parameters for ViSP's vpCameraParameters; read with vpXmlParserCamera::parse.-->\n"
     << "  <!--Written by humanpt calibrate-camera; the distortion model approximates k1 k2 p1 p2 k3 ("
     << "largest error kud " << std::setprecision(3) << m.max_error_kud_px << " px, kdu " << m.max_error_kdu_px
     << " px).-->\n"
     << std::setprecision(12) << "  <camera>\n    <name>" << name << "</name>\n"
     << "    <image_width>" << c.width << "</image_width>\n    <image_height>" << c.height << "</image_height>\n"
     << "    <model>\n      <type>perspectiveProjWithoutDistortion</type>\n"
     << "      <px>" << m.px << "</px>\n      <py>" << m.py << "</py>\n"
     << "      <u0>" << m.u0 << "</u0>\n      <v0>" << m.v0 << "</v0>\n    </model>\n"
     << "    <model>\n      <type>perspectiveProjWithDistortion</type>\n"
     << "      <px>" << m.pxd << "</px>\n      <py>" << m.pyd << "</py>\n"
     << "      <u0>" << m.u0d << "</u0>\n      <v0>" << m.v0d << "</v0>\n"
     << "      <kud>" << m.kud << "</kud>\n      <kdu>" << m.kdu << "</kdu>\n    </model>\n"
     << "  </camera>\n</root>\n";
  write_file_atomic(path, os.str());
}

std::string calibration_report(const CalibrationResult& r, const CrossValidation& xv, const VispModels& visp,
                               const BoardSpec& board, const std::vector<std::string>& unread, const std::string& uncertainty_png) {
  std::ostringstream os;
  os << std::fixed;
  os << "HumanPT camera calibration\n==========================\n";
  os << "board: " << to_string(board.kind) << " " << board.cols << " x " << board.rows << ", " << std::setprecision(2)
     << board.square_mm << " mm";
  if (board.kind == BoardKind::squares) os << ", pitch " << board.pitch_mm << " mm";
  os << "\nimage: " << r.camera.width << " x " << r.camera.height << " px\n";
  os << "views: " << r.used_views() << " used of " << r.views.size() + unread.size() << "\n\n";
  os << "Images\n------\n";
  for (const auto& u : unread) os << "  REJECTED  " << u << "\n";
  for (const auto& v : r.views) {
    os << "  " << (v.used ? "used     " : "REJECTED ") << " " << v.name;
    if (v.used || v.rms_px > 0) os << "  rms " << std::setprecision(3) << v.rms_px << " px";
    if (!v.used) os << "  (" << v.reason << ")";
    if (v.used && !v.left_out.empty()) {  // 1-based, as the worst-corner list names points
      os << "  (point" << (v.left_out.size() > 1 ? "s " : " ");
      for (size_t k = 0; k < v.left_out.size(); ++k) os << (k ? ", " : "") << v.left_out[k] + 1;
      os << " left out: further from the model than the point limit, a misfound corner)";
    }
    os << "\n";
  }
  os << "\nParameters (1 SD from the solver's covariance, residual sigma " << std::setprecision(3) << r.sigma_px
     << " px)\n----------\n";
  const double val[9] = {r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.camera.dist[0],
                         r.camera.dist[1], r.camera.dist[2], r.camera.dist[3], r.camera.dist[4]};
  for (int k = 0; k < 9; ++k)
    os << "  " << std::setw(3) << kParameterNames[size_t(k)] << " = " << std::setw(14) << std::setprecision(k < 4 ? 3 : 6)
       << val[k] << "  +- " << std::setprecision(k < 4 ? 3 : 6) << r.sd[size_t(k)] << (k < 4 ? " px" : "") << "\n";
  os << "  overall RMS " << std::setprecision(4) << r.rms_px << " px\n";
  const ProjectionUncertainty pu = projection_uncertainty(r.camera, r.covariance);
  const auto centre = projection_covariance(r.camera, r.covariance, {r.camera.cx, r.camera.cy});
  os << "\nProjection uncertainty (from the covariance: the RMS distance between where this model and the real\n"
        "camera put the same ray, px; " << uncertainty_png << " maps it)\n----------------------\n"
     << "  median " << std::setprecision(3) << pu.median_px << " px over the image, largest " << pu.max_px << " px at ("
     << std::setprecision(0) << pu.worst_px.x << ", " << pu.worst_px.y << "), at the principal point "
     << std::setprecision(3) << std::sqrt(std::max(0.0, centre[0] + centre[3])) << " px\n"
     << "  (where it is large the views did not pin the model down: add views with the board there, tilted;\n"
        "  a value near the principal point's is its SD, which only more views, more points and more tilt reduce)\n";
  if (pu.folded_fraction > 0)
    os << "  WARNING: in " << std::setprecision(1) << 100 * pu.folded_fraction
       << " % of the image the lens model folds back (its polynomial, fitted where the boards were, turns beyond\n"
          "  them): pixels there have no ray, and the model must not be used there. Take views with the board in those\n"
          "  parts of the image (" << uncertainty_png << " shows them in red).\n";
  os << "\nWorst corners\n-------------\n";
  std::vector<CornerResidual> worst = r.residuals;
  std::sort(worst.begin(), worst.end(), [](const CornerResidual& a, const CornerResidual& b) {
    return std::hypot(a.residual_px.x, a.residual_px.y) > std::hypot(b.residual_px.x, b.residual_px.y);
  });
  for (size_t i = 0; i < std::min<size_t>(10, worst.size()); ++i) {
    const auto& w = worst[i];
    os << "  " << r.views[size_t(w.view)].name << " point " << w.point << " at (" << std::setprecision(1)
       << w.observed_px.x << ", " << w.observed_px.y << ") residual " << std::setprecision(3)
       << std::hypot(w.residual_px.x, w.residual_px.y) << " px\n";
  }
  os << "\nCross-validation (two calibrations from alternate halves of the used views)\n"
     << "----------------\n";
  if (xv.done) {
    os << "  halves of " << xv.views_a << " and " << xv.views_b << " views: largest projection difference over the image "
       << std::setprecision(3) << xv.max_difference_px << " px, median " << xv.median_difference_px << " px\n"
       << "  after the best rotation between the two camera frames (the intrinsics alone): largest "
       << xv.max_difference_rotated_px << " px, median " << xv.median_difference_rotated_px << " px\n"
       << "  (a difference well above the RMS says the views do not pin the model down: add tilted views, board in the corners)\n";
  } else {
    os << "  not done: " << xv.reason << "\n";
  }
  os << "\nViSP models in camera.xml\n-------------------------\n"
     << "  without distortion: px " << std::setprecision(3) << visp.px << " py " << visp.py << " u0 " << visp.u0 << " v0 "
     << visp.v0 << ", largest error " << visp.max_error_without_px << " px\n"
     << "  with distortion: kud " << std::setprecision(6) << visp.kud << " kdu " << visp.kdu << ", largest error "
     << std::setprecision(3) << visp.max_error_kud_px << " px (projection), " << visp.max_error_kdu_px << " px (back)\n";
  return os.str();
}

}  // namespace humanpt::calib
