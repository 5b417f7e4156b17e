// Pose and camera files (pose_files.hpp). Errors name the file, the line and the key, as config.cpp does.
#include <humanpt/handeye/pose_files.hpp>

#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

namespace humanpt::handeye {
namespace {

std::string at(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

double yaml_number(const std::string& path, const YAML::Node& n, const std::string& key, const NumberRange& r) {
  if (!n.IsScalar()) throw InputError(at(path, n) + ": " + key + ": expected a number");
  return parse_number(n.Scalar(), r, at(path, n) + ": " + key);
}

}  // namespace

Pose read_visp_pose(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the pose file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": not YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) throw InputError(path + ":1: expected a vpPoseVector map with rows, cols and data");
  for (const char* key : {"rows", "cols", "data"})
    if (!root[key]) throw InputError(path + ": " + key + ": missing (a vpPoseVector file has rows: 6, cols: 1, data:)");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    if (k != "rows" && k != "cols" && k != "data")
      throw InputError(at(path, it->first) + ": " + k + ": unknown key (expected rows, cols, data)");
  }
  if (yaml_number(path, root["rows"], "rows", NumberRange::closed(6, 6)) != 6 ||
      yaml_number(path, root["cols"], "cols", NumberRange::closed(1, 1)) != 1)
    throw InputError(path + ": expected rows: 6 and cols: 1");
  const YAML::Node data = root["data"];
  if (!data.IsSequence()) throw InputError(at(path, data) + ": data: expected a list of 6 numbers");
  std::vector<YAML::Node> items;
  for (const auto& item : data) {
    if (item.IsSequence()) {
      if (item.size() != 1) throw InputError(at(path, item) + ": data: expected one number per row, got " + std::to_string(item.size()));
      items.push_back(item[0]);
    } else {
      items.push_back(item);
    }
  }
  if (items.size() != 6)
    throw InputError(at(path, data) + ": data: expected 6 values (tx ty tz in m, theta-u in rad), got " + std::to_string(items.size()));
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const std::string key = std::string("data[") + std::to_string(i) + "] (" + (i < 3 ? "t, m" : "theta-u, rad") + ")";
    v[i] = yaml_number(path, items[i], key, i < 3 ? NumberRange::closed(-1000, 1000) : NumberRange::closed(-10, 10));
  }
  Pose p = Pose::Identity();
  p.translation() = Vec3(v[0], v[1], v[2]) * 1000.0;
  p.linear() = rotation_from_vector(Vec3(v[3], v[4], v[5]));
  return p;
}

std::string visp_pose_yaml(const Pose& pose) {
  const Eigen::AngleAxisd aa(pose.linear());
  const Vec3 tu = aa.axis() * aa.angle();
  const Vec3 t_m = pose.translation() / 1000.0;
  const double v[6] = {t_m.x(), t_m.y(), t_m.z(), tu.x(), tu.y(), tu.z()};
  std::string s = "rows: 6\ncols: 1\ndata:\n";
  char buf[64];
  for (double x : v) std::snprintf(buf, sizeof buf, "  - [%.12g]\n", std::abs(x) < 1e-15 ? 0.0 : x), s += buf;
  return s;
}

std::vector<CsvPose> read_pose_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the pose CSV");
  static const std::vector<std::string> kColumns{"image", "x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg"};
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::string cell;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
      f.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') f.push_back("");
    return f;
  };
  std::string line;
  int n = 0;
  std::map<std::string, int> col;
  std::vector<CsvPose> rows;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto f = split(line);
    const std::string where = path + ":" + std::to_string(n);
    if (col.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (std::find(kColumns.begin(), kColumns.end(), f[i]) == kColumns.end())
          throw InputError(where + ": " + f[i] + ": unknown column (expected image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg)");
        if (col.count(f[i])) throw InputError(where + ": " + f[i] + ": column given twice");
        col[f[i]] = static_cast<int>(i);
      }
      for (const auto& c : kColumns)
        if (!col.count(c)) throw InputError(where + ": " + c + ": missing column (header must name image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg)");
      continue;
    }
    if (f.size() != col.size())
      throw InputError(where + ": expected " + std::to_string(col.size()) + " fields, got " + std::to_string(f.size()));
    CsvPose r;
    r.line = n;
    r.image = f[col["image"]];
    if (r.image.empty()) throw InputError(where + ": image: expected a file name");
    r.image_path = std::filesystem::path(r.image).is_absolute() ? r.image : (folder / r.image).string();
    StateVector s;
    const NumberRange pos = NumberRange::closed(-kMaxCoordinate_mm, kMaxCoordinate_mm);
    const NumberRange ang = NumberRange::closed(-kMaxAngle_deg, kMaxAngle_deg);
    s.x_mm = parse_number(f[col["x_mm"]], pos, where + ": x_mm");
    s.y_mm = parse_number(f[col["y_mm"]], pos, where + ": y_mm");
    s.z_mm = parse_number(f[col["z_mm"]], pos, where + ": z_mm");
    s.yaw_deg = parse_number(f[col["yaw_deg"]], ang, where + ": yaw_deg");
    s.pitch_deg = parse_number(f[col["pitch_deg"]], ang, where + ": pitch_deg");
    s.roll_deg = parse_number(f[col["roll_deg"]], ang, where + ": roll_deg");
    r.bTf = from_state(s);
    rows.push_back(r);
  }
  if (col.empty()) throw InputError(path + ": empty (expected a header image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg)");
  if (rows.empty()) throw InputError(path + ": no pose rows after the header");
  return rows;
}

