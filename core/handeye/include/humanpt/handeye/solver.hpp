#pragma once
// Hand-eye calibration of a camera on the robot's flange (eye-in-hand), with the numbers that say how far to
// trust it.
//
// Frames (PSVS_MODEL.md): B the robot base, F the flange, C the camera, O the target fixed in the cell (a
// board, or the TOB). ^A T_B maps B coordinates to A; millimetres, degrees in reports.
//   bTf[i]  the flange in the base at station i (from the robot);
//   fTc     the camera on the flange (what is calibrated, the paper's ^F T_C);
//   bTo     the target in the base (also estimated; fixed during the calibration).
//
// Method: each station's target pose cTo[i] (PnP for pixel observations, Umeyama for 3D ones) feeds the
// closed-form methods (closed_form.hpp), run on the stations whose rotations differ enough; the best of them
// (smallest spread of the target's pose in the base) starts one Ceres refinement of fTc and bTo (optionally
// also the target's scale) on every observed point: the reprojection error in px for pixel observations, the
// 3D distance in mm for camera-frame points, under a Huber loss. The covariance gives fTc's standard
// deviations; leave-one-out and shuffled-order runs its stability.
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/handeye/closed_form.hpp>
#include <humanpt/handeye/intrinsics.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace humanpt::handeye {

/// One station: where the robot held the flange and what the camera saw of the target there.
/// Give target_mm (points in O) and exactly one of
///  - image_px: their measured pixels (board corners; needs the camera model), at least 4 points, or
///  - camera_mm: their positions in C (3D-3D: e.g. the TOB's three triangulated sources), at least 3 points.
struct Station {
  std::string name;  ///< image or station label, used in every message
  Pose bTf = Pose::Identity();
  std::vector<Vec3> target_mm;
  std::vector<Vec2> image_px;
  std::vector<Vec3> camera_mm;
  /// 3D observations measured with unequal precision along different directions (a stereo rig's depth is
  /// several times less precise than its lateral position): per camera_mm point, W with W'W = S^-1, S the
  /// point's covariance over SolverOptions::sigma_3d_mm^2 (only its shape counts: scale it to determinant 1,
  /// so that sigma_3d_mm stays the geometric mean SD). Empty: S = I, every direction alike.
  std::vector<Mat3> camera_sqrt_info;
};

/// W (Station::camera_sqrt_info) for a point whose covariance is `cov_mm2` (any scale): the square root of
/// the inverse of its shape, cov_mm2 scaled to determinant 1. @throws std::invalid_argument when cov_mm2 is
/// not symmetric positive definite.
Mat3 shape_sqrt_information(const Mat3& cov_mm2);

/// A station from a camera-frame pose of the target (e.g. the TOB's pose estimated by the PSVS): camera_mm are
/// `points_mm` (in O; at least 3, not collinear) mapped by cTo. Their spread sets the weight of rotation
/// against translation in the refinement: use the target's real points (the TOB's sources).
Station station_from_target_pose(const std::string& name, const Pose& bTf, const Pose& cTo,
                                 const std::vector<Vec3>& points_mm);

