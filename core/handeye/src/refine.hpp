#pragma once
// The joint Ceres refinement of fTc, bTo and the target's scale (private to humanpt_handeye).
#include <humanpt/handeye/intrinsics.hpp>
#include <humanpt/handeye/solver.hpp>

#include <Eigen/Core>

#include <array>

namespace humanpt::handeye::detail {

struct RefineProblem {
  const std::vector<Station>* stations = nullptr;
  std::vector<int> use;                       ///< indices into stations
  const calib::CameraModel* camera = nullptr; ///< pixel stations
  Vec3 view_mm = Vec3::Zero();                ///< pixels: the camera model's optical centre in C (SolverOptions)
  bool pixels = true;
  double sigma_3d_mm = 0.5;
  bool free_scale = false;
  double scale = 1.0;                         ///< start (and value when fixed)
  Pose fTc = Pose::Identity(), bTo = Pose::Identity();  ///< start
  double huber = 1.0;                         ///< Huber loss scale in residual units (px, or sigma_3d)
  bool covariance = false;
  /// The arm's own pose error (0: the robot poses are exact). When set, each station's flange pose gets a
  /// correction bTf exp(delta) with a Gaussian prior of these SDs (translation mm, rotation deg, in F), and the
  /// pixel residuals are divided by pixel_sigma (the corners' own noise), so that the fit is weighted as the
  /// two error sources say.
  double robot_sd_mm = 0, robot_sd_deg = 0;
  double pixel_sigma = 1.0;
  /// With the robot model: also compute each variance component's weighted square sum and redundancy
  /// (RefineResult::components), for the variance component estimation.
  bool variance_components = false;
  /// Pixels: the camera's intrinsics refined too (*camera the start), the pixel residuals then divided by
  /// pixel_sigma, with a Gaussian prior of *intrinsics_cov about prior_camera (the camera file's) when that is
  /// known. Held fixed with a known covariance and `covariance` asked for, the covariance is propagated into
  /// fTc's (RefineResult::cov; cov_hand_eye without it).
  IntrinsicsMode intrinsics = IntrinsicsMode::fixed;
  const IntrinsicsCovariance* intrinsics_cov = nullptr;
  calib::CameraModel prior_camera;
};

/// The prior's square root information W (rows x 9; ||W (k - k0)||^2 the prior's cost) for the parameters the
/// mode frees (pinhole: the marginal of fx fy cx cy; all: the nine), in correlation form so that px^2 and the
/// distortion's tiny variances are decomposed alike; a direction of zero variance gets no row (no prior).
Eigen::MatrixXd prior_square_root(const IntrinsicsCovariance& c, IntrinsicsMode mode);

/// Förstner's variance components at the solution: per group (0 the observations: pixels or 3D points,
/// 1 the arm's translation priors, 2 its rotation priors) the whitened square sum v'Pv and the redundancy
/// r = sum over the group's residuals of 1 - h_ii (h: the hat matrix of the linearised, whitened fit). The
/// group's variance factor is v'Pv / r (1: the SD it was given is right).
struct VarianceGroups {
  bool done = false;
  std::array<double, 3> vtpv{}, redundancy{};
  std::array<int, 3> count{};  ///< residuals in each group
};

struct RefineResult {
  bool ok = false;
  std::string message;
  Pose fTc = Pose::Identity(), bTo = Pose::Identity();
  double scale = 1.0, scale_sd = 0;
  /// Covariance of fTc: [translation in F (mm), rotation vector about F's axes (rad)], sigma^2-scaled.
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  double rms = 0, sigma = 0;
  int points = 0;
  Eigen::Matrix<double, 6, 6> cov_hand_eye = Eigen::Matrix<double, 6, 6>::Zero();  ///< cov without the intrinsics' part
  calib::CameraModel camera;                       ///< the intrinsics used (refined, or the start's)
  Eigen::Matrix<double, 9, 9> intrinsics_cov = Eigen::Matrix<double, 9, 9>::Zero();  ///< refined: theirs (sigma^2-scaled)
  bool propagated = false;                         ///< fixed: the intrinsics' covariance is in cov
  std::vector<std::array<double, 6>> corrections;  ///< per used station (robot model): delta t (mm), delta w (rad)
  VarianceGroups components;                       ///< when asked for (variance_components)
};

RefineResult refine(const RefineProblem& p);

/// Residual vectors of one station's points under (fTc, bTo, scale): px, or mm (3D, as measured).
std::vector<Vec2> residuals_px(const Station& s, const calib::CameraModel& c, const Pose& fTc, const Pose& bTo, double scale,
                               const Vec3& view_mm = Vec3::Zero());
std::vector<Vec3> residuals_3d(const Station& s, const Pose& fTc, const Pose& bTo, double scale);
/// The 3D residuals weighted by each point's shape (Station::camera_sqrt_info; as residuals_3d without one), mm.
std::vector<Vec3> shaped_residuals_3d(const Station& s, const Pose& fTc, const Pose& bTo, double scale);

}  // namespace humanpt::handeye::detail
