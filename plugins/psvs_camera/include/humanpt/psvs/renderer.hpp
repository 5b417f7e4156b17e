#pragma once
// Synthetic PSVS complex images: the exact perspective image of each light-source disc in both
// virtual views, superimposed as the 50% beam splitter does, plus the nuisances a real cell has.
#include <humanpt/geometry.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/tob_layout.hpp>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <vector>

namespace humanpt {

class ConfigNode;

/// A planar, uniformly bright circular light source, in the camera frame C.
struct Disc {
  Vec3 centre_mm{0, 0, 600};
  Vec3 normal{0, 0, -1};     ///< direction the light face looks along (towards the camera when visible)
  double diameter_mm = 3.5;
  double brightness = 1.0;   ///< multiplies RenderOptions::source_grey
};

/// A bright capsule in the image: the points within width_px / 2 of the segment from..to (from == to: a
/// round patch), painted up to `grey` (never darker than what is below). A thin one is a streak (a
/// cable, a reflection); a wide one at 255 a saturated band or a specular patch; behind the sources, a
/// lit wall seen behind the TOB.
struct Streak {
  Vec2 from_px{0, 0}, to_px{0, 0};
  double width_px = 1.5;               ///< (0, 2000] px
  double grey = 200;
  bool behind_sources = false;         ///< false: over everything, unblurred (in front); true: into the
                                       ///< background before the discs (and the noise), which add on it
};

/// The `render` config section (all keys optional).
struct RenderOptions {
  double background_grey = 20;       ///< flat background level
  Vec2 background_gradient{0, 0};    ///< grey per px along u and v, zero at the image centre (uneven light)
  double source_grey = 200;          ///< grey of a fully covered pixel of one view (after the splitter)
  double vignetting = 0;             ///< relative loss at the image corner: factor 1 - k (r / r_corner)^2
  double blur_sigma_px = 0;          ///< Gaussian point spread (defocus)
  double noise_sigma = 0;            ///< additive Gaussian grey noise
  bool noise_everywhere = true;      ///< false: noise only within 24 px of the discs (fast, for the simulator)
  int speck_count = 0;               ///< random small bright specks (radius 0.5-1.5 px)
  double speck_grey = 150;
  int hot_pixel_count = 0;           ///< single saturated pixels
  std::vector<Streak> streaks;       ///< streaks, glare and lit regions (see Streak)
  int supersampling = 8;             ///< samples per pixel edge on the disc boundary
  std::uint64_t seed = 1;

  static RenderOptions from_config(const ConfigNode& section);
};

/// Where a disc's centre projects, and whether its face is visible, in each view.
struct DiscTruth {
  StereoPoint centre_px;        ///< projection of the disc centre (ideal: the image has it at model.distort())
  bool visible_right = false;   ///< face seen from O1 and inside the image
  bool visible_left = false;
};

class PsvsRenderer {
 public:
  PsvsRenderer(const PsvsModel& model, const RenderOptions& options);

  /// Renders the complex image (CV_8UC1, the model's image size) into `image`. Deterministic for a
  /// given (options.seed, frame_seed): the pixels do not depend on the frames rendered before or on
  /// the buffer they go into. With lens distortion in the model the discs are drawn through the lens
  /// (each raster cell undistorted, then onto the disc). Returns the truth for each disc, in order.
  ///
  /// Buffer reuse in the fast mode (noise_everywhere false, no specks, hot pixels or streaks): when
  /// `image` is the very buffer this renderer filled on its previous call (the same allocation, which
  /// the renderer keeps a reference to, so no other buffer can take its address), only the pixels
  /// that call changed are put back to the background instead of copying the whole frame. Contract:
  /// between two calls nobody writes into that buffer (readers such as the detector are fine). A
  /// caller that wants to draw into the image clones it, or passes an empty or another cv::Mat, which
  /// always gets the full frame; so does a Mat over user memory (no allocation to keep).
  std::vector<DiscTruth> render(const std::vector<Disc>& discs, cv::Mat& image,
                                std::uint64_t frame_seed = 0) const;

  /// The expected image (CV_32FC1, full frame): background (and the streaks behind the sources), discs,
  /// blur and vignetting, before the noise, the defects and the 8-bit rounding. What the Cramér-Rao
  /// bound (pose_bound.hpp) differentiates.
  cv::Mat render_expected(const std::vector<Disc>& discs) const;

  const PsvsModel& model() const { return model_; }
  const RenderOptions& options() const { return opt_; }

 private:
  PsvsModel model_;
  RenderOptions opt_;
  cv::Mat background_;  // CV_32F background with gradient and vignetting, computed once
  cv::Mat background8_;  // the same, rounded to 8 bits
  // Fast path state (noise_everywhere = false): a float frame whose disc boxes are redrawn each frame.
  // This makes render() not thread-safe for one renderer: use one renderer per thread.
  mutable cv::Mat work_;
  mutable std::vector<cv::Rect> dirty_;  // boxes the last fast-path frame drew, in work_ and its output
  mutable cv::Mat last_output_;          // the last fast-path output buffer (a reference: see render())
};

/// The three discs of a TOB at pose ^C T_G (light face along -w). Order A, B, C.
std::vector<Disc> tob_discs(const TobLayout& layout, const Pose& cTg);

}  // namespace humanpt
