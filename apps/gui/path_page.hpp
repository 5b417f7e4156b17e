#pragma once
// The path page: the recorded states.csv cleaned up by core/path (outliers, corners, smoothing, lines
// and arcs), previewed in two projections (x-y and x-z, recorded grey, cleaned per segment), saved as
// path.csv and exported as VAL II / URScript into the run's output folder.
#include <humanpt/path/path.hpp>

#include <QWidget>

#include <optional>

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace humanpt::gui {

class SessionRunner;

/// Two projections of a raw and a cleaned path.
class PathPreview : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  void set_paths(const path::RawPath* raw, const path::CleanResult* clean);
  /// A reachability warning drawn on the path (a red cross and its text); nullopt clears it.
  void set_warning(std::optional<Vec3> p_mm, QString text);
  QSize sizeHint() const override { return {640, 320}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  const path::RawPath* raw_ = nullptr;
  const path::CleanResult* clean_ = nullptr;
  std::optional<Vec3> warn_mm_;
  QString warn_text_;
};

class PathPage : public QWidget {
  Q_OBJECT
 public:
  explicit PathPage(SessionRunner& runner, QWidget* parent = nullptr);
  /// A run ended or the recording grew: the clean-up can (re)run.
  void recording_changed();
  /// Cleans the last recording. @return false (and says why in the page) when it could not.
  bool clean_up();
  /// Writes path.csv / the VAL II / the URScript program into the output folder. @return the file, or
  /// "" when it could not (the page says why).
  QString save_path_csv();
  QString export_val2();
  QString export_urscript();
  const std::optional<path::CleanResult>& result() const { return clean_; }
  QString status() const;
  /// The replay's config (plugins.robot, robot, replay sections).
  void set_replay_config(const QString& file);
  /// Checks the saved path.csv against the replay robot's kinematics; draws a failure on the preview.
  /// @return true when reachable.
  bool dry_run();
  /// Starts the replay of path.csv (after the session's own dry run). @return false (says why) if not.
  bool replay();
  QDoubleSpinBox* replay_speed_box() const { return speed_; }

 signals:
  void replay_started();

 private:
  void say(const QString& s);
  SessionRunner& runner_;
  PathPreview* preview_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* table_ = nullptr;
  QPushButton *clean_btn_ = nullptr, *save_btn_ = nullptr, *val2_btn_ = nullptr, *ur_btn_ = nullptr;
  QPushButton *dry_btn_ = nullptr, *replay_btn_ = nullptr;
  QLineEdit* replay_config_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QString path_csv_;  // the last saved path.csv
  std::optional<path::RawPath> raw_;
  std::optional<path::CleanResult> clean_;
  bool tip_ = false;
};

}  // namespace humanpt::gui
