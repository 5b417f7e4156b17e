#include "tip_page.hpp"

#include "session_runner.hpp"

#include <humanpt/session/tip_observation.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace humanpt::gui {

using calibration::TipMethod;
using calibration::TipProgress;
using calibration::TipResult;

void TipResidualPlot::set(std::vector<double> residual_mm, double rms_mm) {
  residual_mm_ = std::move(residual_mm);
  rms_mm_ = rms_mm;
  update();
}

void TipResidualPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(250, 250, 250));
  const QRectF box(56, 22, width() - 68, height() - 50);
  p.setPen(QColor(180, 180, 180));
  p.drawRect(box);
  p.setPen(Qt::black);
  p.drawText(QPointF(box.left(), 15), "residual per pose |T_G,i t_P - pivot| (mm)");
  if (residual_mm_.empty()) {
    p.drawText(box, Qt::AlignCenter, "no estimate yet (3 poses are needed)");
    return;
  }
  const double vmax = std::max(*std::max_element(residual_mm_.begin(), residual_mm_.end()), rms_mm_) * 1.15 + 1e-6;
  const std::size_t n = residual_mm_.size();
  auto at = [&](std::size_t i, double v) {
    const double x = n > 1 ? box.left() + box.width() * double(i) / double(n - 1) : box.center().x();
    return QPointF(x, box.bottom() - box.height() * std::clamp(v / vmax, 0.0, 1.0));
  };
  p.setPen(QPen(QColor(150, 150, 150), 1, Qt::DashLine));  // the RMS
  p.drawLine(QPointF(box.left(), at(0, rms_mm_).y()), QPointF(box.right(), at(0, rms_mm_).y()));
  QPainterPath path;
  for (std::size_t i = 0; i < n; ++i) i ? path.lineTo(at(i, residual_mm_[i])) : path.moveTo(at(i, residual_mm_[i]));
  p.setPen(QPen(QColor(0, 90, 200), 1.5));
  p.drawPath(path);
  p.setBrush(QColor(0, 90, 200));
  for (std::size_t i = 0; i < n; ++i) p.drawEllipse(at(i, residual_mm_[i]), 2.5, 2.5);
  p.setPen(Qt::black);
  p.drawText(QPointF(4, box.top() + 10), QString::number(vmax, 'f', 3));
  p.drawText(QPointF(4, box.bottom()), "0");
  p.drawText(QPointF(box.left(), box.bottom() + 16), "pose 0");
  p.drawText(QPointF(box.right() - 60, box.bottom() + 16), QString("pose %1").arg(n - 1));
  p.setPen(QColor(110, 110, 110));
  p.drawText(QPointF(box.left() + 80, box.bottom() + 16), QString("dashed: RMS %1 mm").arg(rms_mm_, 0, 'f', 4));
}

TipPage::TipPage(SessionRunner& runner, QWidget* parent) : QWidget(parent), runner_(runner) {
  try {
    params0_ = calibration::TipCalibrationParams::from_config(runner_.config());
  } catch (const std::exception& e) {
    config_error_ = e.what();  // said on the page; Start refuses
  }
  auto* row = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  auto* box = new QGroupBox("Tip calibration (calibrate-tip)");
  auto* form = new QFormLayout(box);
  poses_ = new QSpinBox;
  poses_->setRange(3, 1000);
  poses_->setValue(params0_.poses);
  poses_->setToolTip("the paper's N: the run ends when this many distinct pauses were taken");
  method_ = new QComboBox;
  method_->addItem("pivot least squares", static_cast<int>(TipMethod::Pivot));
  method_->addItem("paper, eq. 12-13", static_cast<int>(TipMethod::Paper));
  method_->setCurrentIndex(params0_.method == TipMethod::Paper ? 1 : 0);
  method_->setToolTip("which estimate goes into tob_tip.yaml (both are shown when they can run)");
  point_known_ = new QCheckBox("P' known (W, mm)");
  point_known_->setToolTip("off: P' is measured by eq. 10-11 when its mark is shown alone before the TOB");
  point_known_->setChecked(params0_.point_mm.has_value());
  auto* prow = new QHBoxLayout;
  for (int k = 0; k < 3; ++k) {
    point_[k] = new QDoubleSpinBox;
    point_[k]->setRange(-1e5, 1e5);
    point_[k]->setDecimals(2);
    point_[k]->setValue(params0_.point_mm ? (*params0_.point_mm)[k] : 0.0);
    point_[k]->setPrefix(QString("xyz"[k]) + " ");
    prow->addWidget(point_[k]);
  }
  form->addRow("poses N", poses_);
  form->addRow("method", method_);
  form->addRow(point_known_);
  form->addRow(prow);
  start_btn_ = new QPushButton("Start calibration");
  start_btn_->setToolTip("runs the teach loop; hold the tip on P' and tilt the TOB, pausing at each tilt");
  stop_btn_ = new QPushButton("Stop");
  stop_btn_->setToolTip("ends the run now (the robot stops); the poses taken so far are calibrated");
  save_btn_ = new QPushButton("Save tob_tip.yaml");
  save_btn_->setToolTip("writes the estimate of the method shown into <out>/calibrate_tip again");
  auto* brow = new QHBoxLayout;
  for (auto* b : {start_btn_, stop_btn_, save_btn_}) brow->addWidget(b);
  form->addRow(brow);
  left->addWidget(box);
  readout_ = new QLabel("not started");
  readout_->setTextFormat(Qt::RichText);
  readout_->setWordWrap(true);
  readout_->setStyleSheet("font-family: monospace;");
  readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  readout_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  left->addWidget(readout_, 1);
  row->addLayout(left, 1);
  auto* right = new QVBoxLayout;
  plot_ = new TipResidualPlot;
  right->addWidget(plot_, 1);
  status_ = new QLabel;
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  right->addWidget(status_);
  row->addLayout(right, 1);
  connect(start_btn_, &QPushButton::clicked, this, [this] { start(); });
  connect(stop_btn_, &QPushButton::clicked, this, &TipPage::stop);
  connect(save_btn_, &QPushButton::clicked, this, [this] { save(); });
  connect(point_known_, &QCheckBox::toggled, this, [this] { enable(); });
  say(config_error_.isEmpty() ? QString("results go to %1").arg(QString::fromStdString(out_dir()))
                              : "the config's calibration section is wrong: " + config_error_);
  enable();
}

