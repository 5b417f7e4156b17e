#include <humanpt/cell_calibration/board_target.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/numbers.hpp>

#include <algorithm>
#include <stdexcept>

namespace humanpt::cellcal {

std::optional<BoardTarget> BoardTarget::from_config(const Config& config) {
  const ConfigNode s = config.section("cell_calibration").child("board");
  if (!s.defined()) return std::nullopt;
  if (!s.yaml().IsMap()) s.fail("expected a map {kind, cols, rows, square_mm, pitch_mm, camera}");
  s.check_keys({"kind", "cols", "rows", "square_mm", "pitch_mm", "camera"});
  BoardTarget t;
  const ConfigNode kind = s.require_child("kind", "chessboard | circles | squares");
  try {
    t.board.kind = calib::parse_board_kind(kind.as<std::string>());
  } catch (const std::invalid_argument& e) {
    kind.fail(e.what());
  }
  const bool squares = t.board.kind == calib::BoardKind::squares;
  const int min_count = squares ? 1 : 2;
  const char* count_meaning = t.board.kind == calib::BoardKind::chessboard ? "inner corners" : squares ? "squares" : "discs";
  auto count = [&](const char* key, const char* along) {
    const ConfigNode n = s.require_child(key, std::string("the board's ") + count_meaning + " " + along);
    const int v = n.as<int>();
    if (v < min_count || v > 200) n.fail("expected an integer in [" + std::to_string(min_count) + ", 200] (" + count_meaning + "), got " + std::to_string(v));
    return v;
  };
  t.board.cols = count("cols", "per row");
  t.board.rows = count("rows", "per column");
  if (squares && t.board.cols * t.board.rows < 2) s.child("cols").fail("a square grid needs at least two squares");
  t.board.square_mm = s.require_number("square_mm", NumberRange::positive(2000));
  if (squares) {
    s.require_child("pitch_mm", "the square grid's centre-to-centre pitch, mm (larger than square_mm)");
    t.board.pitch_mm = s.require_number("pitch_mm", NumberRange::positive(2000));
    if (!(t.board.pitch_mm > t.board.square_mm))
      s.child("pitch_mm").fail("expected a centre pitch larger than square_mm (" + std::to_string(t.board.square_mm) + " mm)");
  } else if (s.has("pitch_mm")) {
    s.child("pitch_mm").fail("only a square grid (kind: squares) has a pitch");
  }
  try {
    t.board.validate();  // what the offline options also must pass
  } catch (const std::invalid_argument& e) {
    s.fail(e.what());
  }
  const ConfigNode cam = s.require_child("camera", "the flange camera's file: camera.yaml (OpenCV) or camera.xml (ViSP), or psvs_right");
  if (cam.as<std::string>() == "psvs_right") {
    // The PSVS through one light path: its model from the psvs section, the view a pinhole on ideal pixels.
    if (!config.section("psvs").defined()) cam.fail("psvs_right is the right virtual camera of the psvs section, and there is none");
    const PsvsParams p = PsvsParams::from_config(config.section("psvs"));
    const PsvsModel model(p);
    t.psvs = p;
    t.camera_file = "psvs_right";
    t.camera.width = t.lens.width = p.image_width, t.camera.height = t.lens.height = p.image_height;
    t.camera.fx = t.lens.fx = p.au, t.camera.fy = t.lens.fy = p.av;
    t.camera.cx = p.u0R, t.camera.cy = p.v0R;
    t.lens.cx = p.u0.value_or(0.5 * (p.u0R + p.u0L)), t.lens.cy = p.v0.value_or(0.5 * (p.v0R + p.v0L));
    for (std::size_t k = 0; k < p.distortion.size() && k < 5; ++k) t.lens.dist[k] = p.distortion[k];
    t.view_centre_mm = model.right_centre();
    return t;
  }
  t.camera_file = config.resolve_path(cam.as<std::string>());
  try {
    t.camera = handeye::read_camera(t.camera_file);
  } catch (const std::exception& e) {
    cam.fail(std::string("cannot read the camera: ") + e.what());
  }
  if (!(t.camera.width > 0 && t.camera.height > 0))
    cam.fail(t.camera_file + ": the camera file gives no image size (image_width, image_height)");
  t.lens = t.camera;
  return t;
}

Vec2 BoardTarget::view_px(const Vec2& measured_px) const {
  if (!psvs) return measured_px;
  // The lens as calib::CameraModel applies it about (u0, v0) with au, av: the same as PsvsModel::undistort.
  const cv::Point2d n = lens.unproject(cv::Point2d(measured_px.x(), measured_px.y()));
  return Vec2(lens.cx + lens.fx * n.x, lens.cy + lens.fy * n.y);
}

Pose BoardTarget::cTv() const {
  Pose p = Pose::Identity();
  p.translation() = view_centre_mm;
  return p;
}

std::vector<Vec3> BoardTarget::points_b_mm() const {
  std::vector<Vec3> out;
  for (const cv::Point3f& p : board.object_points()) out.emplace_back(p.x, p.y, p.z);
  return out;
}

Pose BoardTarget::tTb() const {
  const std::vector<Vec3> p = points_b_mm();
  Vec3 lo = p.front(), hi = p.front();
  for (const Vec3& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  Pose t = Pose::Identity();
  t.translation() = -0.5 * (lo + hi);
  return t;
}

std::vector<std::vector<int>> BoardTarget::turns() const {
  // Geometric rather than by index: the same code for every kind (a square's corners turn into other corners).
  const std::vector<Vec3> p = points_b_mm();
  const Vec3 centre = -tTb().translation();
  const double tol_mm = 1e-6 * (1 + board.square_mm + board.pitch_mm);
  std::vector<std::vector<int>> out;
  for (const double deg : {180.0, 90.0, 270.0}) {
    const Mat3 R = rotation_from_vector(Vec3(0, 0, deg2rad(deg)));
    std::vector<int> m;
    for (const Vec3& q : p) {
      const Vec3 turned = centre + R * (q - centre);
      int hit = -1;
      for (std::size_t j = 0; j < p.size() && hit < 0; ++j)
        if ((p[j] - turned).norm() < tol_mm) hit = int(j);
      if (hit < 0) break;
      m.push_back(hit);
    }
    if (m.size() == p.size()) out.push_back(std::move(m));
  }
  return out;
}

}  // namespace humanpt::cellcal
