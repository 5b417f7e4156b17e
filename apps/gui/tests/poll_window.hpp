#pragma once
// Shared by the window's Qt tests: polls the window (its snapshot and plot queues) until a condition
// holds. The loop runs in its own thread, so a test waits for what it wants to see, never a fixed time.
#include "main_window.hpp"

#include <QElapsedTimer>
#include <QTest>

namespace humanpt::gui_test {

/// Calls w.poll() every ~5 ms until pred() holds (true) or timeout_ms passes (false).
template <class Pred>
bool poll_until(gui::MainWindow& w, Pred pred, int timeout_ms = 30000) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < timeout_ms) {
    w.poll();
    if (pred()) return true;
    QTest::qWait(5);
  }
  return false;
}

}  // namespace humanpt::gui_test