std::string TipPage::out_dir() const { return (std::filesystem::path(runner_.out_dir()) / "calibrate_tip").string(); }

void TipPage::enable() {
  const bool idle = !active_ && !runner_.running();
  for (QWidget* w : {static_cast<QWidget*>(poses_), static_cast<QWidget*>(method_), static_cast<QWidget*>(point_known_)})
    w->setEnabled(idle);
  for (auto* b : point_) b->setEnabled(idle && point_known_->isChecked());
  start_btn_->setEnabled(idle && config_error_.isEmpty());
  stop_btn_->setEnabled(active_);
  save_btn_->setEnabled(idle && cal_ && cal_->pivot());
}

bool TipPage::start() {
  if (active_ || runner_.running()) {
    say("a run is under way: stop it first");
    return false;
  }
  if (!config_error_.isEmpty()) {
    say("the config's calibration section is wrong: " + config_error_);
    return false;
  }
  calibration::TipCalibrationParams p = params0_;
  p.poses = poses_->value();
  p.method = static_cast<TipMethod>(method_->currentData().toInt());
  p.point_mm.reset();
  if (point_known_->isChecked()) p.point_mm = Vec3(point_[0]->value(), point_[1]->value(), point_[2]->value());
  auto cal = std::make_shared<calibration::LiveTipCalibration>(p);
  auto slot = std::make_shared<LatestSlot<TipProgress>>();
  // The loop's thread: one pose check per cycle, and a copy for the page on a new pose or every 10
  // cycles (a few numbers per pose); the slot never makes the loop wait.
  auto hook = [cal, slot](const CycleView& v) {
    const bool new_pose = cal->add(tip_observation(v));
    if (new_pose || v.cycle % 10 == 0) slot->publish(std::make_shared<const TipProgress>(cal->progress()));
    return !cal->complete();
  };
  try {
    std::filesystem::create_directories(out_dir());
    runner_.start_client(hook, out_dir());
  } catch (const std::exception& e) {
    say(QString("cannot start: %1").arg(e.what()));
    return false;
  }
  cal_ = std::move(cal);
  slot_ = std::move(slot);
  shown_.reset();
  files_ = {};
  plot_->set({}, 0);
  active_ = true;
  say(QString("calibrating: hold the tip on P' and tilt the TOB, pausing about a second at each of %1 tilts; "
              "results go to %2").arg(p.poses).arg(QString::fromStdString(out_dir())));
  enable();
  emit started();
  return true;
}

void TipPage::stop() {
  if (active_) runner_.stop();
}

void TipPage::poll() {
  if (active_) {
    if (auto p = slot_->take()) show_progress(std::move(p));
    if (runner_.finished()) finish_run();
  }
  enable();  // another page's run may have started or ended
}

namespace {

QString vec(const Vec3& v) { return QString("[%1, %2, %3]").arg(v.x(), 0, 'f', 3).arg(v.y(), 0, 'f', 3).arg(v.z(), 0, 'f', 3); }

QString estimate_line(const char* name, const TipResult& r, const std::optional<Vec3>& truth) {
  QString s = QString("<b>%1</b>: ^G t_P = %2 mm<br>&nbsp; residual RMS %3 mm, %4 poses, spread %5 deg")
                  .arg(name).arg(vec(r.gTp_mm)).arg(r.residual_rms_mm, 0, 'f', 4).arg(r.n_poses)
                  .arg(r.rotation_spread_deg, 0, 'f', 1);
  if (r.condition_number > 0) s += QString(", cond %1").arg(r.condition_number, 0, 'g', 3);
  if (truth) s += QString("<br>&nbsp; error against the simulator's tip: <b>%1 mm</b>").arg((r.gTp_mm - *truth).norm(), 0, 'f', 4);
  for (const auto& w : r.warnings) s += "<br>&nbsp; <font color='#b9770e'>warning: " + QString::fromStdString(w).toHtmlEscaped() + "</font>";
  return s + "<br>";
}

}  // namespace

