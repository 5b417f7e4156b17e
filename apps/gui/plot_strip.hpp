#pragma once
// The plot strip: servo error (mm) and commanded / measured flange speed (mm/s) against its limit,
// over the last `span_s` seconds of the robot's time.
#include <humanpt/session/live_view.hpp>

#include <QWidget>

#include <deque>

namespace humanpt::gui {

class PlotStrip : public QWidget {
  Q_OBJECT
 public:
  explicit PlotStrip(QWidget* parent = nullptr, double span_s = 20);
  void add(const std::vector<CycleReadout>& points);
  void clear();
  /// The points on the strip (the last span_s seconds), oldest first.
  const std::deque<CycleReadout>& points() const { return pts_; }
  QSize sizeHint() const override { return {800, 140}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  double span_s_;
  std::deque<CycleReadout> pts_;
};

}  // namespace humanpt::gui
