#include <humanpt/session/live_view.hpp>

namespace humanpt {

bool SnapshotSlot::wanted() const {
  std::lock_guard<std::mutex> lock(m_);
  return taken_;
}

void SnapshotSlot::publish(std::shared_ptr<const LiveSnapshot> s) {
  std::lock_guard<std::mutex> lock(m_);
  latest_ = std::move(s);  // the previous one is freed by whoever holds it last
  taken_ = false;
  ++published_;
}

void SnapshotSlot::add_point(const CycleReadout& r) {
  std::lock_guard<std::mutex> lock(m_);
  points_.push_back(r);
  while (points_.size() > history_max) points_.pop_front();
}

std::shared_ptr<const LiveSnapshot> SnapshotSlot::take() {
  std::lock_guard<std::mutex> lock(m_);
  if (taken_) return nullptr;
  taken_ = true;
  return latest_;
}

std::vector<CycleReadout> SnapshotSlot::drain_points() {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<CycleReadout> out(points_.begin(), points_.end());
  points_.clear();
  return out;
}

std::uint64_t SnapshotSlot::published() const {
  std::lock_guard<std::mutex> lock(m_);
  return published_;
}

}  // namespace humanpt
