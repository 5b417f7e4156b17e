// sim_world plugin: the simulated cell as an image source. Before each grab the host says where the
// camera is (^W T_C); the source moves the TOB along the operator's path, renders the complex image
// the PSVS would see, and keeps the ground truth for scoring. Component `board` (board_scene.hpp): a calibration
// board seen by a plain camera on the flange, for the live hand-eye calibration.
#include "board_scene.hpp"

#include <humanpt/config.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/sim_world/operator_path.hpp>

namespace humanpt {
namespace {

class SceneSource final : public ImageSource, public SimulatedScene {
 public:
  explicit SceneSource(const ComponentContext& ctx)
      : model_(PsvsParams::from_config(ctx.config->section("psvs"))),
        layout_(TobLayout::from_config(ctx.config->section("tob"))),
        path_(OperatorParams::from_config(*ctx.config)),
        renderer_(model_, RenderOptions::from_config(ctx.config->section("render"))) {
    ctx.config->section("image_source").check_keys({});
  }

  GrabStatus grab(Frame& frame) override {
    const Pose wTg = path_.wTg(t_s_);
    const Pose cTg = wTc_.inverse() * wTg;
    auto discs = tob_discs(layout_, cTg);
    const auto hidden = path_.hidden(t_s_);
    for (std::size_t i = 0; i < 3; ++i)
      if (hidden[i]) discs[i].brightness = 0;
    if (const auto m = path_.marker(t_s_)) {  // the pivot's point P', drawn like a source disc
      Disc d;
      d.centre_mm = wTc_.inverse() * m->centre_mm;
      d.normal = wTc_.linear().transpose() * m->normal;
      d.diameter_mm = layout_.source_diameter_mm;
      discs.push_back(d);
    }
    const auto truth = renderer_.render(discs, frame.image, index_);
    truth_.valid = true;
    truth_.t_s = t_s_;
    truth_.wTg = wTg;
    truth_.wTp = path_.wTp(t_s_);
    for (std::size_t i = 0; i < 3; ++i)
      truth_.visible[i] = !hidden[i] && truth[i].visible_right && truth[i].visible_left;
    frame.stamp_s = t_s_;
    frame.index = index_++;
    frame.name = "synthetic";
    return GrabStatus::Ok;
  }
  std::string last_error() const override { return ""; }
  SimulatedScene* simulated_scene() override { return this; }

  void set_camera(const Pose& wTc, double t_s) override {
    wTc_ = wTc;
    t_s_ = t_s;
  }
  SceneTruth truth() const override { return truth_; }
  bool finished() const override { return path_.finished(t_s_); }
  std::vector<Vec3> ideal_path() const override { return path_.ideal_polyline(); }
  Pose initial_tob() const override { return path_.wTg(0); }

 private:
  PsvsModel model_;
  TobLayout layout_;
  OperatorPath path_;
  PsvsRenderer renderer_;
  Pose wTc_ = Pose::Identity();
  double t_s_ = 0;
  std::uint64_t index_ = 0;
  SceneTruth truth_;
};

const ComponentDescriptor kComponents[] = {
    {"scene", Role::ImageSource, &make_component<ImageSource, SceneSource>},
    {"board", Role::ImageSource, &make_component<ImageSource, sim::BoardSceneSource>},
};

}  // namespace
}  // namespace humanpt

HUMANPT_EXPORT_PLUGIN("sim_world", humanpt::kComponents)
