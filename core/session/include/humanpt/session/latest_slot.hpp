#pragma once
// A latest-value slot between the loop's thread and a window, as SnapshotSlot (live_view.hpp) is for
// the cycle's snapshot: the loop publishes an immutable copy (replacing one not yet taken), the window
// takes the newest. Either side holds the lock only to swap a pointer, so the loop never waits for the
// window's drawing.
#include <memory>
#include <mutex>

namespace humanpt {

template <class T>
class LatestSlot {
 public:
  /// Loop side: the new latest value.
  void publish(std::shared_ptr<const T> v) {
    std::lock_guard<std::mutex> lock(m_);
    latest_ = std::move(v);
    fresh_ = true;
  }
  /// Window side: the latest value if a new one arrived since the last take, else null.
  std::shared_ptr<const T> take() {
    std::lock_guard<std::mutex> lock(m_);
    if (!fresh_) return nullptr;
    fresh_ = false;
    return latest_;
  }

 private:
  std::mutex m_;
  std::shared_ptr<const T> latest_;
  bool fresh_ = false;
};

}  // namespace humanpt
