#include "main_window.hpp"

#include "calibration_pages.hpp"
#include "link_readout.hpp"
#include "live_view.hpp"
#include "path_page.hpp"
#include "plot_strip.hpp"
#include "tip_page.hpp"

#include <humanpt/config.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/tob_layout.hpp>

#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QShortcut>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <cmath>

namespace humanpt::gui {

MainWindow::MainWindow(const std::string& config_file, const std::string& out_dir, QWidget* parent)
    : QMainWindow(parent), runner_(std::make_unique<SessionRunner>(config_file, out_dir)) {
  setWindowTitle(QString("HumanPT - %1").arg(QString::fromStdString(config_file)));
  view_ = new LiveView;
  try {
    view_->set_model(PsvsModel(PsvsParams::from_config(runner_->config().section("psvs"))), 20);
  } catch (const std::exception&) {
    view_->set_model(std::nullopt, 20);  // no psvs section: no axes drawn (the loop will say why it cannot run)
  }
  plot_ = new PlotStrip;
  path_page_ = new PathPage(*runner_);

  auto* live_page = new QWidget;
  auto* live_layout = new QVBoxLayout(live_page);
  live_layout->setContentsMargins(0, 0, 0, 0);
  live_layout->addWidget(view_, 1);
  binary_ = new QCheckBox("binary view (what the threshold keeps)");
  live_layout->addWidget(binary_);
  connect(binary_, &QCheckBox::toggled, view_, &LiveView::set_binary);

  connect(path_page_, &PathPage::replay_started, this, [this] {
    runner_->controls().set_servo_paused(pause_->isChecked());
    plot_->clear();
    was_running_ = true;
    state_->setText("replaying");
    set_message("replaying: the tool tip follows the path (Pause servo pauses it, STOP stops it)");
  });
  tabs_ = new QTabWidget;
  tabs_->addTab(live_page, "Live");
  tabs_->addTab(path_page_, "Path");
  // The calibration commands run beside the session; neither takes the cell while the other holds it.
  calibration_ = new CalibrationPages([this] { return runner_->running() ? QString("the window's session is running") : QString(); },
                                      QString::fromStdString(config_file), QString::fromStdString(runner_->out_dir()));
  runner_->set_cell_guard([this] { return calibration_->holding_cell().toStdString(); });
  tabs_->addTab(calibration_, "Calibration");

  auto* left = new QSplitter(Qt::Vertical);
  left->addWidget(tabs_);
  left->addWidget(plot_);
  left->setStretchFactor(0, 4);
  left->setStretchFactor(1, 1);

  auto* central = new QSplitter(Qt::Horizontal);
  central->addWidget(left);
  central->addWidget(make_controls());
  central->setStretchFactor(0, 3);
  central->setStretchFactor(1, 1);
  setCentralWidget(central);
  resize(1280, 860);
  // The tip calibration page (tip_page.hpp): a teach run with the calibration as its per-cycle hook.
  tip_page_ = new TipPage(*runner_);
  tabs_->addTab(tip_page_, "Tip calibration");
  connect(tip_page_, &TipPage::started, this, [this] {
    runner_->controls().set_servo_paused(pause_->isChecked());
    plot_->clear();
    was_running_ = true;
    state_->setText("calibrating the tip");
    set_message("tip calibration: the servo follows the TOB; each pause is one pose (Tip calibration page)");
  });

  // Esc stops the robot wherever the focus is.
  auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  esc->setContext(Qt::ApplicationShortcut);
  connect(esc, &QShortcut::activated, this, &MainWindow::stop);

  poll_timer_ = new QTimer(this);
  connect(poll_timer_, &QTimer::timeout, this, &MainWindow::poll);
  poll_timer_->start(30);
  jog_timer_ = new QTimer(this);  // re-sends a held jog well inside the loop's dead-man time
  connect(jog_timer_, &QTimer::timeout, this, [this] {
    if (jog_axis_ < 0) return;
    const int axis = jog_axis_ % 6;
    const double sign = jog_axis_ < 6 ? 1 : -1;
    Vec3 v = Vec3::Zero(), w = Vec3::Zero();
    // Asked at the jog's full limit; the loop caps it at kJogSpeedFraction x scale x maxima.
    if (axis < 3) v[axis] = sign * runner_->servo_params().max_linear_mm_s;
    else w[axis - 3] = sign * deg2rad(runner_->servo_params().max_angular_deg_s);
    runner_->controls().jog(v, w, jog_frame_->currentIndex() == 0 ? JogFrame::World : JogFrame::Tool);
  });
  jog_timer_->start(50);
  set_message("ready: Start runs the servo on " +
              QString::fromStdString(runner_->config().section("plugins").get<std::string>("robot", "?")));
}

MainWindow::~MainWindow() = default;

QWidget* MainWindow::make_controls() {
  auto* panel = new QWidget;
  auto* col = new QVBoxLayout(panel);

  auto* servo = new QGroupBox("Servo");
  auto* sl = new QGridLayout(servo);
  start_ = new QPushButton("Start");
  pause_ = new QPushButton("Pause servo");
  pause_->setCheckable(true);
  stop_ = new QPushButton("STOP (Esc)");
  stop_->setStyleSheet("QPushButton { background: #c0392b; color: white; font-weight: bold; padding: 8px; }");
  stop_->setToolTip("stops the robot at once: no further command is sent (always enabled)");
  sl->addWidget(start_, 0, 0);
  sl->addWidget(pause_, 0, 1);
  sl->addWidget(stop_, 1, 0, 1, 2);
  connect(start_, &QPushButton::clicked, this, &MainWindow::start);
  connect(stop_, &QPushButton::clicked, this, &MainWindow::stop);
  connect(pause_, &QPushButton::toggled, this, [this](bool on) {
    runner_->controls().set_servo_paused(on);
    pause_->setText(on ? "Resume servo" : "Pause servo");
  });
  col->addWidget(servo);

  auto* det = new QGroupBox("Detector");
  auto* dl = new QFormLayout(det);
  threshold_ = new QSpinBox;
  threshold_->setRange(0, 254);
  mode_ = new QComboBox;
  for (ThresholdMode m : {ThresholdMode::Fixed, ThresholdMode::Otsu, ThresholdMode::Adaptive, ThresholdMode::BlockMedian})
    mode_->addItem(to_string(m), static_cast<int>(m));
  invert_ = new QCheckBox("invert (dark sources)");
  dl->addRow("threshold T", threshold_);
  dl->addRow("mode", mode_);
  dl->addRow(invert_);
  if (const auto s = runner_->initial_segmentation()) {
    threshold_->setValue(s->threshold);
    mode_->setCurrentIndex(mode_->findData(static_cast<int>(s->mode)));
    invert_->setChecked(s->invert);
  } else {
    det->setEnabled(false);
    det->setToolTip("this detector does not accept changes while running");
  }
  connect(threshold_, qOverload<int>(&QSpinBox::valueChanged), this, [this] { send_segmentation(); });
  connect(mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { send_segmentation(); });
  connect(invert_, &QCheckBox::toggled, this, [this] { send_segmentation(); });
  col->addWidget(det);

  const ServoParams& sp = runner_->servo_params();
  auto* set = new QGroupBox("Teaching");
  auto* tl = new QFormLayout(set);
  dz_ = new QDoubleSpinBox;
  dz_->setObjectName("dz");
  // Within the detector's working range (detector.range_mm, its default 300-1500 mm): a dz beyond it would
  // lose the TOB as soon as the servo got there.
  Vec2 range_mm(300, 1500);
  const ConfigNode det_cfg = runner_->config().section("detector");
  if (det_cfg.defined() && det_cfg.has("range_mm")) range_mm = det_cfg.require<Vec2>("range_mm");
  dz_->setRange(range_mm.x(), range_mm.y());
  dz_->setToolTip(QString("camera-to-TOB distance, within detector.range_mm [%1, %2] mm").arg(range_mm.x()).arg(range_mm.y()));
  dz_->setSuffix(" mm");
  dz_->setValue(sp.dz_mm);
  record_every_ = new QSpinBox;
  record_every_->setRange(1, 10000);
  record_every_->setValue(runner_->run_params().record_every);
  on_loss_ = new QComboBox;
  on_loss_->addItem("stop on current location", static_cast<int>(LossBehaviour::StopOnCurrentLocation));
  on_loss_->addItem("return to the start", static_cast<int>(LossBehaviour::ReturnToInitialLocation));
  on_loss_->setCurrentIndex(sp.on_loss == LossBehaviour::StopOnCurrentLocation ? 0 : 1);
  position_only_ = new QCheckBox("position only with 1-2 sources");
  position_only_->setChecked(true);
  speed_ = new QSlider(Qt::Horizontal);
  speed_->setRange(0, 100);
  speed_->setValue(100);
  auto* speed_label = new QLabel;
  auto show_speed = [this, speed_label, sp] {
    speed_label->setText(QString("%1%: %2 mm/s, %3 deg/s")
                             .arg(speed_->value())
                             .arg(sp.max_linear_mm_s * speed_->value() / 100, 0, 'f', 0)
                             .arg(sp.max_angular_deg_s * speed_->value() / 100, 0, 'f', 0));
  };
  show_speed();
  record_ = new QCheckBox("recording");
  record_->setChecked(true);
  tl->addRow("dz", dz_);
  tl->addRow("record every N cycles", record_every_);
  tl->addRow("TOB lost", on_loss_);
  tl->addRow(position_only_);
  tl->addRow("speed limit", speed_);
  tl->addRow("", speed_label);
  tl->addRow(record_);
  connect(dz_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) { runner_->controls().set_dz_mm(v); });
  connect(record_every_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this](int n) { runner_->controls().set_record_every(n); });
  connect(on_loss_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    runner_->controls().set_on_loss(static_cast<LossBehaviour>(on_loss_->currentData().toInt()));
  });
  connect(position_only_, &QCheckBox::toggled, this, [this](bool on) { runner_->controls().set_position_only(on); });
  connect(speed_, &QSlider::valueChanged, this, [this, show_speed](int v) {
    runner_->controls().set_speed_scale(v / 100.0);
    show_speed();
  });
  connect(record_, &QCheckBox::toggled, this, [this](bool on) { runner_->controls().set_recording(on); });
  col->addWidget(set);
  col->addWidget(make_jog());

  auto* ro = new QGroupBox("State");
  auto* rl = new QVBoxLayout(ro);
  state_ = new QLabel("idle");
  state_->setStyleSheet("font-weight: bold; font-size: 14px;");
  readout_ = new QLabel;
  readout_->setTextFormat(Qt::RichText);
  readout_->setWordWrap(false);  // short lines; unwrapped, the scroll area below scrolls instead of clipping
  readout_->setStyleSheet("font-family: monospace;");
  rl->addWidget(state_);
  // The readouts and the link scroll when the window is too short for them (the state line stays).
  auto* readouts = new QWidget;
  auto* rol = new QVBoxLayout(readouts);
  rol->setContentsMargins(0, 0, 0, 0);
  rol->addWidget(readout_);
  link_ = new LinkReadout;
  rol->addWidget(link_);
  rol->addStretch(1);
  auto* readout_scroll = new QScrollArea;
  readout_scroll->setWidget(readouts);
  readout_scroll->setWidgetResizable(true);
  readout_scroll->setFrameShape(QFrame::NoFrame);
  rl->addWidget(readout_scroll, 1);
  col->addWidget(ro, 1);
  return panel;
}

