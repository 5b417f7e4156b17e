#pragma once
// The `detector` config section.
#include <humanpt/detector_tuning.hpp>

#include <opencv2/core/mat.hpp>

#include <string>

namespace humanpt {

class Config;
class ConfigNode;

enum class Triangulation { Eq4, MaximumLikelihood };
enum class CentreMethod { Mean, DiscFit };

struct DetectorParams {
  // Segmentation (paper section 4, steps 2-4).
  int threshold = 60;                  ///< grey level T of the fixed mode
  ThresholdMode threshold_mode = ThresholdMode::Adaptive;
  int adaptive_offset = 0;             ///< adaptive modes: T = local background + offset (0: from noise)
  int adaptive_block_px = 32;          ///< adaptive modes: size of the background blocks (rounded down to 2^k)
  bool invert = false;                 ///< dark blobs on a bright background
  std::string mask_file;               ///< optional: pixels where the mask is 0 are ignored
  int seed_cross_px = 0;               ///< cross template size (odd, 3..9; paper: 9); 0 = from the geometry
  int max_blob_px = 48;                ///< window a seed may propagate in; larger blobs are rejected
  int min_area_px = 4;                 ///< smaller blobs are specks
  double max_elongation = 4.0;         ///< ratio of the principal axes above which a blob is a streak
  double min_fill = 0.45;              ///< area / bounding-box area below which a blob is not a disc
  int centroid_margin_px = 1;          ///< grey-weighted centre includes this ring around the blob
  CentreMethod centre = CentreMethod::Mean;  ///< `centre: mean | disc_fit` (disc_fit.hpp: the mean, then a model fit)
  // Pairing (step 5).
  double min_range_mm = 300, max_range_mm = 1500;  ///< working range of z, bounds the disparity
  double max_tilt_deg = 60;            ///< largest expected TOB tilt (for the automatic cross size)
  double row_tolerance_px = 2.5;       ///< pair residual allowed off the epipolar line
  double side_tolerance_mm = 2.0;      ///< triangulated side lengths vs the layout
  double side_tolerance_rel = 0.04;    ///< ... plus this fraction of the side
  Triangulation triangulation = Triangulation::MaximumLikelihood;
  // Tracking mode.
  bool tracking = true;
  int track_margin_px = 16;            ///< search window around each predicted blob

  /// Reads the `detector` section. @throws ConfigError naming the key.
  static DetectorParams from_config(const Config& config);
};

}  // namespace humanpt
