#include <humanpt/cell_calibration/board_run.hpp>

#include <humanpt/atomic_file.hpp>
#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/board_views.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/report/png_file.hpp>
#include <humanpt/session/params.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace humanpt::cellcal {
namespace {

// Mean distance (px) of the detected corners, read through `order`, from the predicted ones.
double order_distance_px(const std::vector<cv::Point2f>& found, const std::vector<cv::Point2d>& predicted, const std::vector<int>& order) {
  double sum = 0;
  for (std::size_t k = 0; k < found.size(); ++k) {
    const cv::Point2d& p = predicted[std::size_t(order[k])];
    sum += std::hypot(found[k].x - p.x, found[k].y - p.y);
  }
  return sum / double(found.size());
}

// Where the nominal values put the corners (empty when a corner is not in front of the camera).
std::vector<cv::Point2d> predicted_px(const BoardTarget& t, const Pose& cTb) {
  std::vector<cv::Point2d> out;
  for (const Vec3& p : t.points_b_mm()) {
    const Vec3 q = cTb * p;
    if (!(q.z() > 1e-6)) return {};
    out.push_back(t.camera.project_normalised(q.x() / q.z(), q.y() / q.z()));
  }
  return out;
}

// PSVS through one light path: the mean distance (px) of the found corners, in the board's order that fits
// best, from where the nominal values put them in the left view (ideal px; NaN when not in front of both
// views). Nearer than to the right view's: the wrong path was covered.
double left_view_distance_px(const BoardTarget& t, const Pose& cTb, const std::vector<cv::Point2f>& found,
                             const std::vector<std::vector<int>>& orders) {
  const PsvsModel model(*t.psvs);
  std::vector<cv::Point2d> left;
  for (const Vec3& p : t.points_b_mm()) {
    const auto s = model.project(cTb * p);
    if (!s) return NAN;
    left.emplace_back(s->left.x(), s->left.y());
  }
  double l = INFINITY;
  for (const auto& o : orders) l = std::min(l, order_distance_px(found, left, o));
  return l;
}

}  // namespace

BoardStations board_stations(const AcquisitionResult& a, const BoardTarget& t, const Pose& wTt, const Pose& fTc) {
  BoardStations out;
  const std::vector<Vec3> object = t.points_b_mm();
  std::vector<std::vector<int>> orders(1, std::vector<int>(object.size()));  // the board's own order first, then its turns
  for (std::size_t k = 0; k < object.size(); ++k) orders[0][k] = int(k);
  for (auto& turn : t.turns()) orders.push_back(std::move(turn));
  const Pose wTb = wTt * t.tTb();
  for (const StationCapture& c : a.captures) {
    const std::string name = "station-" + std::to_string(c.index + 1);
    if (!c.captured || c.frames.empty()) {
      out.refused.push_back({name, c.problem.empty() ? "not captured" : c.problem});
      continue;
    }
    const std::vector<cv::Point2d> predicted = predicted_px(t, (c.wTf * fTc * t.cTv()).inverse() * wTb);
    std::vector<Vec2> sum(object.size(), Vec2::Zero());
    int found = 0, turned_here = 0;
    std::string problem;
    for (std::size_t f = 0; f < c.frames.size(); ++f) {
      const cv::Mat& img = c.frames[f].image;
      const std::string which = c.frames.size() > 1 ? "frame " + std::to_string(f) + ": " : "";
      if (img.empty() || img.type() != CV_8UC1 || img.cols != t.camera.width || img.rows != t.camera.height) {
        if (problem.empty())
          problem = which + "the frame is " + std::to_string(img.cols) + " x " + std::to_string(img.rows) + " (8-bit grey expected), the camera " +
                    t.camera_file + " " + std::to_string(t.camera.width) + " x " + std::to_string(t.camera.height);
        continue;
      }
      calib::BoardDetection d = handeye::detect_board_through_lens(img, t.board, t.lens);
      for (cv::Point2f& q : d.image_px) {  // into the camera model's pixels (the PSVS's lens removed)
        const Vec2 v = t.view_px(Vec2(q.x, q.y));
        q = cv::Point2f(float(v.x()), float(v.y()));
      }
      if (!d.found || d.image_px.size() != object.size()) {
        if (problem.empty())
          problem = which + "board not found: " + (d.found ? "wrong point count" : d.reason) +
                    (t.psvs ? " (psvs_right: with both light paths open the image holds two boards; is the left one covered?)" : "");
        continue;
      }
      std::size_t best = 0;
      double best_px = NAN;  // the right view's (the camera model's) distance in the order that fits
      if (!predicted.empty()) {
        best_px = order_distance_px(d.image_px, predicted, orders[0]);
        for (std::size_t o = 1; o < orders.size(); ++o) {
          const double px = order_distance_px(d.image_px, predicted, orders[o]);
          if (px < best_px) best = o, best_px = px;
        }
      }
      if (t.psvs) {
        const double left_px = left_view_distance_px(t, (c.wTf * fTc).inverse() * wTb, d.image_px, orders);
        if (left_px < best_px) {
          if (problem.empty())
            problem = which + "the board was seen through the left light path (its corners " + std::to_string(int(std::lround(left_px))) +
                      " px from where the left view puts them, " + std::to_string(int(std::lround(best_px))) +
                      " px from the right view's): cover the left light path, not the right";
          continue;
        }
      }
      turned_here += best != 0;
      for (std::size_t k = 0; k < object.size(); ++k) sum[std::size_t(orders[best][k])] += Vec2(d.image_px[k].x, d.image_px[k].y);
      ++found;
    }
    if (found == 0) {
      out.refused.push_back({name, problem});
      continue;
    }
    out.turned += turned_here;
    handeye::Station s;
    s.name = name;
    s.bTf = c.wTf;
    s.target_mm = object;
    for (const Vec2& p : sum) s.image_px.push_back(p / found);
    out.stations.push_back(std::move(s));
    out.station_index.push_back(c.index);
  }
  return out;
}

