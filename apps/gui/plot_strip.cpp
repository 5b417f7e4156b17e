#include "plot_strip.hpp"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace humanpt::gui {

PlotStrip::PlotStrip(QWidget* parent, double span_s) : QWidget(parent), span_s_(span_s) { setMinimumHeight(110); }

void PlotStrip::add(const std::vector<CycleReadout>& points) {
  for (const auto& p : points) pts_.push_back(p);
  while (!pts_.empty() && pts_.back().t_s - pts_.front().t_s > span_s_) pts_.pop_front();
  update();
}

void PlotStrip::clear() {
  pts_.clear();
  update();
}

void PlotStrip::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(25, 25, 30));
  const int half = height() / 2;
  const QRectF top(50, 4, width() - 56, half - 8), bottom(50, half + 4, width() - 56, half - 8);
  p.setPen(QColor(90, 90, 90));
  p.drawRect(top);
  p.drawRect(bottom);
  p.setPen(Qt::lightGray);
  p.drawText(QPointF(4, top.top() + 12), "error");
  p.drawText(QPointF(4, bottom.top() + 12), "speed");
  if (pts_.size() < 2) return;
  const double t1 = pts_.back().t_s, t0 = t1 - span_s_;
  double max_err = 1, max_v = 1;
  for (const auto& q : pts_) {
    if (std::isfinite(q.error_mm)) max_err = std::max(max_err, q.error_mm);
    max_v = std::max({max_v, q.cmd_linear_mm_s, q.flange_linear_mm_s, q.limit_linear_mm_s});
  }
  auto series = [&](const QRectF& box, double vmax, auto value, const QColor& c) {
    QPainterPath path;
    bool first = true;
    for (const auto& q : pts_) {
      const double v = value(q);
      if (!std::isfinite(v)) {
        first = true;
        continue;
      }
      const QPointF at(box.left() + box.width() * (q.t_s - t0) / span_s_, box.bottom() - box.height() * std::min(v, vmax) / vmax);
      if (first) path.moveTo(at), first = false;
      else path.lineTo(at);
    }
    p.setPen(QPen(c, 1.5));
    p.drawPath(path);
  };
  series(top, max_err, [](const CycleReadout& q) { return q.error_mm; }, QColor(255, 180, 0));
  series(bottom, max_v, [](const CycleReadout& q) { return q.limit_linear_mm_s; }, QColor(200, 60, 60));
  series(bottom, max_v, [](const CycleReadout& q) { return q.cmd_linear_mm_s; }, QColor(80, 200, 255));
  series(bottom, max_v, [](const CycleReadout& q) { return q.flange_linear_mm_s; }, QColor(120, 255, 120));
  p.setPen(Qt::lightGray);
  p.drawText(QPointF(top.left() + 6, top.top() + 12), QString("servo error, max %1 mm").arg(max_err, 0, 'f', 1));
  p.drawText(QPointF(bottom.left() + 6, bottom.top() + 12),
             QString("mm/s: cmd blue, measured green, limit red; max %1").arg(max_v, 0, 'f', 0));
}

}  // namespace humanpt::gui
