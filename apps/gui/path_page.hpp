#pragma once
// The path page: the recorded states.csv cleaned up by core/path (outliers, corners, smoothing, lines
// and arcs), previewed in two projections (x-y and x-z, recorded grey, cleaned per segment), saved as
// path.csv and exported as VAL II / URScript into the run's output folder, or under a name the operator
// chooses (Save as...: the cleaned path, the recording, VAL II or URScript); the replay config from a
// text field (for scripts) or a file dialog (Open replay config...).
#include <humanpt/path/path.hpp>

#include <QFileDialog>
#include <QPointer>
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
  /// What Save as... writes.
  enum class SaveAs { CleanedPath, Recording, Val2, URScript };
  /// Writes `kind` to `file` (each to a temporary name, then renamed): the cleaned path CSV and its
  /// segments as <stem>_segments.json next to it (the replay then uses that file), a copy of the run's
  /// states.csv with its metadata sidecar, or the VAL II / URScript program. @return the file, or ""
  /// when it could not (the page says why).
  QString save_as(const QString& file, SaveAs kind);
  /// Opens the Save as... dialog (not blocking; its file filter chooses what is written).
  void open_save_dialog();
  /// Opens the Open replay config... dialog (not blocking); the chosen file goes into the text field.
  void open_replay_config_dialog();
  /// The file dialog last opened while it is open, else null (tests set its file and accept it).
  QFileDialog* file_dialog() const { return dialog_; }
  /// The replay's config (plugins.robot, robot, replay sections).
  void set_replay_config(const QString& file);
  QString replay_config() const;
  /// The path CSV the dry run and the replay use (the last one saved), "" none.
  const QString& path_csv() const { return path_csv_; }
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
  QPushButton *dry_btn_ = nullptr, *replay_btn_ = nullptr, *save_as_btn_ = nullptr, *open_cfg_btn_ = nullptr;
  QPointer<QFileDialog> dialog_;
  QLineEdit* replay_config_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QString path_csv_;  // the last saved path.csv
  std::optional<path::RawPath> raw_;
  std::optional<path::CleanResult> clean_;
  bool tip_ = false;
};

}  // namespace humanpt::gui
