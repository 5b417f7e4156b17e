#pragma once
// Rendered eye-in-hand stations with known truth, shared by the hand-eye tests and bench_calibration: the
// board fixed in the base, the camera on the flange at a known fTc, the stations the live mode's generator
// designs (cellcal::candidate_tTc: a golden-angle spiral of tilts about the board's centre, alternating
// spins), the board rendered through the camera at each (humanpt_board_render: area-sampled, lens
// distortion, blur, image noise in grey levels), then found by the project's board detector (on the image as
// it is, or through the known lens: board_views.hpp). Nothing of the truth reaches the solver but the flange
// poses (and the intrinsics, when they are taken as known).
//
// Frames: B the robot base, F the flange, C the camera, O the board (its first feature point, x along a row,
// z into the board), T the generator's target frame (O moved to the board's centre).
#include "../../camera_calibration/tests/board_scenes.hpp"

#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/cell_calibration/stations.hpp>
#include <humanpt/handeye/board_views.hpp>
#include <humanpt/handeye/solver.hpp>
#include <humanpt/psvs/board_render.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace humanpt::handeye::testing {

struct RenderedCell {
  Pose fTc, bTo;
  BoardCamera camera;       ///< what renders (the truth)
  calib::BoardSpec board;
  cellcal::StationSpec stations;
};

/// The camera model of a renderer's camera (the same numbers: the intrinsics known exactly).
inline calib::CameraModel model_of(const BoardCamera& c) {
  calib::CameraModel m;
  m.width = c.width, m.height = c.height, m.fx = c.fx, m.fy = c.fy, m.cx = c.cx, m.cy = c.cy;
  for (std::size_t k = 0; k < 5 && k < c.distortion.size(); ++k) m.dist[k] = c.distortion[k];
  return m;
}

/// The chessboard of ViSP's data and the command line (9 x 6 inner corners, 23.6 mm), or the
/// paper's square grid (7 x 5 squares of 20 mm at 30 mm pitch, 140 corners).
inline calib::BoardSpec handeye_board(calib::BoardKind kind) {
  calib::BoardSpec b;
  b.kind = kind;
  if (kind == calib::BoardKind::squares) b.cols = 7, b.rows = 5, b.square_mm = 20, b.pitch_mm = 30;
  else b.cols = 9, b.rows = 6, b.square_mm = 23.6;
  return b;
}

/// The 800 x 600 test camera (fx 820 px, a barrel lens: k1 -0.28) at 420 mm from the board, or the PSVS's
/// camera (configs/psvs_example.yaml's right virtual camera: 1280 x 1024, 1400 px, mild lens) at 440 mm.
/// Stations: tilts up to 35 deg about the board's centre, spins up to +-35 deg, depth +-12 %, the aimed point
/// within 15 mm of the centre (every corner stays in the image).
inline RenderedCell rendered_cell(bool psvs_camera, calib::BoardKind kind) {
  RenderedCell c;
  c.fTc = from_state({42.0, -63.5, 118.2, 91.3, 3.7, -176.4});
  c.bTo = from_state({820.0, 140.0, -35.0, 12.0, 0.5, 1.2});
  if (psvs_camera) {
    c.camera.width = 1280, c.camera.height = 1024;
    c.camera.fx = 1400, c.camera.fy = 1400, c.camera.cx = 636.2, c.camera.cy = 512.4;
    c.camera.distortion = {-0.08, 0.05, 0, 0, 0};
    c.stations.dz_mm = 440;
  } else {
    c.camera = calib::testing::test_camera();
    c.stations.dz_mm = 420;
  }
  c.board = handeye_board(kind);
  c.stations.depth_spread_mm = 0.12 * c.stations.dz_mm;
  c.stations.tilt_deg = 35, c.stations.spin_deg = 35, c.stations.aim_spread_mm = 15;
  return c;
}

/// The rendered images of a station set, with their truth.
struct RenderedViews {
  std::vector<std::string> names;      ///< station-K (K from 1)
  std::vector<cv::Mat> images;
  std::vector<Pose> bTf, cTo;          ///< the flange poses (exact) and the true board poses
  std::vector<std::vector<Vec2>> truth_px;  ///< true (distorted) corner pixels, in the board's order
  std::vector<std::string> refused;    ///< "station-K: part of the board outside the image"
};

/// Renders cell.stations.count stations (deterministic for a seed: the image noise).
inline RenderedViews render_stations(const RenderedCell& cell, const BoardRenderOptions& render, unsigned seed, int count = 0) {
  RenderedViews out;
  cellcal::StationSpec spec = cell.stations;
  if (count > 0) spec.count = count;
  const BoardPattern pat = calib::testing::pattern_of(cell.board);
  const auto e = pat.extent_mm();
  Pose oTt = Pose::Identity();
  oTt.translation() = Vec3(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0);
  for (int k = 0; k < spec.count; ++k) {
    const std::string name = "station-" + std::to_string(k + 1);
    const Pose oTc = oTt * cellcal::candidate_tTc(spec, k);
    BoardRenderOptions ro = render;
    ro.seed = render.seed * 1000003u + seed * 7919u + unsigned(k);
    BoardView v = render_board(pat, cell.camera, oTc.inverse(), ro);
    if (!v.all_inside) {
      out.refused.push_back(name + ": part of the board outside the image");
      continue;
    }
    out.names.push_back(name), out.images.push_back(v.image), out.truth_px.push_back(v.feature_px);
    out.bTf.push_back(cell.bTo * oTc * cell.fTc.inverse()), out.cTo.push_back(oTc.inverse());
  }
  return out;
}

