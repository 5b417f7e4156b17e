#pragma once
// The live view of the complex image (the paper's Figure 5): the image scaled to the widget, with the
// accepted blobs, their pairs on their scan lines, the labels A, B, C, refused candidates in another
// colour (their reason on hover), blobs kept but not paired, and the TOB frame's axes. The binary mode
// shows what the threshold keeps. The overlay is computed by overlay_items() (pure, for the tests).
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/session/live_view.hpp>

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

namespace humanpt::gui {

/// Image pixel (u, v) -> widget point: pixel (i, j) has its centre at (u, v) = (i, j) and is drawn as the
/// square [off + i s, off + (i + 1) s).
struct ViewTransform {
  double scale = 1, off_x = 0, off_y = 0;
  QPointF to_widget(double u, double v) const { return {off_x + (u + 0.5) * scale, off_y + (v + 0.5) * scale}; }
  /// The largest scale that fits an image of w x h into the widget, centred.
  static ViewTransform fit(int image_w, int image_h, int widget_w, int widget_h);
};

/// The overlay's colours (also the legend in docs/operator.md).
struct OverlayColours {
  static QColor paired() { return QColor(0, 230, 0); }       ///< a blob of a labelled pair: green
  static QColor unpaired() { return QColor(255, 200, 0); }   ///< kept by the segmentation, no pair: amber
  static QColor rejected() { return QColor(255, 40, 40); }   ///< refused candidate: red
  static QColor scan_line() { return QColor(0, 160, 255); }  ///< a pair's scan line: blue
};

struct OverlayItem {
  enum class Kind { PairedBlob, UnpairedBlob, Rejected, ScanLine, Label, AxisX, AxisY, AxisZ };
  Kind kind;
  QPointF a, b;     ///< blob centre (a); line from a to b; rectangle corners a, b (Rejected)
  QString text;     ///< label, or the tooltip (reason, area)
};

/// The overlay of a snapshot in widget coordinates. `model` (may be null) projects the TOB axes.
std::vector<OverlayItem> overlay_items(const LiveSnapshot& s, const ViewTransform& t, const PsvsModel* model,
                                       double axis_length_mm);

class LiveView : public QWidget {
  Q_OBJECT
 public:
  explicit LiveView(QWidget* parent = nullptr);
  void set_model(std::optional<PsvsModel> model, double axis_length_mm);
  void set_binary(bool binary);
  bool binary() const { return binary_; }
  /// Shows a snapshot (the widget keeps it until the next one).
  void show_snapshot(std::shared_ptr<const LiveSnapshot> s);
  const LiveSnapshot* snapshot() const { return snap_.get(); }
  ViewTransform transform() const;
  const std::vector<OverlayItem>& items() const { return items_; }
  QSize sizeHint() const override { return {640, 512}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  void rebuild();
  QImage to_view(const cv::Mat& grey) const;
  std::shared_ptr<const LiveSnapshot> snap_;
  QSize image_size_;
  QImage grey_, bin_;  // scaled to the view
  std::vector<OverlayItem> items_;
  std::optional<PsvsModel> model_;
  double axis_mm_ = 20;
  bool binary_ = false;
};

}  // namespace humanpt::gui
