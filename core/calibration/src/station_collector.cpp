#include <humanpt/calibration/station_collector.hpp>

namespace humanpt::calibration {
namespace {
double angle_deg(const Mat3& a, const Mat3& b) { return rad2deg(Eigen::AngleAxisd(a.transpose() * b).angle()); }
}  // namespace

bool StationCollector::finish_run() {
  const int n = run_.count();
  const Pose mean = n ? run_.mean() : Pose::Identity();
  run_.clear();
  if (n < limits_.min_cycles) return false;
  // Close to a pose already taken: the same pause seen twice (e.g. the slow end of the approach
  // counted first, then the pause proper). Keep the longer, better averaged one.
  for (std::size_t i = 0; i < stations_.size(); ++i)
    if (angle_deg(stations_[i].linear(), mean.linear()) < limits_.min_separation_deg) {
      ++repeats_;
      if (n > cycles_[i]) stations_[i] = mean, cycles_[i] = n;
      return false;
    }
  stations_.push_back(mean);
  cycles_.push_back(n);
  return true;
}

bool StationCollector::add(const Pose& wTg) {
  bool finished = false;
  if (run_.count()) {
    const Pose m = run_.mean();
    if (angle_deg(m.linear(), wTg.linear()) > limits_.steady_deg ||
        (m.translation() - wTg.translation()).norm() > limits_.steady_mm)
      finished = finish_run();
  }
  run_.add(wTg);
  return finished;
}

bool StationCollector::interrupt() { return finish_run(); }

}  // namespace humanpt::calibration