calib::CameraModel read_camera(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".xml") {
    try {
      return calib::read_opencv_camera(path);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the camera file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("<name>\\s*([^<]*?)\\s*</name>")))
    throw InputError(path + ": camera/name: missing (expected ViSP's vpXmlParserCamera format)");
  const std::string name = m[1];
  const bool has_distortion = text.find("perspectiveProjWithDistortion") != std::string::npos;
  vpXmlParserCamera parser;
  vpCameraParameters cam;
  const auto model = has_distortion ? vpCameraParameters::perspectiveProjWithDistortion
                                    : vpCameraParameters::perspectiveProjWithoutDistortion;
  // The parser prints "Found camera with name" on std::cout; the command's stdout is its report.
  std::ostringstream quiet;
  std::streambuf* const saved = std::cout.rdbuf(quiet.rdbuf());
  const int status = parser.parse(cam, path, name, model);
  std::cout.rdbuf(saved);
  if (status != vpXmlParserCamera::SEQUENCE_OK)
    throw InputError(path + ": camera '" + name + "': ViSP's parser refused it (expected <camera> with <model> px py u0 v0 [kud kdu])");
  calib::CameraModel c;
  c.width = static_cast<int>(parser.getWidth());
  c.height = static_cast<int>(parser.getHeight());
  c.fx = cam.get_px(), c.fy = cam.get_py(), c.cx = cam.get_u0(), c.cy = cam.get_v0();
  if (has_distortion) c.dist[0] = cam.get_kud();
  for (double v : {c.fx, c.fy})
    if (!(std::isfinite(v) && v > 0)) throw InputError(path + ": px, py: expected finite numbers > 0");
  if (!(std::isfinite(c.cx) && std::isfinite(c.cy) && std::isfinite(c.dist[0])))
    throw InputError(path + ": u0, v0, kud: expected finite numbers");
  return c;
}

}  // namespace humanpt::handeye

namespace humanpt::handeye {

IntrinsicsCovariance read_camera_covariance(const std::string& path) {
  IntrinsicsCovariance out;
  if (std::filesystem::path(path).extension() == ".xml") return out;  // ViSP's format has no uncertainty
  cv::FileStorage fs;
  try {
    fs = calib::open_file_storage(path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  auto read = [&](const char* key, cv::Mat& m) {
    try {
      m = calib::read_small_matrix(fs, path, key, 81);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    if (!m.empty()) m.convertTo(m, CV_64F);
  };
  cv::Mat cov, sd;
  read(calib::kCovarianceKey, cov);
  read(calib::kStdDevKey, sd);
  if (!cov.empty()) {
    if (cov.rows != 9 || cov.cols != 9) throw InputError(path + ": " + calib::kCovarianceKey + ": expected a 9 x 9 matrix");
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) {
        const double v = cov.at<double>(r, c);
        if (!std::isfinite(v) || (r == c && v < 0) || std::abs(v - cov.at<double>(c, r)) > 1e-9 * (std::abs(v) + 1e-300))
          throw InputError(path + ": " + calib::kCovarianceKey + ": expected a finite symmetric matrix with a non-negative diagonal");
        out.cov(r, c) = v;
      }
    out.full = true;
    return out;
  }
  if (!sd.empty()) {
    if (sd.total() != 9) throw InputError(path + ": " + calib::kStdDevKey + ": expected 9 numbers (fx fy cx cy k1 k2 p1 p2 k3)");
    for (int k = 0; k < 9; ++k) {
      const double v = sd.at<double>(k);
      if (!std::isfinite(v) || v < 0) throw InputError(path + ": " + calib::kStdDevKey + ": expected finite numbers >= 0");
      out.cov(k, k) = v * v;
    }
  }
  return out;
}

}  // namespace humanpt::handeye
