#pragma once
// The calibration pages of the operator's window (issue 14, item 5), one per command (docs/cli.md,
// docs/calibration.md): calibrate-camera, calibrate-psvs, check-mirrors and calibrate-handeye. Each runs
// the real `humanpt` (CommandPage) and shows the figures of the files it wrote:
//   camera   camera.yaml (OpenCV FileStorage): fx fy cx cy, k1 k2 p1 p2 k3, RMS, views; view_rms.png,
//            residuals.png, distortion.png, uncertainty.png
//   psvs     psvs.yaml (its psvs section): au av, u0R v0R u0L v0L, b, left_rotation_deg; and the mirror
//            check it printed; right_ and left_residuals.png, right_ and left_uncertainty.png
//   mirrors  --from DIR: the printed rotation and vertical disparity, holds or not; --config F (live):
//            a table of the per-frame figures as they are printed, then the mean
//   hand-eye report.json (Qt's JSON reader): ^F T_C, its SD, RMS, stations used; stations.png
// Live check-mirrors (the camera) and live hand-eye (the camera and the robot) are refused while the
// window's session runs.
#include "cell_pages.hpp"
#include "command_page.hpp"

#include <QTabWidget>

class QCheckBox;
class QTableWidget;

namespace humanpt::gui {

class CameraCalibrationPage : public CommandPage {
  Q_OBJECT
 public:
  explicit CameraCalibrationPage(std::function<QString()> cell_owner, QWidget* parent = nullptr);
  BoardBox* board = nullptr;
  FileList* images = nullptr;

 protected:
  QString build_arguments(QStringList& args) const override;
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
};

class PsvsCalibrationPage : public CommandPage {
  Q_OBJECT
 public:
  explicit PsvsCalibrationPage(std::function<QString()> cell_owner, QWidget* parent = nullptr);
  BoardBox* board = nullptr;
  FileList *right = nullptr, *left = nullptr;
  QDoubleSpinBox *thickness_mm = nullptr, *refraction_index = nullptr, *omega1_deg = nullptr;
  QDoubleSpinBox *distance_mm = nullptr, *row_tolerance_px = nullptr;

 protected:
  QString build_arguments(QStringList& args) const override;
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
};

class MirrorCheckPage : public CommandPage {
  Q_OBJECT
 public:
  /// `session_config`: the window's config, the default of the live mode.
  MirrorCheckPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent = nullptr);
  QComboBox* mode = nullptr;  ///< 0: from a calibrate-psvs folder, 1: live from a config
  PathField* from_dir = nullptr;
  PathField* config = nullptr;
  QSpinBox* frames = nullptr;  ///< live: 0 = until the source ends or Cancel
  FileList* images = nullptr;  ///< live: images instead of the config's source
  QDoubleSpinBox *distance_mm = nullptr, *row_tolerance_px = nullptr;
  /// Live: one row per printed frame (frame, rx, ry, rz deg, disparity px, verdict).
  QTableWidget* table = nullptr;
  QLabel* latest = nullptr;  ///< live: the last frame's figures, large

 protected:
  QString build_arguments(QStringList& args) const override;
  QString uses_cell() const override;
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
  void on_line(const QString& line) override;
  void on_start() override;

 private:
  bool mode_live() const;
};

class HandEyeCalibrationPage : public CommandPage {
  Q_OBJECT
 public:
  HandEyeCalibrationPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent = nullptr);
  QComboBox* mode = nullptr;  ///< 0: offline (board images + poses), 1: live (the arm moves)
  PathField* camera = nullptr;
  BoardBox* board = nullptr;
  FileList *images = nullptr, *poses = nullptr;
  QCheckBox* free_scale = nullptr;
  QCheckBox* exact_poses = nullptr;
  PathField* config = nullptr;
  QSpinBox* stations = nullptr;  ///< live: 0 = the config's count

 protected:
  QString build_arguments(QStringList& args) const override;
  QString uses_cell() const override;
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
};

/// The pages in one tab widget (the window's "Calibration" tab): these four and the cell's two
/// (cell_pages.hpp).
class CalibrationPages : public QTabWidget {
  Q_OBJECT
 public:
  /// `cell_owner`: "" when the window's session does not hold the robot and camera, else what does.
  /// `base_out`: the window's output folder; each page writes into <base_out>/calibration/<page>.
  CalibrationPages(std::function<QString()> cell_owner, const QString& session_config, const QString& base_out,
                   QWidget* parent = nullptr);
  /// A running command moves the robot or reads the camera: the window must not start its session.
  /// @return "" none, else which command.
  QString holding_cell() const;
  CameraCalibrationPage* camera = nullptr;
  PsvsCalibrationPage* psvs = nullptr;
  MirrorCheckPage* mirrors = nullptr;
  HandEyeCalibrationPage* handeye = nullptr;
  CellCalibrationPage* cell = nullptr;
  CellCheckPage* cell_check = nullptr;  ///< its folder follows the last calibrate-cell that succeeded
};

}  // namespace humanpt::gui
