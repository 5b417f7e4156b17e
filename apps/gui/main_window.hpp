#pragma once
// The operator's window: live view, controls that act on the running loop, readouts, plot strip, and
// the path page. It drives one SessionRunner (core/session in a thread) and polls its latest snapshot
// on a timer; nothing here blocks the loop.
#include "session_runner.hpp"

#include <QMainWindow>

#include <memory>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QTabWidget;
class QTimer;

namespace humanpt::gui {

class CalibrationPages;
class LinkReadout;
class LiveView;
class PathPage;
class PlotStrip;
class TipPage;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// @throws ConfigError / PluginError like SessionRunner.
  MainWindow(const std::string& config_file, const std::string& out_dir, QWidget* parent = nullptr);
  ~MainWindow() override;

  SessionRunner& runner() { return *runner_; }
  LiveView* live_view() const { return view_; }
  PlotStrip* plot() const { return plot_; }
  PathPage* path_page() const { return path_page_; }
  CalibrationPages* calibration_pages() const { return calibration_; }
  /// Polls the loop once (the timer does this every 30 ms): snapshot, plot points, end of the run.
  void poll();
  /// The last error shown in the status line ("" none).
  QString last_message() const { return message_; }
  TipPage* tip_page() const { return tip_page_; }

  // The controls, for the tests (they click them as an operator would).
  QPushButton* start_button() const { return start_; }
  QPushButton* pause_button() const { return pause_; }
  QPushButton* stop_button() const { return stop_; }
  QSpinBox* threshold_box() const { return threshold_; }
  QComboBox* threshold_mode_box() const { return mode_; }
  QCheckBox* invert_box() const { return invert_; }
  QComboBox* on_loss_box() const { return on_loss_; }
  QCheckBox* record_box() const { return record_; }
  QLabel* state_label() const { return state_; }
  QLabel* readout_label() const { return readout_; }
  LinkReadout* link_readout() const { return link_; }

 public slots:
  void start();
  void stop();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  QWidget* make_controls();
  QWidget* make_jog();
  void send_segmentation();
  void show_readout(const LiveSnapshot& s);
  void show_replay(const CycleReadout& r);
  void on_finished();
  void set_message(const QString& m);

  std::unique_ptr<SessionRunner> runner_;
  LiveView* view_ = nullptr;
  PlotStrip* plot_ = nullptr;
  PathPage* path_page_ = nullptr;
  CalibrationPages* calibration_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QTimer* poll_timer_ = nullptr;
  QTimer* jog_timer_ = nullptr;
  QPushButton *start_ = nullptr, *pause_ = nullptr, *stop_ = nullptr;
  QSpinBox* threshold_ = nullptr;
  QComboBox* mode_ = nullptr;
  QCheckBox* invert_ = nullptr;
  QDoubleSpinBox* dz_ = nullptr;
  QSpinBox* record_every_ = nullptr;
  QComboBox* on_loss_ = nullptr;
  QCheckBox* position_only_ = nullptr;
  QSlider* speed_ = nullptr;
  QCheckBox* record_ = nullptr;
  QCheckBox* binary_ = nullptr;
  QComboBox* jog_frame_ = nullptr;
  QLabel* state_ = nullptr;
  QLabel* readout_ = nullptr;
  LinkReadout* link_ = nullptr;
  QString message_;
  int jog_axis_ = -1;  // 0..5: +x..+rz, 6..11: -x..-rz while a jog button is held
  bool was_running_ = false;
  TipPage* tip_page_ = nullptr;
};

}  // namespace humanpt::gui