QWidget* MainWindow::make_jog() {
  auto* box = new QGroupBox("Jog the flange (servo paused; hold the button)");
  auto* g = new QGridLayout(box);
  jog_frame_ = new QComboBox;
  jog_frame_->addItem("world frame W");
  jog_frame_->addItem("tool frame F");
  g->addWidget(jog_frame_, 0, 0, 1, 4);
  const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int axis = 0; axis < 6; ++axis)
    for (int sign = 0; sign < 2; ++sign) {
      auto* b = new QPushButton(QString("%1%2").arg(sign ? "-" : "+").arg(names[axis]));
      b->setAutoRepeat(false);
      const int id = axis + 6 * sign;
      connect(b, &QPushButton::pressed, this, [this, id] { jog_axis_ = id; });
      connect(b, &QPushButton::released, this, [this] {
        jog_axis_ = -1;
        runner_->controls().stop_jog();
      });
      g->addWidget(b, 1 + axis % 3 + (axis >= 3 ? 3 : 0), sign);
    }
  return box;
}

void MainWindow::send_segmentation() {
  SegmentationSettings s;
  s.threshold = threshold_->value();
  s.mode = static_cast<ThresholdMode>(mode_->currentData().toInt());
  s.invert = invert_->isChecked();
  runner_->controls().set_segmentation(s);
}