struct SolverOptions {
  double min_pair_rotation_deg = 3.0;  ///< closed forms: stations closer in rotation to a kept one are dropped
  double min_axis_spread_deg = 2.0;    ///< all motion axes within this of one line: refused (DegenerateInput)
  bool free_scale = false;             ///< estimate the target's scale too (the result uses it)
  double sigma_3d_mm = 0.5;            ///< camera_mm: the residual unit (3D residuals are divided by it)
  double stated_size_mm = 0;           ///< the target's stated size (square side), for the scale warning's message
  /// The arm's own pose accuracy (0, 0: the robot poses are taken as exact). When both are set, every
  /// station's flange pose gets a correction with this prior (mm, deg; in F), the corners are weighted by
  /// their own noise (the pooled residual of each station's PnP), and the fit weighs rotation against position
  /// as the two error sources say (errors in variables).
  double robot_sd_mm = 0, robot_sd_deg = 0;
  /// Variance component estimation (Förstner): the corners' SD (or sigma_3d_mm) and the arm's translation
  /// and rotation SDs are estimated from the residuals, each as its group's weighted square sum over its
  /// redundancy, the fit redone with them until they settle; robot_sd_mm / robot_sd_deg (1 mm, 0.1 deg when
  /// 0) are only the start. Everything after (SDs, leave-one-out, shuffles) uses the estimated values.
  bool estimate_variances = false;
  /// The camera's intrinsics (pixel stations): fixed (the camera model given), or refined jointly with fTc and
  /// bTo with the given model and intrinsics_covariance as a Gaussian prior (none when it is unknown: then
  /// from the stations alone). Everything after the main fit (station residuals, scale, leave-one-out,
  /// shuffles) uses the refined intrinsics, each refit refining them again from the same prior.
  IntrinsicsMode refine_intrinsics = IntrinsicsMode::fixed;
  /// The given model's uncertainty (the camera file's). Fixed intrinsics: propagated into fTc's SDs (through
  /// the solution's sensitivity to them); unknown (zero): the SDs exclude it, and the result says so.
  IntrinsicsCovariance intrinsics_covariance;
  /// Pixels: where the camera model's optical centre is in C, the frame fTc is solved for (0: a plain camera,
  /// C its own frame). A PSVS board view through one light path: that virtual camera's centre
  /// (PsvsModel::right_centre), its axes C's; the model is then that view's pinhole on undistorted pixels.
  Vec3 view_centre_mm = Vec3::Zero();
  int shuffles = 5;                    ///< shuffled-order runs (0: none)
  bool leave_one_out = true;
  std::uint64_t seed = 1;
};

/// The input cannot give a hand-eye calibration: what() says why and what to do.
class DegenerateInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Warning {
  std::string reason;  ///< what is wrong, with the numbers
  std::string remedy;  ///< what to do
};

/// How well a solution predicts a station it was not solved with: each used station k in turn is left out,
/// the method is solved on the others, and the target's pose in the base those give (their mean; the
/// refinement's bTo) is seen from station k's flange pose through that fTc. This is what a recorded path
/// point's accuracy is, and unlike the spread it does not favour the method that minimised it on the same data
/// (Horaud's rotation is, to first order, the one that minimises the orientation spread).
struct HeldOut {
  bool done = false;
  std::string reason;       ///< why not done
  int stations = 0;         ///< how many stations were predicted (a method that failed on some has fewer)
  double rms_mm = 0;        ///< RMS over the held-out stations: target position predicted - seen, mm
  double rms_deg = 0;       ///< ... the angle between the predicted and the seen orientation, deg
  double rms_residual = 0;  ///< ... RMS residual of the station's own points under the prediction (px, or mm for 3D)
  double worst_mm = 0;      ///< the largest position error
  std::vector<double> per_station_mm, per_station_deg;  ///< index = input station; NaN where not predicted
};

/// A closed-form result with the spread of the target's pose in the base it implies.
struct MethodResult {
  ClosedFormResult solution;
  double shuffled_max_mm = 0, shuffled_max_deg = 0;  ///< largest change over the shuffled-order runs
  double rms = 0;             ///< residual RMS with this fTc and its mean bTo (px, or mm for 3D)
  double spread_mm = 0;       ///< RMS over stations of |position of O from station i - mean|, mm
  double spread_deg = 0;      ///< RMS over stations of the angle to the mean orientation, deg
  Pose bTo = Pose::Identity();  ///< that mean: the target's pose in the base this fTc gives
  HeldOut held_out;           ///< SolverOptions::leave_one_out
};

struct StationResult {
  std::string name;
  bool used = true;
  std::string problem;                   ///< why not used (its target pose could not be found)
  double rms = 0;                        ///< residual RMS with the refined solution (px, or mm for 3D)
  Vec3 target_offset_mm = Vec3::Zero();  ///< position of O seen from this station (bTf fTc cTo_i) - refined bTo, in B
  double target_angle_deg = 0;           ///< angle between that orientation and the refined one
  bool used_by_closed_form = false;
  bool outlier = false;
  double arm_correction_mm = 0, arm_correction_deg = 0;  ///< the arm pose correction the fit gave (robot_sd set)
  int turned_deg = 0;  ///< the target's points were found turned by this much against the others' (put back)
};

/// fTc as the run config's state vector, with standard deviations.
struct PoseUncertainty {
  std::array<double, 6> sd_state{};  ///< x y z (mm) yaw pitch roll (deg)
  std::array<double, 6> sd_local{};  ///< translation x y z in F (mm), rotation about F's x y z (deg)
};

