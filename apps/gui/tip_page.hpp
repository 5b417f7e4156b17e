#pragma once
// The tip calibration page: `humanpt calibrate-tip` from the window. The operator sets the paper's N
// (poses), the method (pivot LS or the paper's eq. 12-13) and P' if known, starts a teach loop whose
// per-cycle hook is core's LiveTipCalibration, and watches the running estimate ^G t_P, its residual,
// the poses taken, their rotation spread and the condition number, and a plot of the residual per pose.
// The loop's thread publishes a copy of the calibration (TipProgress) into a latest-value slot; the
// window takes it on its 30 ms poll, so the loop never waits for the page. At the end the page writes
// what calibrate-tip writes (tob_tip.yaml, poses.csv, calibration.png, calibration_error.json in
// simulation) into <out>/calibrate_tip and says where.
#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/session/latest_slot.hpp>

#include <QWidget>

#include <memory>
#include <optional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace humanpt::gui {

class SessionRunner;

/// The residual per pose |^W T_G,i ^G t_P - pivot| with its RMS, mm.
class TipResidualPlot : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  void set(std::vector<double> residual_mm, double rms_mm);
  QSize sizeHint() const override { return {480, 180}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::vector<double> residual_mm_;
  double rms_mm_ = 0;
};

class TipPage : public QWidget {
  Q_OBJECT
 public:
  /// The widgets start from the config's `calibration` section (defaults when it has none).
  explicit TipPage(SessionRunner& runner, QWidget* parent = nullptr);

  /// Starts the calibration run with the page's N, method and P'. @return false (the page says why)
  /// when a run is under way, the config's calibration section is wrong, or the loop cannot start.
  bool start();
  /// Stops the run (the robot stops at this cycle); the poses taken so far are calibrated.
  void stop();
  /// Takes the loop's latest progress, and finishes the calibration once the run ended (the window's
  /// timer calls this every 30 ms).
  void poll();
  /// Writes the outputs with the method the page shows now. @return tob_tip.yaml, or "" (says why).
  QString save();

  bool calibrating() const { return active_; }
  /// The progress last shown (null before the first).
  const calibration::TipProgress* progress() const { return shown_.get(); }
  /// What the last finished calibration wrote (empty names when nothing).
  const calibration::TipFiles& files() const { return files_; }
  /// The folder the calibration writes to: <out>/calibrate_tip.
  std::string out_dir() const;
  QString status() const;
  QString readout() const;

  QSpinBox* poses_box() const { return poses_; }
  QComboBox* method_box() const { return method_; }
  QCheckBox* point_known_box() const { return point_known_; }
  QDoubleSpinBox* point_box(int axis) const { return point_[axis]; }
  QPushButton* start_button() const { return start_btn_; }
  QPushButton* stop_button() const { return stop_btn_; }
  QPushButton* save_button() const { return save_btn_; }

 signals:
  void started();

 private:
  void show_progress(std::shared_ptr<const calibration::TipProgress> p);
  void finish_run();
  void say(const QString& s);
  void enable();

  SessionRunner& runner_;
  calibration::TipCalibrationParams params0_;
  QString config_error_;
  QSpinBox* poses_ = nullptr;
  QComboBox* method_ = nullptr;
  QCheckBox* point_known_ = nullptr;
  QDoubleSpinBox* point_[3] = {nullptr, nullptr, nullptr};
  QPushButton *start_btn_ = nullptr, *stop_btn_ = nullptr, *save_btn_ = nullptr;
  QLabel* readout_ = nullptr;
  QLabel* status_ = nullptr;
  TipResidualPlot* plot_ = nullptr;
  std::shared_ptr<calibration::LiveTipCalibration> cal_;  // the loop's while a run is under way
  std::shared_ptr<LatestSlot<calibration::TipProgress>> slot_;
  std::shared_ptr<const calibration::TipProgress> shown_;
  calibration::TipFiles files_;
  bool active_ = false;
};

}  // namespace humanpt::gui