void MainWindow::start() {
  if (runner_->running()) return;
  try {
    runner_->start();
  } catch (const std::exception& e) {
    set_message(QString("cannot start: %1").arg(e.what()));
    return;
  }
  // The widgets' state goes to the fresh controls of this run (the runner carried over what it knew).
  runner_->controls().set_servo_paused(pause_->isChecked());
  plot_->clear();
  was_running_ = true;
  state_->setText("running");
  set_message("running: the servo follows the TOB");
}

void MainWindow::stop() {
  jog_axis_ = -1;
  runner_->stop();
  if (was_running_) set_message("stop requested: the robot stops at this cycle");
}

void MainWindow::poll() {
  if (auto s = runner_->view().take()) {
    if (runner_->replaying()) {
      link_->show_live(s->link);  // the replay's readout comes from its plot points below
    } else {
      view_->show_snapshot(s);
      show_readout(*s);
    }
  }
  const std::vector<CycleReadout> pts = runner_->view().drain_points();
  if (runner_->replaying() && !pts.empty()) show_replay(pts.back());
  plot_->add(pts);
  if (was_running_ && runner_->finished()) on_finished();
  tip_page_->poll();
  start_->setEnabled(!runner_->running());
}

void MainWindow::show_replay(const CycleReadout& r) {
  state_->setText(QString("replay%1").arg(r.servo_paused ? " PAUSED" : ""));
  readout_->setText(QString("path time %1 s, cycle %2<br>tool tip to path %3 mm<br>cmd %4 mm/s %5 deg/s<br>"
                            "flange %6 mm/s %7 deg/s<br>limits %8 mm/s %9 deg/s<br>robot: %10 warnings")
                        .arg(r.t_s, 0, 'f', 2).arg(r.cycle).arg(r.error_mm, 0, 'f', 2)
                        .arg(r.cmd_linear_mm_s, 0, 'f', 1).arg(r.cmd_angular_deg_s, 0, 'f', 1)
                        .arg(r.flange_linear_mm_s, 0, 'f', 1).arg(r.flange_angular_deg_s, 0, 'f', 1)
                        .arg(r.limit_linear_mm_s, 0, 'f', 0).arg(r.limit_angular_deg_s, 0, 'f', 0)
                        .arg(r.robot_warnings));
}