struct RenderedStations {
  std::vector<Station> stations;       ///< the detected ones
  std::vector<std::vector<Vec2>> truth_px;  ///< their true corner pixels
  std::vector<std::string> refused;    ///< "station-K: reason" (rendering's refusals too)
  std::vector<double> corner_error_px; ///< every detected corner against the renderer's truth
  int half_turns = 0;                  ///< detections that came in the board's 180 deg order (put back, see below)
};

/// The board found in every view: with detect_board on the image as it is (`lens` null), or through the
/// lens of `*lens` (detect_board_through_lens). A detection in the half-turned order (the detectors' 180 deg
/// ambiguity) is put back in the board's order and counted: the solver needs one order for all stations.
inline RenderedStations detect_stations(const RenderedViews& views, const calib::BoardSpec& board, const calib::CameraModel* lens) {
  RenderedStations out;
  out.refused = views.refused;
  const auto obj = board.object_points();
  const std::vector<int> flip = calib::testing::half_turn(board);
  for (std::size_t k = 0; k < views.images.size(); ++k) {
    const calib::BoardDetection d = lens ? detect_board_through_lens(views.images[k], board, *lens) : calib::detect_board(views.images[k], board);
    if (!d.found || d.image_px.size() != obj.size()) {
      out.refused.push_back(views.names[k] + ": " + (d.found ? "wrong point count" : d.reason));
      continue;
    }
    const auto& truth = views.truth_px[k];
    double straight = 0, turned = 0;
    for (std::size_t i = 0; i < obj.size(); ++i) {
      straight += std::hypot(d.image_px[i].x - truth[i].x(), d.image_px[i].y - truth[i].y());
      turned += std::hypot(d.image_px[i].x - truth[std::size_t(flip[i])].x(), d.image_px[i].y - truth[std::size_t(flip[i])].y());
    }
    std::vector<cv::Point2f> px = d.image_px;
    if (turned < straight) {
      ++out.half_turns;
      for (std::size_t i = 0; i < obj.size(); ++i) px[std::size_t(flip[i])] = d.image_px[i];
    }
    Station s;
    s.name = views.names[k];
    s.bTf = views.bTf[k];
    for (std::size_t i = 0; i < obj.size(); ++i) {
      s.target_mm.emplace_back(obj[i].x, obj[i].y, obj[i].z);
      s.image_px.emplace_back(px[i].x, px[i].y);
      out.corner_error_px.push_back(std::hypot(px[i].x - truth[i].x(), px[i].y - truth[i].y()));
    }
    out.stations.push_back(std::move(s));
    out.truth_px.push_back(truth);
  }
  return out;
}

/// A calibration's covariance of its intrinsics as the camera file carries it (read_camera_covariance).
inline IntrinsicsCovariance covariance_of(const calib::CalibrationResult& r) {
  IntrinsicsCovariance c;
  for (int i = 0; i < 81; ++i) c.cov(i / 9, i % 9) = r.covariance[std::size_t(i)];
  c.full = true;
  return c;
}

/// The camera's intrinsics as a user would have them: calibrate_camera on `views` separate rendered views of
/// the paper's square grid (bench_calibration's camera set-up, at a distance that fills the image alike).
/// `second`: also a second pass, the same views' corners found through the first result's lens
/// (detect_board_through_lens) and calibrated again. @throws what calibrate_camera throws.
inline calib::CalibrationResult calibrated_intrinsics(const BoardCamera& cam, int views, const BoardRenderOptions& render, unsigned seed,
                                                      calib::CalibrationResult* second = nullptr) {
  const calib::BoardSpec spec = handeye_board(calib::BoardKind::squares);
  const double z_mm = 520 * (cam.fx / 820.0) * (800.0 / cam.width);
  const auto set = calib::testing::calibration_views(spec, cam, views, render, seed, z_mm, 0.8);
  std::vector<calib::ViewObservation> obs;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const calib::BoardDetection d = calib::detect_board(set[i].view.image, spec);
    if (d.found) obs.push_back({"v" + std::to_string(i), spec.object_points(), d.image_px, ""});
  }
  const calib::CalibrationResult first = calib::calibrate_camera(obs, cv::Size(cam.width, cam.height));
  if (second) {
    std::vector<calib::ViewObservation> again;
    for (std::size_t i = 0; i < set.size(); ++i) {
      const calib::BoardDetection d = detect_board_through_lens(set[i].view.image, spec, first.camera);
      if (d.found) again.push_back({"v" + std::to_string(i), spec.object_points(), d.image_px, ""});
    }
    *second = calib::calibrate_camera(again, cv::Size(cam.width, cam.height));
  }
  return first;
}

}  // namespace humanpt::handeye::testing
