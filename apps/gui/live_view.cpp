#include "live_view.hpp"

#include <opencv2/imgproc.hpp>

#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <algorithm>
#include <cmath>

namespace humanpt::gui {

ViewTransform ViewTransform::fit(int iw, int ih, int ww, int wh) {
  ViewTransform t;
  if (iw <= 0 || ih <= 0 || ww <= 0 || wh <= 0) return t;
  t.scale = std::min(double(ww) / iw, double(wh) / ih);
  t.off_x = 0.5 * (ww - t.scale * iw);
  t.off_y = 0.5 * (wh - t.scale * ih);
  return t;
}

std::vector<OverlayItem> overlay_items(const LiveSnapshot& s, const ViewTransform& t, const PsvsModel* model,
                                       double axis_mm) {
  std::vector<OverlayItem> out;
  const Detection& d = s.detection;
  std::vector<bool> paired(d.blobs.size(), false);
  for (const SourcePair& p : d.pairs) {
    for (int i : {p.right_blob, p.left_blob})
      if (i >= 0 && static_cast<std::size_t>(i) < paired.size()) paired[static_cast<std::size_t>(i)] = true;
    // The scan line the pair was matched on: through both views' blob centres, extended a little.
    const Vec2 r = p.right_px, l = p.left_px;
    const double lo = std::min(r.x(), l.x()) - 20, hi = std::max(r.x(), l.x()) + 20;
    const double slope = std::abs(l.x() - r.x()) > 1e-9 ? (l.y() - r.y()) / (l.x() - r.x()) : 0;
    out.push_back({OverlayItem::Kind::ScanLine, t.to_widget(lo, r.y() + slope * (lo - r.x())),
                   t.to_widget(hi, r.y() + slope * (hi - r.x())), QString()});
    const QString label = to_string(p.label);
    for (const Vec2& c : {r, l}) {
      const QPointF w = t.to_widget(c.x(), c.y());
      out.push_back({OverlayItem::Kind::Label, w + QPointF(8, -8), w, label});
    }
  }
  for (std::size_t i = 0; i < d.blobs.size(); ++i) {
    const Blob& b = d.blobs[i];
    const QPointF c = t.to_widget(b.centre_px.x(), b.centre_px.y());
    const QString tip = QString("blob %1: (%2, %3) px, area %4 px%5")
                            .arg(i)
                            .arg(b.centre_px.x(), 0, 'f', 2)
                            .arg(b.centre_px.y(), 0, 'f', 2)
                            .arg(b.area_px, 0, 'f', 0)
                            .arg(paired[i] ? "" : ": not paired (no partner on its scan line, or the layout's sides do not fit)");
    out.push_back({paired[i] ? OverlayItem::Kind::PairedBlob : OverlayItem::Kind::UnpairedBlob, c, c, tip});
  }
  for (const RejectedBlob& r : s.rejected) {
    // The box's outer edges: pixel i spans [i - 0.5, i + 0.5] in image coordinates.
    out.push_back({OverlayItem::Kind::Rejected, t.to_widget(r.bbox_x - 0.5, r.bbox_y - 0.5),
                   t.to_widget(r.bbox_x + r.bbox_w - 0.5, r.bbox_y + r.bbox_h - 0.5),
                   QString("refused: %1 (%2 px)").arg(QString::fromStdString(r.reason)).arg(r.area_px, 0, 'f', 0)});
  }
  if (model && s.pose.ok) {  // the TOB frame's axes, drawn in the right view
    const Pose& cTg = s.pose.cTg;
    const Vec3 o = cTg.translation();
    const Vec2 o_px = model->project_right(o);
    const OverlayItem::Kind kinds[3] = {OverlayItem::Kind::AxisX, OverlayItem::Kind::AxisY, OverlayItem::Kind::AxisZ};
    for (int k = 0; k < 3; ++k) {
      const Vec2 e_px = model->project_right(o + axis_mm * cTg.linear().col(k));
      if (!o_px.allFinite() || !e_px.allFinite()) continue;
      out.push_back({kinds[k], t.to_widget(o_px.x(), o_px.y()), t.to_widget(e_px.x(), e_px.y()), QString("uvw"[k])});
    }
  }
  return out;
}

LiveView::LiveView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(320, 256);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void LiveView::set_model(std::optional<PsvsModel> model, double axis_length_mm) {
  model_ = std::move(model);
  axis_mm_ = axis_length_mm;
  rebuild();
}

void LiveView::set_binary(bool binary) {
  binary_ = binary;
  update();
}

void LiveView::show_snapshot(std::shared_ptr<const LiveSnapshot> s) {
  snap_ = std::move(s);
  if (snap_ && !snap_->image.empty()) {
    const cv::Mat& m = snap_->image;
    // QImage over the snapshot's pixels, then a deep copy: the widget keeps its own.
    image_size_ = QSize(m.cols, m.rows);
    grey_ = to_view(m);
    bin_ = QImage();  // made when the binary view is drawn: most frames never need it
  }
  rebuild();
}

ViewTransform LiveView::transform() const {
  if (image_size_.isEmpty()) return {};
  return ViewTransform::fit(image_size_.width(), image_size_.height(), width(), height());
}

QImage LiveView::to_view(const cv::Mat& grey) const {
  // Scaled once to the view's size (area average) and made 32-bit here, so that painting is a copy:
  // Qt would otherwise convert and scale the full-size grey image on every paint.
  const ViewTransform t = ViewTransform::fit(grey.cols, grey.rows, width(), height());
  const cv::Size size(std::max(1, static_cast<int>(std::lround(t.scale * grey.cols))),
                      std::max(1, static_cast<int>(std::lround(t.scale * grey.rows))));
  cv::Mat small, bgra;
  cv::resize(grey, small, size, 0, 0, t.scale < 1 ? cv::INTER_AREA : cv::INTER_NEAREST);
  cv::cvtColor(small, bgra, cv::COLOR_GRAY2BGRA);
  return QImage(bgra.data, bgra.cols, bgra.rows, static_cast<qsizetype>(bgra.step), QImage::Format_RGB32).copy();
}

void LiveView::rebuild() {
  items_.clear();
  if (snap_) items_ = overlay_items(*snap_, transform(), model_ ? &*model_ : nullptr, axis_mm_);
  update();
}

void LiveView::resizeEvent(QResizeEvent*) {
  if (snap_ && !snap_->image.empty()) grey_ = to_view(snap_->image), bin_ = QImage();
  rebuild();
}

void LiveView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 40));
  if (grey_.isNull() || !snap_) {
    p.setPen(Qt::white);
    p.drawText(rect(), Qt::AlignCenter, "no image yet: Start runs the cell");
    return;
  }
  const ViewTransform t = transform();
  if (binary_ && bin_.isNull()) bin_ = to_view(binarise(snap_->image, snap_->thresholds));
  // The scaled image is within half a pixel of the exact transform the overlay uses.
  p.drawImage(QPointF(t.off_x, t.off_y), binary_ ? bin_ : grey_);
  p.setRenderHint(QPainter::Antialiasing, true);
  for (const OverlayItem& it : items_) {
    switch (it.kind) {
      case OverlayItem::Kind::ScanLine:
        p.setPen(QPen(OverlayColours::scan_line(), 1, Qt::DashLine));
        p.drawLine(it.a, it.b);
        break;
      case OverlayItem::Kind::PairedBlob:
      case OverlayItem::Kind::UnpairedBlob: {
        // A cross exactly on the centre, a ring around it: the test finds the cross's pixels.
        const QColor c = it.kind == OverlayItem::Kind::PairedBlob ? OverlayColours::paired() : OverlayColours::unpaired();
        p.setPen(QPen(c, 1));
        p.drawEllipse(it.a, 7, 7);
        // The cross aliased: whole pixels of the pure colour, on the pixel that holds the centre
        // (within half a widget pixel), rather than two half-covered rows blended with the disc.
        p.setRenderHint(QPainter::Antialiasing, false);
        const QPoint c0(static_cast<int>(std::floor(it.a.x())), static_cast<int>(std::floor(it.a.y())));
        p.drawLine(c0 + QPoint(-4, 0), c0 + QPoint(4, 0));
        p.drawLine(c0 + QPoint(0, -4), c0 + QPoint(0, 4));
        p.setRenderHint(QPainter::Antialiasing, true);
        break;
      }
      case OverlayItem::Kind::Rejected:
        p.setPen(QPen(OverlayColours::rejected(), 1));
        p.drawRect(QRectF(it.a, it.b).adjusted(-2, -2, 2, 2));
        break;
      case OverlayItem::Kind::Label:
        p.setPen(Qt::white);
        p.drawText(it.a, it.text);
        break;
      case OverlayItem::Kind::AxisX:
      case OverlayItem::Kind::AxisY:
      case OverlayItem::Kind::AxisZ: {
        const QColor c = it.kind == OverlayItem::Kind::AxisX   ? QColor(255, 80, 80)
                         : it.kind == OverlayItem::Kind::AxisY ? QColor(80, 255, 80)
                                                               : QColor(80, 160, 255);
        p.setPen(QPen(c, 2));
        p.drawLine(it.a, it.b);
        p.drawText(it.b + QPointF(3, 3), it.text);
        break;
      }
    }
  }
  p.setPen(Qt::white);
  const CycleReadout& r = snap_->r;
  p.drawText(QPointF(8, 16), QString("%1  cycle %2  %3 sources  %4")
                                  .arg(binary_ ? "binary" : "complex image")
                                  .arg(r.cycle)
                                  .arg(r.sources)
                                  .arg(to_string(r.tracking)));
}

void LiveView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF at = e->position();
  for (const OverlayItem& it : items_) {
    const bool hit = it.kind == OverlayItem::Kind::Rejected
                         ? QRectF(it.a, it.b).adjusted(-4, -4, 4, 4).contains(at)
                         : (it.kind == OverlayItem::Kind::PairedBlob || it.kind == OverlayItem::Kind::UnpairedBlob) &&
                               QLineF(at, it.a).length() < 8;
    if (hit) {
      QToolTip::showText(e->globalPosition().toPoint(), it.text, this);
      return;
    }
  }
  QToolTip::hideText();
}

}  // namespace humanpt::gui
