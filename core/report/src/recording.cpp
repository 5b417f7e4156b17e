#include <humanpt/report/recording.hpp>

namespace humanpt::report {

RecordingWindow::RecordingWindow(bool average, std::optional<Pose> gTp) : average_(average), gTp_(std::move(gTp)) {}

void RecordingWindow::add(double t_s, const std::optional<Pose>& wTg, const SceneTruth& truth) {
  if (!average_) *this = RecordingWindow(average_, gTp_);  // only the last cycle counts
  if (!wTg) return;
  measured_.add(*wTg);
  sum_t_s_ += t_s;
  if (truth.valid) truth_g_.add(truth.wTg), truth_p_.add(truth.wTp);
}

RecordRow RecordingWindow::take(double t_now_s, std::uint64_t cycle, int n_sources, const std::string& flags,
                                const SceneTruth& truth_now) {
  RecordRow row;
  row.cycle = cycle;
  row.n_sources = n_sources;
  row.flags = flags;
  row.t_s = t_now_s;
  if (measured_.count()) {
    row.t_s = sum_t_s_ / measured_.count();
    const Pose wTg = measured_.mean();
    row.X_WG = to_state(wTg);
    if (gTp_) row.X_WP = to_state(wTg * *gTp_);
    if (truth_g_.count()) {
      row.true_X_WG = to_state(truth_g_.mean());
      if (gTp_) row.true_X_WP = to_state(truth_p_.mean());
    }
  } else if (truth_now.valid) {
    row.true_X_WG = to_state(truth_now.wTg);
    if (gTp_) row.true_X_WP = to_state(truth_now.wTp);
  }
  *this = RecordingWindow(average_, gTp_);
  return row;
}

RunScore score_recording(const std::vector<RecordRow>& rows, bool tip, const std::string& experiment,
                         const std::vector<Vec3>& ideal_path) {
  RunScore score;
  std::vector<RecordRow> scored;
  for (const auto& r : rows)
    if (tip ? r.X_WP && r.true_X_WP : r.X_WG && r.true_X_WG) scored.push_back(r);
  if (scored.empty()) return score;
  score.table = compute_errors(scored, tip);
  auto measured_of = [tip](const RecordRow& r) -> const StateVector& { return tip ? *r.X_WP : *r.X_WG; };
  if (experiment == "static") {
    // The paper's Table 1 has ME ~ 1e-13: its "true state" is the mean of its own samples. The same
    // statistics about our sample mean show the precision on the paper's terms.
    std::vector<StateVector> measured;
    for (const auto& r : scored) measured.push_back(measured_of(r));
    std::array<double, 6> acc{};
    for (const auto& m : measured)
      for (std::size_t k = 0; k < 6; ++k) acc[k] += m.as_array()[k] / static_cast<double>(measured.size());
    const StateVector mean{acc[0], acc[1], acc[2], acc[3], acc[4], acc[5]};
    score.about_mean = compute_errors(measured, std::vector<StateVector>(measured.size(), mean));
  } else if (ideal_path.size() > 1) {
    const bool closed = (ideal_path.front() - ideal_path.back()).norm() < 1e-6;
    std::vector<double> d;
    for (const auto& r : scored) {
      const StateVector& x = measured_of(r);
      d.push_back(distance_to_polyline(Vec3(x.x_mm, x.y_mm, x.z_mm), ideal_path, closed));
    }
    score.deviation = summarize_distances(d);
  }
  return score;
}

}  // namespace humanpt::report
