#pragma once
// The camera's intrinsics in the hand-eye calibration: held fixed (the camera file's), or refined jointly with
// fTc and the board in the base, with the camera file's values and covariance as a Gaussian prior.
//
// Parameters in calib::kParameterNames' order: fx fy cx cy (px), k1 k2 p1 p2 k3 (OpenCV's distortion,
// unitless). Why the stations carry information on them: the robot's motion ties the board's pose at every
// station to one fTc and one bTo (12 parameters instead of 6 per view), so a principal point or a focal
// length that is off shows as a residual the poses can no longer absorb.
#include <humanpt/camera_calibration/camera_model.hpp>

#include <Eigen/Core>

#include <string>

namespace humanpt::handeye {

enum class IntrinsicsMode {
  fixed,    ///< the camera file's intrinsics as exact (their covariance, when known, propagated into fTc's SDs)
  pinhole,  ///< fx fy cx cy refined (prior: the file's values, the marginal covariance of the four); lens fixed
  all,      ///< fx fy cx cy and the five distortion coefficients refined (prior: the file's full covariance)
};

/// "off" | "pinhole" | "all" (the command's --refine-intrinsics). @throws std::invalid_argument otherwise.
IntrinsicsMode parse_intrinsics_mode(const std::string& s);
const char* to_string(IntrinsicsMode m);

/// The uncertainty of the camera file's intrinsics: their covariance (9 x 9, the order above). Zero when the
/// file does not say (a ViSP camera.xml, an older camera.yaml); only the diagonal when it gives SDs alone.
struct IntrinsicsCovariance {
  Eigen::Matrix<double, 9, 9> cov = Eigen::Matrix<double, 9, 9>::Zero();
  bool full = false;  ///< off-diagonal terms known (camera.yaml's covariance key), else only the SDs
  bool known() const { return cov.diagonal().maxCoeff() > 0; }
};

/// --refine-intrinsics auto's choice: `all` when the camera file gives the intrinsics' full covariance with
/// every variance positive (calibrate-camera's camera.yaml): the joint refinement with that prior then uses
/// everything known, and it beat every closed form on rendered cells where the fixed intrinsics did not
/// (docs/calibration.md, hand-eye section 5, variant c). `fixed` otherwise: without a prior the stations
/// alone would have to pin nine more parameters (on ViSP's Franka set, fx went 7.8 % off). The caller then
/// holds them after all when the refined ones fail the change test below (intrinsics_change_chi2).
IntrinsicsMode auto_intrinsics_mode(const IntrinsicsCovariance& c);

/// How far `refined` moved from `file` in the file's own uncertainty: the squared Mahalanobis distance
/// (f - r)' C^-1 (f - r) over the nine parameters, C the file's covariance (it must be positive definite: every
/// variance positive). Where the stations agree with the camera file it follows (at most) a chi-square of 9
/// degrees of freedom, below 27.9 but in 1 case of 1000; far above, the refinement made the intrinsics
/// absorb another error (a misstated board size moves fx, the arm's pose errors the principal point), or the
/// camera changed since its calibration. Infinity when C is not positive definite.
double intrinsics_change_chi2(const calib::CameraModel& file, const calib::CameraModel& refined, const IntrinsicsCovariance& c);
inline constexpr double kIntrinsicsChangeChi2Limit = 27.88;  ///< chi-square, 9 dof, p = 0.001

}  // namespace humanpt::handeye
