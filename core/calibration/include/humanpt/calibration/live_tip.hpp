#pragma once
// The live tip calibration of `humanpt calibrate-tip` and of the window's tip page: the `calibration`
// config section, and the per-cycle logic that turns the operator's pauses into calibration poses and
// runs the pivot least squares and the paper's eq. 10-13 on them (PSVS_MODEL.md, "Driver tip P").
//   1. (optional) the point P' shown alone (one source, before the TOB is seen): measured by eq. 10-11
//      from the robot poses the servo passes through;
//   2. the tip held on P' while the TOB is tilted, pausing at each tilt: each pause is one pose
//      (StationCollector); the pivot LS runs after every new pose, and with P' known (measured, or
//      given as calibration.point_mm) so does eq. 12-13.
// Frames: W world, F flange, C camera, G the TOB frame. Lengths in mm. Not thread-safe: one thread
// (the loop's) feeds it; a window reads copies (TipProgress).
#include <humanpt/calibration/station_collector.hpp>
#include <humanpt/calibration/tip_calibration.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {
class Config;
}

namespace humanpt::calibration {

/// The `calibration` section of a calibrate-tip config (the window's tip page starts from it).
struct TipCalibrationParams {
  int poses = 30;                       ///< stop when this many distinct pauses were taken (>= 3)
  TipMethod method = TipMethod::Pivot;  ///< which estimate goes into tob_tip.yaml: Pivot or Paper
  std::optional<Vec3> point_mm;         ///< ^W t_P' when known beforehand (else measured, eq. 10-11)
  StationLimits stations;
  PivotLimits limits{10, 100};          ///< a good set of tilts gives a condition number of ~20
  std::string out_dir = "results/calibrate_tip";

  /// Keys: poses, method (pivot | paper), point_mm, min_cycles, steady_deg, steady_mm,
  /// min_separation_deg, min_rotation_spread_deg, max_condition_number, out (relative to the config).
  /// A missing section gives the defaults. @throws ConfigError naming the key and what was expected.
  static TipCalibrationParams from_config(const Config& c);
};

/// "pivot" / "paper": the method as the config names it.
const char* config_name(TipMethod m);

/// What one control cycle showed the calibration (core/session's tip_observation() makes it).
struct TipObservation {
  double t_s = 0;
  bool tob_seen = false;        ///< a full TOB pose this cycle
  Pose wTg = Pose::Identity();  ///< ^W T_G = ^W T_C ^C T_G, when tob_seen
  std::size_t pairs = 0;        ///< paired sources found this cycle
  Vec3 first_pair_cP_mm{0, 0, 0};  ///< ^C t of the first pair (the mark on P' when it is alone)
  Pose wTf = Pose::Identity(), wTc = Pose::Identity();
  std::optional<Vec3> true_gTp_mm, true_wPprime_mm;  ///< the simulator's tip and P' (for the error only)
};

/// Where the run is, for a progress line or the window.
enum class TipPhase { Waiting, MeasuringPoint, TobInView, TobNotInView };
const char* to_string(TipPhase p);  ///< "waiting", "measuring P'", "TOB in view", "TOB not in view"

/// A copy of the calibration's state for a window (cheap: a few numbers per pose).
struct TipProgress {
  double t_s = 0;
  std::uint64_t serial = 0;             ///< bumped with every new pose
  TipPhase phase = TipPhase::Waiting;
  std::size_t poses = 0;                ///< taken so far
  int poses_wanted = 0, rejected_repeats = 0;
  std::size_t point_samples = 0;        ///< eq. 10-11 samples of the mark on P'
  std::optional<Vec3> point_mm;         ///< P' as it stands (measured or given)
  bool point_measured = false;
  std::optional<TipResult> pivot, paper;  ///< each once it can run (>= 3 poses; paper: P' known)
  TipMethod method = TipMethod::Pivot;
  std::vector<double> residual_mm;      ///< |^W T_G,i ^G t_P - pivot| per pose, of the chosen estimate
  std::optional<Vec3> true_gTp_mm;
  /// The estimate of `method`, or null when it cannot run yet.
  const TipResult* chosen() const { return method == TipMethod::Paper ? (paper ? &*paper : nullptr) : (pivot ? &*pivot : nullptr); }
};

/// The files a finished calibration wrote ("" when not written).
struct TipFiles {
  std::string yaml, poses_csv, plot, error_json;
};

class LiveTipCalibration {
 public:
  explicit LiveTipCalibration(TipCalibrationParams params);

  /// One cycle. @return true when this cycle ended a pause that became a new pose (the estimates
  /// were then updated).
  bool add(const TipObservation& o);
  /// The run ended: a pause under way ends here. @return true when it became a new pose.
  bool finish();
  /// The poses asked for were taken (the session can end).
  bool complete() const { return poses().size() >= static_cast<std::size_t>(params_.poses); }

  const TipCalibrationParams& params() const { return params_; }
  const std::vector<Pose>& poses() const { return collector_.stations(); }  ///< ^W T_G of each pause
  const std::vector<int>& pose_cycles() const { return collector_.station_cycles(); }
  int rejected_repeats() const { return collector_.rejected_repeats(); }
  TipPhase phase() const;
  bool seen_tob() const { return seen_tob_; }
  std::size_t point_samples() const { return marker_.size(); }
  /// ^W t_P': measured by eq. 10-11 when the mark was shown (it overrides the config's), else the
  /// config's calibration.point_mm, else none.
  std::optional<Vec3> point_mm() const;
  bool point_measured() const { return !marker_.empty(); }
  /// The estimates over the poses so far (pivot: >= 3 poses; paper: >= 1 pose and P' known).
  const std::optional<TipResult>& pivot() const { return pivot_; }
  const std::optional<TipResult>& paper() const { return paper_; }
  /// The estimate of params().method, or null.
  const TipResult* chosen() const;
  const std::optional<Vec3>& true_gTp_mm() const { return true_tip_; }
  const std::optional<Vec3>& true_wPprime_mm() const { return true_point_; }
  TipProgress progress() const;

  /// Writes into out_dir, each file to a temporary name then renamed: tob_tip.yaml (`tip`, the
  /// estimate of `tip`), poses.csv with its sidecar (one row per pose, its residual against `tip`;
  /// empty residuals without one), calibration.png (residual per pose, G on the pivot sphere) and,
  /// with the simulator's truth, calibration_error.json. Without `tip` only poses.csv is written.
  /// @throws InputError naming the file that could not be written.
  TipFiles write_outputs(const std::string& out_dir, const TipResult* tip) const;

 private:
  void update_estimates();
  TipCalibrationParams params_;
  StationCollector collector_;
  std::vector<CameraSample> marker_;  // eq. 10-11 samples, taken before the TOB is seen
  Pose fTc_ = Pose::Identity();
  bool seen_tob_ = false, in_view_ = false;
  double t_s_ = 0;
  std::uint64_t serial_ = 0;
  int repeats_seen_ = 0;
  std::optional<TipResult> pivot_, paper_;
  std::optional<Vec3> true_tip_, true_point_;
};

}  // namespace humanpt::calibration
