#pragma once
// Simulated eye-in-hand cells with known truth, shared by the hand-eye tests and bench_calibration: a board
// fixed in the base, the camera on the flange at a known fTc, stations looking at the board from varied
// directions; the flange poses follow from bTf = bTo cTo^-1 fTc^-1.
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/handeye/solver.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace humanpt::handeye::testing {

struct Cell {
  Pose fTc, bTo;
  calib::CameraModel camera;
  calib::BoardSpec board;
};

inline Cell default_cell() {
  Cell c;
  c.fTc = from_state({42.0, -63.5, 118.2, 91.3, 3.7, -176.4});
  c.bTo = from_state({820.0, 140.0, -35.0, 12.0, 0.5, 1.2});
  c.camera.width = 800, c.camera.height = 600;
  c.camera.fx = 820, c.camera.fy = 815, c.camera.cx = 403.2, c.camera.cy = 296.7;
  c.camera.dist = {-0.28, 0.11, 0.0012, -0.0009, -0.02};
  c.board.kind = calib::BoardKind::chessboard;
  c.board.cols = 9, c.board.rows = 6, c.board.square_mm = 23.6;
  return c;
}

/// The same cell seen by the PSVS's camera (configs/psvs_example.yaml: 1280 x 1024, 1400 px focal length,
/// a mild lens), closer to the board so that it fills most of the image.
inline Cell psvs_camera_cell() {
  Cell c = default_cell();
  c.camera.width = 1280, c.camera.height = 1024;
  c.camera.fx = 1400, c.camera.fy = 1400, c.camera.cx = 636.2, c.camera.cy = 512.4;
  c.camera.dist = {-0.08, 0.05, 0, 0, 0};
  return c;
}

/// The camera's pose on the board for station k of n: looking at the board's centre from `distance_mm`,
/// tilted by 20-40 deg from the board normal in a direction that turns with k, rolled by +-40 deg.
inline Pose station_cTo(const Cell& c, int k, int n, std::mt19937& rng, double distance_mm = 420) {
  std::uniform_real_distribution<double> U(-1, 1);
  const double w = c.board.square_mm;
  const Vec3 centre(0.5 * (c.board.cols - 1) * w, 0.5 * (c.board.rows - 1) * w, 0);
  const double az = 2 * kPi * k / n + 0.3 * U(rng);
  const double tilt = deg2rad(30 + 10 * U(rng));
  // Board frame: z into the board, the camera on the -z side looking along +z.
  const Vec3 dir(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), -std::cos(tilt));
  const Vec3 eye = centre + distance_mm * (1 + 0.15 * U(rng)) * dir;
  const Vec3 z = (centre - eye).normalized();
  Vec3 x = Vec3::UnitX() - z * z.x();
  x.normalize();
  Mat3 R_oc;
  R_oc.col(0) = x, R_oc.col(2) = z, R_oc.col(1) = z.cross(x);
  R_oc = R_oc * rotation_from_vector(deg2rad(40 * U(rng)) * Vec3::UnitZ());
  Pose oTc = Pose::Identity();
  oTc.linear() = R_oc, oTc.translation() = eye;
  return oTc.inverse();
}

/// n pixel stations with Gaussian corner noise sigma_px (per coordinate). Deterministic for a seed. Every
/// corner is in the image (stations that would leave it are redrawn).
inline std::vector<Station> pixel_stations(const Cell& c, int n, double sigma_px, unsigned seed, std::vector<Pose>* cTo_out = nullptr,
                                           double distance_mm = 420) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::vector<Station> out;
  const auto obj = c.board.object_points();
  for (int k = 0; k < n; ++k) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const Pose cTo = station_cTo(c, k, n, rng, distance_mm);
      Station s;
      s.name = "station-" + std::to_string(k + 1);
      s.bTf = c.bTo * cTo.inverse() * c.fTc.inverse();
      bool inside = true;
      for (const auto& p : obj) {
        const Vec3 P(p.x, p.y, p.z);
        const Vec3 q = cTo * P;
        const cv::Point2d px = c.camera.project_normalised(q.x() / q.z(), q.y() / q.z());
        if (px.x < 5 || px.y < 5 || px.x > c.camera.width - 6 || px.y > c.camera.height - 6) inside = false;
        s.target_mm.push_back(P);
        s.image_px.emplace_back(px.x + sigma_px * N(rng), px.y + sigma_px * N(rng));
      }
      if (!inside) continue;
      out.push_back(s);
      if (cTo_out) cTo_out->push_back(cTo);
      break;
    }
  }
  return out;
}

}  // namespace humanpt::handeye::testing
