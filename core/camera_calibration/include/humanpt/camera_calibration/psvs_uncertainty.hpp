#pragma once
// What a PSVS calibration's uncertainty means for the TOB (the target: the recovered model
// triangulates the TOB nearly as well as the true one). For a point at the working distance, the covariance
// of where the calibrated model puts it when handed the exact blob centres: the first-order propagation
// A C A^T of the fit's covariance C (PsvsLensFit::covariance) through the model psvs.yaml holds, A = dX/dθ by
// central differences of PsvsModel's own triangulation. Beside it what blob-centre noise alone costs the
// true model (PsvsModel::triangulation_covariance): the two add, so the calibration's share says whether
// more board pairs would pay.
#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::calib {

/// Covariance (mm^2, in C) of the point the model of `params` triangulates from the exact (distorted) blob
/// centres of p_c, from the calibration's parameter covariance (stereo.hpp's 19 x 19 order; T.y and T.z,
/// which the parallel model fixes at 0 and -l, do not enter). nullopt when p_c is not seen by both views.
/// @throws std::invalid_argument when the covariance is not 19 x 19 or not finite, or when PsvsModel refuses
///         the parameters.
std::optional<Mat3> psvs_point_covariance(const PsvsParams& params, const std::vector<double>& covariance,
                                          const Vec3& p_c);

struct TriangulationUncertainty {
  bool computed = false;
  std::string reason;  ///< why not computed
  double depth_mm = 0;
  int points = 0;  ///< grid points at the depth seen inside both views
  /// The calibration's part: RMS 3D error of a point, mm, median and largest over the points, and at the
  /// right view's principal point; there split into sideways (x, y) and along the axis (z).
  double median_mm = 0, largest_mm = 0;
  bool centre_ok = false;  ///< the centre figures: false when the right view's centre is not seen by both
  double centre_mm = 0, centre_lateral_mm = 0, centre_depth_mm = 0;
  /// The same after the best rigid motion of the camera frame over these points: what is left once a hand-eye
  /// calibration through this model has absorbed the frame's turn and shift (the recorded path's share).
  double rigid_median_mm = 0, rigid_largest_mm = 0;
  double rms_mm = 0, rigid_rms_mm = 0;  ///< the RMS over the points of both
  std::vector<Vec3> points_mm;          ///< the points (C)
  struct Ratio {
    double blob_sigma_px = 0;
    double noise_median_mm = 0;  ///< the true model's RMS point error from this blob noise (median over points)
    double ratio = 0;            ///< expected RMS error with the calibrated model over the true one's (median)
    double ratio_rigid = 0;      ///< the same after the best rigid motion
  };
  std::vector<Ratio> ratios;
};

/// Over an 11 x 9 grid of the right view at `depth_mm` (z in C, PSVS_MODEL.md's frame: the right camera is b/2
/// behind it), points seen inside both images. The blob noise levels: the TOB detector's centres on rendered
/// scenes are at about 0.01 px (docs/calibration.md). Not computed (computed = false, `reason` says why)
/// without a covariance or with a non-finite one, when fewer than 3 grid points are seen by both views, or
/// when the parameters are outside what PsvsModel accepts (e.g. mirrors more than 5 deg out). Never throws.
TriangulationUncertainty psvs_triangulation_uncertainty(const PsvsParams& params, const std::vector<double>& covariance,
                                                        double depth_mm,
                                                        const std::vector<double>& blob_sigmas_px = {0.01, 0.02, 0.05, 0.1});

}  // namespace humanpt::calib
