#include "board_scene.hpp"

#include <humanpt/config.hpp>
#include <humanpt/numbers.hpp>

#include <stdexcept>

namespace humanpt::sim {
namespace {

BoardPattern::Kind pattern_kind(calib::BoardKind k) {
  return k == calib::BoardKind::chessboard ? BoardPattern::Kind::chessboard
         : k == calib::BoardKind::circles  ? BoardPattern::Kind::circles
                                           : BoardPattern::Kind::squares;
}

}  // namespace

BoardSceneSource::BoardSceneSource(const ComponentContext& ctx) {
  if (!ctx.config) throw std::invalid_argument("sim_world:board: created without a config");
  const Config& config = *ctx.config;
  const auto target = cellcal::BoardTarget::from_config(config);
  if (!target)
    config.section("cell_calibration").require_child("board", "the board to render {kind, cols, rows, square_mm, pitch_mm, camera}");
  const calib::BoardSpec& b = target->board;
  pattern_.kind = pattern_kind(b.kind);
  pattern_.cols = b.cols, pattern_.rows = b.rows, pattern_.square_mm = b.square_mm, pattern_.pitch_mm = b.pitch_mm;
  if (target->psvs) {
    camera_ = BoardCamera::psvs_view(PsvsModel(*target->psvs), false);  // the left light path covered
  } else {
    const calib::CameraModel& c = target->camera;
    camera_.width = c.width, camera_.height = c.height;
    camera_.fx = c.fx, camera_.fy = c.fy, camera_.cx = c.cx, camera_.cy = c.cy;
    camera_.distortion.assign(c.dist.begin(), c.dist.end());
  }
  tTb_ = target->tTb();

  const ConfigNode s = config.section("image_source");
  s.require_child("board_pose", "the board's centre frame in W as built [x, y, z, yaw, pitch, roll] (mm, deg)");
  s.check_keys({"board_pose", "blur_sigma_px", "noise_sigma", "seed"});
  wTt_ = from_state(s.require<StateVector>("board_pose"));
  render_.blur_sigma_px = s.get_number("blur_sigma_px", 0.8, NumberRange::non_negative(20));
  render_.noise_sigma = s.get_number("noise_sigma", 2.0, NumberRange::non_negative(100));
  const int seed = s.get<int>("seed", 1);
  if (seed < 0) s.child("seed").fail("expected a non-negative integer");
  render_.seed = std::uint64_t(seed);
}

void BoardSceneSource::set_camera(const Pose& wTc, double t_s) {
  wTc_ = wTc;
  t_s_ = t_s;
}

GrabStatus BoardSceneSource::grab(Frame& frame) {
  const Pose cTb = wTc_.inverse() * wTt_ * tTb_;
  BoardRenderOptions o = render_;
  o.seed = render_.seed * 1000003u + index_;
  BoardView v;
  try {
    v = render_board(pattern_, camera_, cTb, o);
  } catch (const std::invalid_argument& e) {
    error_ = std::string("sim_world:board: ") + e.what();
    return GrabStatus::Error;
  }
  truth_.valid = true;
  truth_.t_s = t_s_;
  truth_.wTg = truth_.wTp = wTt_;
  truth_.visible = {v.all_inside, v.all_inside, v.all_inside};
  frame.image = v.image;
  frame.stamp_s = t_s_;
  frame.index = index_++;
  frame.name = "synthetic board";
  return GrabStatus::Ok;
}

}  // namespace humanpt::sim
