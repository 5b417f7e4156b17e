#pragma once
// From the loop's cycles to recorded state vectors, and their score against the truth.
// The paper records one state vector every N cycles (its "recording delay", 10); here each recorded
// vector is by default the mean of the window's measurements, stamped at their mean time and scored
// against the mean of the truth over the same cycles.
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/report/error_stats.hpp>
#include <humanpt/report/recorder.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::report {

/// The cycles between two recorded state vectors.
class RecordingWindow {
 public:
  /// @param average record the window's mean (else the last cycle's measurement)
  /// @param gTp the driver tip ^G T_P when the TOB has one (the X_WP columns)
  RecordingWindow(bool average, std::optional<Pose> gTp);
  /// One cycle at time t; `wTg` is the measured ^W T_G when the pose was found.
  void add(double t_s, const std::optional<Pose>& wTg, const SceneTruth& truth);
  /// The row of the window ending now, then a new window. Without a measurement in the window the
  /// row holds only the truth of `truth_now` (the TOB was lost), stamped `t_now`.
  RecordRow take(double t_now_s, std::uint64_t cycle, int n_sources, const std::string& flags,
                 const SceneTruth& truth_now);

 private:
  bool average_;
  std::optional<Pose> gTp_;
  PoseMean measured_, truth_g_, truth_p_;
  double sum_t_s_ = 0;
};

/// The score of a recording.
struct RunScore {
  std::optional<ErrorTable> table;           ///< recorded vs truth (the tip when recorded)
  std::optional<ErrorTable> about_mean;      ///< static experiment: spread about the sample mean (Table 1's convention)
  std::optional<DistanceSummary> deviation;  ///< from the ideal path (not for the static experiment)
};

/// Scores the rows that have both a measurement and a truth (of the tip P when `tip`).
/// @param ideal_path the path the recorded point should follow (closed when first == last); may be empty
RunScore score_recording(const std::vector<RecordRow>& rows, bool tip, const std::string& experiment,
                         const std::vector<Vec3>& ideal_path);

}  // namespace humanpt::report