void MainWindow::show_readout(const LiveSnapshot& s) {
  const CycleReadout& r = s.r;
  QString flags;
  if (r.tracking == Tracking::Lost || r.tracking == Tracking::Returning) flags += " LOST";
  if (r.tracking == Tracking::Returning) flags += " RETURNING";
  if (r.tracking == Tracking::Partial) flags += " PARTIAL";
  if (r.robot_flags & kNearJointLimit) flags += " JOINT-LIMIT";
  if (r.robot_flags & kNearSingularity) flags += " SINGULAR";
  if (r.robot_flags & kSpeedClamped) flags += " CLAMPED";
  if (r.robot_flags & kStaleState) flags += " STALE";
  if (r.servo_paused) flags += " PAUSED";
  if (r.jogging) flags += " JOGGING";
  state_->setText(QString("%1 %2").arg(to_string(r.tracking)).arg(flags.trimmed()));
  state_->setStyleSheet(QString("font-weight: bold; font-size: 14px; color: %1;")
                            .arg(r.tracking == Tracking::Full ? "#1e8449" : r.tracking == Tracking::Partial ? "#b9770e" : "#c0392b"));
  auto over = [](double v, double lim) { return v > lim * (1 + 1e-9) ? " <b>OVER</b>" : ""; };
  QString t;
  t += QString("cycle %1, t %2 s<br>").arg(r.cycle).arg(r.t_s, 0, 'f', 2);
  t += QString("period %1 ms, jitter %2 ms<br>").arg(1e3 * r.wall_period_s, 0, 'f', 2).arg(1e3 * r.jitter_s, 0, 'f', 2);
  t += QString("sources %1 of 3, lost %2 times<br>").arg(r.sources).arg(r.lost_events);
  t += QString("servo error %1 mm, %2 deg<br>").arg(r.error_mm, 0, 'f', 2).arg(r.error_deg, 0, 'f', 2);
  t += QString("cmd %1 mm/s %2 deg/s%3<br>").arg(r.cmd_linear_mm_s, 0, 'f', 1).arg(r.cmd_angular_deg_s, 0, 'f', 1)
           .arg(over(r.cmd_linear_mm_s, r.limit_linear_mm_s));
  t += QString("flange %1 mm/s %2 deg/s<br>").arg(r.flange_linear_mm_s, 0, 'f', 1).arg(r.flange_angular_deg_s, 0, 'f', 1);
  t += QString("limits %1 mm/s %2 deg/s<br>").arg(r.limit_linear_mm_s, 0, 'f', 0).arg(r.limit_angular_deg_s, 0, 'f', 0);
  t += QString("robot: %1 warnings%2<br>")
           .arg(r.robot_warnings)
           .arg(s.last_robot_warning.empty() ? "" : ", last: " + QString::fromStdString(s.last_robot_warning).toHtmlEscaped());
  t += QString("image errors %1<br>").arg(r.source_errors);
  t += QString("recording %1: %2 samples (every %3)<br>").arg(r.recording ? "ON" : "off").arg(r.samples).arg(r.record_every);
  t += QString("dz %1 mm, T %2 (%3%4)").arg(r.dz_mm, 0, 'f', 0).arg(r.segmentation.threshold)
           .arg(to_string(r.segmentation.mode)).arg(r.segmentation.invert ? ", inverted" : "");
  if (!s.tuning_error.empty()) t += "<br><b>detector refused:</b> " + QString::fromStdString(s.tuning_error).toHtmlEscaped();
  readout_->setText(t);
  link_->show_live(s.link);
}