std::vector<std::string> write_station_files(const std::string& dir, const AcquisitionResult& a) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the folder (" + ec.message() + ")");
  std::vector<std::string> written;
  for (const StationCapture& c : a.captures) {
    if (!c.captured || c.frames.empty()) continue;
    const std::string k = std::to_string(c.index + 1);
    const std::string image = dir + "/station-" + k + ".png", pose = dir + "/pose_fPe_" + k + ".yaml";
    report::write_png_atomic(image, c.frames.front().image);
    written.push_back(image);
    write_file_atomic(pose, handeye::visp_pose_yaml(c.wTf));
    written.push_back(pose);
  }
  return written;
}

SessionParts make_board_parts(const Config& config) {
  SessionParts parts = SessionParts::robot_only(config);
  const PluginSet plugins(config);
  parts.source_name = config.section("plugins").get<std::string>("image_source", parts.source_name);
  parts.source = plugins.image_source();
  return parts;
}

Pose board_target_pose(const Config& config, SessionParts& parts) {
  const CellCalibrationConfig cc = CellCalibrationConfig::from_config(config);
  if (!cc.target && !(parts.source && parts.source->simulated_scene()))
    config.section("cell_calibration").require_child("target", "the board's rough pose in W, its centre [x, y, z, yaw, pitch, roll] (mm, deg)");
  return nominal_target(config, cc, parts);
}

BoardRun run_board_acquisition(const Config& config, const RunOptions& o) { return run_board_acquisition(config, make_board_parts(config), o); }

BoardRun run_board_acquisition(const Config& config, SessionParts parts, const RunOptions& o) {
  BoardRun run;
  const CellCalibrationConfig cc = CellCalibrationConfig::from_config(config);
  std::optional<BoardTarget> target = BoardTarget::from_config(config);
  if (!target)
    config.section("cell_calibration").require_child("board", "the board {kind, cols, rows, square_mm, pitch_mm, camera}");
  run.target = *target;
  if (parts.detector || parts.estimator) throw std::logic_error("run_board_acquisition: the board is found here: no detector or pose estimator");
  run.fTc_nominal = CellParams::from_config(config).fTc;
  run.wTt_nominal = board_target_pose(config, parts);
  if (parts.source->simulated_scene()) run.truth_fTc = cc.truth_fTc.value_or(run.fTc_nominal);

  StationSpec spec = cc.stations;
  if (o.stations) spec.count = *o.stations;
  const ArmKinematics* arm = parts.robot->arm_kinematics();
  if (!arm)
    throw InputError(parts.robot_name + " offers no arm kinematics: the stations' reach cannot be checked before moving, so "
                                        "calibrate-handeye refuses to move it");
  // Seeded from zero joints, as calibrate-cell: acquire() checks the reach again from the joints the started robot reports.
  // Aimed with the view's own centre (a PSVS's right view sits at (b/2, 0, -b/2) in C).
  run.stations = generate_stations(spec, run.wTt_nominal, run.fTc_nominal * run.target.cTv(), *arm,
                                   ArmKinematics::JointVector::Zero(arm->joint_count()));
  std::vector<Pose> goals;
  for (const Station& s : run.stations.stations) goals.push_back(s.wTf);

  AcquisitionOptions ao = cc.acquisition;
  ao.handle_signals = o.handle_signals;
  ao.scene_fTc = cc.truth_fTc;
  run.acquisition = acquire(parts, goals, run.fTc_nominal, ao, o.on_station);
  if (!run.acquisition.completed()) {
    run.refusal = "the acquisition ended early: " + run.acquisition.end_detail;
    run.exit_code = run.acquisition.exit_code() ? run.acquisition.exit_code() : 3;
    return run;
  }
  // After the robot has stopped: detection takes a fraction of a second per frame and needs no arm.
  run.observed = board_stations(run.acquisition, run.target, run.wTt_nominal, run.fTc_nominal);
  return run;
}

}  // namespace humanpt::cellcal
