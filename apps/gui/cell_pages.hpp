#pragma once
// The cell pages of the operator's window: calibrate-cell (the PSVS, ^F T_C and the TOB as built, from the
// TOB and the robot alone) and check-cell (has the cell drifted since?), each running the real `humanpt`
// (CommandPage) on a config with a cell_calibration section (docs/calibration.md, section 6). Both move
// the robot: refused while the window's session runs, and the window refuses to start meanwhile.
//   calibrate  cell.yaml (read by the core's own readers): au av, u0R v0R u0L v0L, b, fTc, the TOB's
//              sources; the printed RMS, stations and robot state; stations.png, residuals.png
//   check      the printed verdict (no drift / DRIFT), RMS, stations and robot state
#include "command_page.hpp"

namespace humanpt::gui {

class CellCalibrationPage : public CommandPage {
  Q_OBJECT
 public:
  /// `session_config`: the window's config, the default.
  CellCalibrationPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent = nullptr);
  PathField* config = nullptr;
  QSpinBox* stations = nullptr;  ///< 0 = the config's cell_calibration.stations.count
  QLabel* progress = nullptr;    ///< the station the arm is at

 protected:
  QString build_arguments(QStringList& args) const override;
  QString uses_cell() const override { return "moves the robot"; }
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
  void on_line(const QString& line) override;
  void on_start() override;
};

class CellCheckPage : public CommandPage {
  Q_OBJECT
 public:
  CellCheckPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent = nullptr);
  PathField* config = nullptr;
  PathField* against = nullptr;  ///< a calibrate-cell folder; empty = the config's own values
  QSpinBox* stations = nullptr;  ///< 0 = the config's cell_calibration.check_stations
  QLabel* verdict = nullptr;     ///< large: no drift (green) or DRIFT (red)

 protected:
  QString build_arguments(QStringList& args) const override;
  QString uses_cell() const override { return "moves the robot"; }
  void read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f, QStringList& pngs) override;
  void on_start() override;
};

}  // namespace humanpt::gui