struct Stability {
  bool done = false;
  std::string reason;                  ///< why not done
  double max_mm = 0, max_deg = 0;      ///< largest change of fTc (translation, rotation)
  std::vector<double> per_run_mm, per_run_deg;  ///< leave-one-out: index = left-out station
};

/// What the variance component estimation found (SolverOptions::estimate_variances).
struct VarianceEstimate {
  bool done = false;
  bool converged = false;     ///< every factor within 1 +- 0.001 (or its SD at the floor)
  int iterations = 0;
  std::string note;           ///< a component that could not be estimated, and why
  double observation_sd = 0;  ///< px (pixels) or mm (3D points), per coordinate
  double robot_sd_mm = 0, robot_sd_deg = 0;  ///< per axis, in F
  std::array<double, 3> redundancy{};        ///< observations, arm translation, arm rotation
};

/// The intrinsics the result used, beside the camera file's (SolverOptions::refine_intrinsics).
struct IntrinsicsResult {
  IntrinsicsMode mode = IntrinsicsMode::fixed;
  bool prior = false;            ///< the file's covariance was known (refined: the prior; fixed: propagated)
  bool full_covariance = false;  ///< ... with its correlations (else the SDs alone)
  bool propagated = false;       ///< fixed: fTc's SDs include the file's intrinsics' uncertainty
  calib::CameraModel file, used;            ///< the given model; the one used (refined, or the given one)
  std::array<double, 9> file_sd{}, sd{};    ///< fx fy cx cy k1 k2 p1 p2 k3: the file's SDs (0: unknown), the used ones'
  PoseUncertainty fTc_sd_hand_eye_only;     ///< fTc's SDs were the intrinsics exact (without their share)
};

struct HandEyeResult {
  bool pixels = true;          ///< the residual unit is px (else mm)
  Pose fTc = Pose::Identity();
  Pose bTo = Pose::Identity();
  double scale = 1.0;          ///< target scale used (1 unless free_scale)
  PoseUncertainty sd;          ///< with the intrinsics' share when known (intrinsics.propagated, or refined)
  IntrinsicsResult intrinsics; ///< pixel stations
  double rms = 0, sigma = 0;   ///< residual RMS and dof-corrected SD per coordinate
  int points = 0;
  std::string start_method;    ///< the closed form the refinement started from
  std::vector<MethodResult> methods;  ///< every closed-form method, in closed_form_solutions' order
  double refined_spread_mm = 0, refined_spread_deg = 0;  ///< the same spread with the refined fTc
  HeldOut refined_held_out;    ///< the refinement's prediction of each station left out (SolverOptions::leave_one_out)
  std::vector<StationResult> stations;  ///< in input order
  /// The scale the robot's motion implies for the target (always fitted, whatever free_scale): 1 = as stated.
  double fitted_scale = 1.0, fitted_scale_sd = 0;
  double corner_sigma_px = 0;       ///< the corners' own noise: pooled residual SD of the stations' PnP fits
  bool arm_model = false;           ///< robot_sd was set (or estimated): the arm's pose error was modelled
  VarianceEstimate variances;       ///< estimate_variances
  double largest_rotation_deg = 0;  ///< largest rotation between two stations
  double axis_spread_deg = 0;       ///< largest angle of a motion axis to the main one
  Stability leave_one_out, shuffled;
  std::vector<Warning> warnings;
};

/// Calibrates. `camera` is needed when any station has image_px; all stations must be of one kind.
/// A station whose target pose cannot be found from its points is left out (StationResult::problem, and a
/// warning); the rest go on.
/// @throws DegenerateInput: fewer than 3 usable stations, the flange barely rotating, every motion about
///         parallel axes, no closed form working, the refinement failing; std::invalid_argument for malformed
///         stations (sizes, mixed kinds, missing camera, a non-finite pose), naming the station, and for
///         refine_intrinsics with 3D stations.
HandEyeResult calibrate_hand_eye(const std::vector<Station>& stations, const calib::CameraModel* camera,
                                 const SolverOptions& options = {});

/// Distance between two fTc: translation (mm) and rotation (deg).
std::pair<double, double> pose_difference(const Pose& a, const Pose& b);

}  // namespace humanpt::handeye