void MainWindow::on_finished() {
  was_running_ = false;
  runner_->join();
  jog_axis_ = -1;
  if (!runner_->error().empty()) {
    state_->setText("not started");
    set_message(QString("could not start: %1").arg(QString::fromStdString(runner_->error())));
    return;
  }
  const SessionSummary& s = *runner_->summary();
  link_->show_ended(s.link);
  state_->setText(QString("%1 ended: %2").arg(runner_->replaying() ? "replay" : "run").arg(to_string(s.end)));
  set_message(QString("run ended (%1): %2; robot %3; %4 state vectors in %5")
                  .arg(to_string(s.end))
                  .arg(QString::fromStdString(s.end_detail))
                  .arg(s.robot_stopped ? "stopped" : "NOT STOPPED")
                  .arg(s.samples)
                  .arg(QString::fromStdString(s.csv_path)));
  path_page_->recording_changed();
}

void MainWindow::set_message(const QString& m) {
  message_ = m;
  statusBar()->showMessage(m);
}

void MainWindow::closeEvent(QCloseEvent* e) {
  runner_->stop();
  runner_->join();
  // A tip calibration under way is calibrated from the poses taken so far and written, as calibrate-tip
  // does on Ctrl-C: closing the window loses nothing recorded.
  if (tip_page_) tip_page_->poll();
  e->accept();
}

}  // namespace humanpt::gui
