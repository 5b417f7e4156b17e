#pragma once
// Random but reproducible test scenes for the renderer: a TOB pose, the render nuisances, and the ground
// truth. Used by psvs_render, the accuracy benchmark and the detector tests; each condition stresses one
// failure mode of the detector.
#include <humanpt/psvs/renderer.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace humanpt {

enum class SceneCondition {
  Nominal,      ///< 550-750 mm, tilts up to 45 deg, sigma = 2 noise, slight blur
  Tilt45,       ///< tilts of 40-45 deg
  SameRow,      ///< B and C on one image row: four blobs share a scan line
  Border,       ///< the outermost blob a few px from the image border
  LowContrast,  ///< dim sources, uneven light and strong vignetting
  Clutter,      ///< hot pixels, specks and a streak
  Defocus,      ///< Gaussian blur of 1.2-2 px
  Glare,        ///< a saturated band or a bright specular patch 1-3 px from one disc image's edge
  LitBackground,  ///< a lit region (grey 90-170) behind part of the TOB; the discs on it saturate
  Partial,      ///< one or two sources hidden (no pose may be reported)
};
const std::vector<SceneCondition>& all_conditions();
const char* to_string(SceneCondition c);
/// @throws std::invalid_argument for an unknown name (lists the valid ones).
SceneCondition condition_from_string(const std::string& name);

struct Scene {
  SceneCondition condition = SceneCondition::Nominal;
  Pose cTg = Pose::Identity();
  std::vector<Disc> discs;        ///< A, B, C (a hidden source has brightness 0)
  std::array<bool, 3> lit{true, true, true};
  RenderOptions render;
  std::uint64_t seed = 0;
};

/// Scene `index` of a condition; the same (condition, seed, index) always gives the same scene.
/// `base` carries the render defaults (e.g. from a config) that a condition does not override.
Scene make_scene(SceneCondition condition, const PsvsModel& model, const TobLayout& layout,
                 const RenderOptions& base, std::uint64_t seed, int index);

}  // namespace humanpt
