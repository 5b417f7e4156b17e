#include "board_views.hpp"

#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/report/png_file.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace humanpt::render_tool {
namespace {

using nlohmann::json;

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json camera_json(const BoardCamera& c) {
  return {{"width", c.width},
          {"height", c.height},
          {"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"distortion", c.distortion},
          {"distortion_centre_px", {c.dist_cx, c.dist_cy}},
          {"distortion_focal_px", {c.dist_fx, c.dist_fy}},
          {"centre_mm", {c.centre_mm.x(), c.centre_mm.y(), c.centre_mm.z()}},
          {"axes", matrix_json(c.axes)}};
}

const char* kind_name(BoardPattern::Kind k) {
  return k == BoardPattern::Kind::chessboard ? "chessboard" : k == BoardPattern::Kind::circles ? "circles" : "squares";
}

// The point of C seen at pixel (u, v) of `cam` at depth z_mm (C's z).
Vec3 point_at_pixel(const BoardCamera& cam, double u, double v, double z_mm) {
  const Vec2 ideal = cam.undistort(Vec2(u, v));
  const Vec3 dir = cam.axes * Vec3((ideal.x() - cam.cx) / cam.fx, (ideal.y() - cam.cy) / cam.fy, 1.0);
  return cam.centre_mm + dir * ((z_mm - cam.centre_mm.z()) / dir.z());
}

}  // namespace

BoardViews board_views_from_string(const std::string& word) {
  if (word == "pairs") return BoardViews::pairs;
  if (word == "right") return BoardViews::right;
  if (word == "left") return BoardViews::left;
  throw std::invalid_argument("--views: expected pairs, right or left, got '" + word + "'");
}

void render_board_views(const PsvsModel& model, const BoardRun& run, const std::string& out_dir) {
  const BoardCamera right = BoardCamera::psvs_view(model, false), left = BoardCamera::psvs_view(model, true);
  std::vector<std::pair<std::string, const BoardCamera*>> cams;
  if (run.views != BoardViews::left) cams.push_back({"right", &right});
  if (run.views != BoardViews::right) cams.push_back({"left", &left});
  // Aim with the first camera; for pairs, move the aimed point half the baseline towards the left camera,
  // so that the two views sit symmetrically about it and both can hold the board.
  const BoardCamera& aim = *cams.front().second;
  const Vec3 pair_shift = run.views == BoardViews::pairs ? Vec3(0.5 * (left.centre_mm - right.centre_mm)) : Vec3::Zero();

  // Board centres on a jittered grid over the image (as many cells as views), shrunk towards the middle
  // while a pose leaves the board outside a view.
  const int gx = std::max(1, static_cast<int>(std::ceil(std::sqrt(run.count * double(aim.width) / aim.height))));
  const int gy = std::max(1, (run.count + gx - 1) / gx);
  std::mt19937_64 rng(run.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);

  json truth;
  truth["board"] = {{"kind", kind_name(run.pattern.kind)},
                    {"cols", run.pattern.cols},
                    {"rows", run.pattern.rows},
                    {"square_mm", run.pattern.square_mm},
                    {"pitch_mm", run.pattern.pitch_mm}};
  truth["frames"] = "C: the real camera's frame (x right, y down, z forward), mm; B: the board, origin at its first "
                    "feature point; pixel centres at integer coordinates";
  truth["render"] = {{"blur_sigma_px", run.blur_px}, {"noise_sigma", run.noise_sigma}, {"seed", run.seed}};
  for (const auto& [name, cam] : cams) truth["cameras"][name] = camera_json(*cam);
  truth["views"] = json::array();

  for (int i = 0; i < run.count; ++i) {
    const double cell_u = (i % gx + 0.5) / gx, cell_v = ((i / gx) % gy + 0.5) / gy;
    std::vector<BoardView> rendered;
    Pose cTb = Pose::Identity();
    bool inside = false;
    for (int attempt = 0; attempt < 200 && !inside; ++attempt) {
      const double spread = 0.7 * std::pow(0.98, attempt);  // of the image, about its middle
      const double fu = 0.5 + spread * (cell_u - 0.5 + (U(rng) - 0.5) / gx);
      const double fv = 0.5 + spread * (cell_v - 0.5 + (U(rng) - 0.5) / gy);
      const double z = run.distance_mm * (0.85 + 0.3 * U(rng));
      const Vec3 centre = point_at_pixel(aim, fu * (aim.width - 1), fv * (aim.height - 1), z) + pair_shift;
      const double tilt = (15 + 30 * U(rng)) * std::pow(0.99, attempt);
      cTb = board_pose(run.pattern, centre, tilt, 137.5 * i + 20 * U(rng), 25 * (2 * U(rng) - 1));
      rendered.clear();
      inside = true;
      for (std::size_t k = 0; k < cams.size() && inside; ++k) {
        BoardRenderOptions o;
        o.blur_sigma_px = run.blur_px, o.noise_sigma = run.noise_sigma;
        o.seed = run.seed * 1000003u + static_cast<std::uint64_t>(2 * i) + k;
        try {
          rendered.push_back(render_board(run.pattern, *cams[k].second, cTb, o));
        } catch (const std::invalid_argument&) {  // behind a camera: draw again
          inside = false;
          break;
        }
        inside = rendered.back().all_inside;
      }
    }
    if (!inside)
      throw std::invalid_argument("view " + std::to_string(i) + ": no pose in 200 keeps the whole board inside every view at " +
                                  std::to_string(run.distance_mm) + " mm (a smaller board or a larger --distance-mm)");
    json view = {{"index", i}, {"cTb", matrix_json(cTb.matrix())}};
    for (std::size_t k = 0; k < cams.size(); ++k) {
      char file[64];
      std::snprintf(file, sizeof file, "%s_%03d.png", cams[k].first.c_str(), i);
      report::write_png_atomic(out_dir + "/" + file, rendered[k].image);
      json px = json::array();
      for (const Vec2& p : rendered[k].feature_px) px.push_back({p.x(), p.y()});
      view[cams[k].first] = {{"image", file}, {"feature_px", px}};
    }
    truth["views"].push_back(view);
    std::cerr << "\rrendered " << (i + 1) << "/" << run.count << (cams.size() == 2 ? " pairs" : " views") << std::flush;
  }
  std::cerr << "\n";
  write_file_atomic(out_dir + "/boards_truth.json", truth.dump(1) + "\n");
}

}  // namespace humanpt::render_tool