void TipPage::show_progress(std::shared_ptr<const TipProgress> p) {
  shown_ = std::move(p);
  const TipProgress& g = *shown_;
  QString t = QString("t %1 s: %2<br>poses %3 of %4").arg(g.t_s, 0, 'f', 1).arg(to_string(g.phase)).arg(g.poses).arg(g.poses_wanted);
  if (g.rejected_repeats) t += QString(", %1 too close to an earlier pose (merged)").arg(g.rejected_repeats);
  t += "<br>";
  if (g.point_mm)
    t += QString("P' %1 mm (%2)<br>").arg(vec(*g.point_mm))
             .arg(g.point_measured ? QString("eq. 10-11, %1 robot poses").arg(g.point_samples) : QString("given"));
  else t += "P' unknown: show its mark alone before the TOB, or give it<br>";
  if (g.pivot) t += estimate_line("pivot least squares", *g.pivot, g.true_gTp_mm);
  if (g.paper) t += estimate_line("paper, eq. 12-13", *g.paper, g.true_gTp_mm);
  if (!g.pivot && !g.paper) t += "no estimate yet (3 poses are needed)<br>";
  if (g.true_gTp_mm) t += QString("simulator's tip (world.tip_mm): %1 mm<br>").arg(vec(*g.true_gTp_mm));
  readout_->setText(t);
  const TipResult* c = g.chosen();
  plot_->set(g.residual_mm, c ? c->residual_rms_mm : 0);
}

void TipPage::finish_run() {
  runner_.join();
  active_ = false;
  cal_->finish();  // the loop's thread has ended: the calibration is the page's now
  show_progress(std::make_shared<const TipProgress>(cal_->progress()));
  enable();
  if (!runner_.error().empty()) {
    say(QString("could not start: %1").arg(QString::fromStdString(runner_.error())));
    return;
  }
  const SessionSummary& run = *runner_.summary();
  const QString why = QString("run ended (%1): ").arg(to_string(run.end));
  if (cal_->poses().size() < 3) {
    try {
      files_ = cal_->write_outputs(out_dir(), nullptr);
    } catch (const std::exception& e) {
      say(why + QString("poses.csv not written: %1").arg(e.what()));
      return;
    }
    say(why + QString("only %1 distinct pauses (at least 3 needed): hold the TOB still for %2 cycles at each tilt, "
                      "%3 deg or more apart; poses in %4")
                  .arg(cal_->poses().size()).arg(cal_->params().stations.min_cycles)
                  .arg(cal_->params().stations.min_separation_deg).arg(QString::fromStdString(files_.poses_csv)));
    return;
  }
  const TipResult* chosen = cal_->chosen();
  if (!chosen) {
    say(why + "the method is paper but P' is unknown: show its mark alone before the TOB, or give it; "
              "choose pivot and Save to keep the pivot estimate");
    return;
  }
  try {
    files_ = cal_->write_outputs(out_dir(), chosen);
  } catch (const std::exception& e) {
    say(why + QString("not saved: %1").arg(e.what()));
    return;
  }
  QString more = cal_->poses().size() < static_cast<std::size_t>(cal_->params().poses)
                     ? QString(" (%1 of the %2 poses asked for)").arg(cal_->poses().size()).arg(cal_->params().poses)
                     : QString();
  say(why + QString("wrote %1%2 (its tip line goes into the tob section of a run config), poses.csv, calibration.png%3")
                .arg(QString::fromStdString(files_.yaml)).arg(more)
                .arg(files_.error_json.empty() ? "" : ", calibration_error.json"));
}

QString TipPage::save() {
  if (!cal_ || active_ || runner_.running()) return {};
  const TipResult* tip = nullptr;
  if (static_cast<TipMethod>(method_->currentData().toInt()) == TipMethod::Paper) {
    if (cal_->paper()) tip = &*cal_->paper();
  } else if (cal_->pivot()) {
    tip = &*cal_->pivot();
  }
  if (!tip) {
    say("not saved: that method has no estimate (pivot: 3 poses; paper: P' known)");
    return {};
  }
  try {
    files_ = cal_->write_outputs(out_dir(), tip);
  } catch (const std::exception& e) {
    say(QString("not saved: %1").arg(e.what()));
    return {};
  }
  say(QString("wrote %1 (%2), poses.csv, calibration.png").arg(QString::fromStdString(files_.yaml))
          .arg(method_->currentText()));
  return QString::fromStdString(files_.yaml);
}

void TipPage::say(const QString& s) { status_->setText(s); }
QString TipPage::status() const { return status_->text(); }
QString TipPage::readout() const { return readout_->text(); }

}  // namespace humanpt::gui
