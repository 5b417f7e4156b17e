#include "path_page.hpp"

#include "session_runner.hpp"

#include <humanpt/atomic_file.hpp>
#include <humanpt/path/path_io.hpp>
#include <humanpt/path/programs.hpp>

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace humanpt::gui {

void PathPreview::set_paths(const path::RawPath* raw, const path::CleanResult* clean) {
  raw_ = raw;
  clean_ = clean;
  update();
}

void PathPreview::set_warning(std::optional<Vec3> p_mm, QString text) {
  warn_mm_ = p_mm;
  warn_text_ = std::move(text);
  update();
}

void PathPreview::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(250, 250, 250));
  if (!raw_ || raw_->p_mm.empty()) {
    p.drawText(rect(), Qt::AlignCenter, "no path yet: record a run, then Clean up");
    return;
  }
  // Two panels, x-y and x-z, each with equal aspect around the recorded points.
  const int w = width() / 2;
  const std::pair<int, int> planes[2] = {{0, 1}, {0, 2}};
  const char* names[2] = {"x-y (mm, W)", "x-z (mm, W)"};
  for (int k = 0; k < 2; ++k) {
    const QRectF box(k * w + 30, 20, w - 40, height() - 40);
    const auto [a, b] = planes[k];
    double lo_a = 1e18, hi_a = -1e18, lo_b = 1e18, hi_b = -1e18;
    for (const Vec3& q : raw_->p_mm)
      lo_a = std::min(lo_a, q[a]), hi_a = std::max(hi_a, q[a]), lo_b = std::min(lo_b, q[b]), hi_b = std::max(hi_b, q[b]);
    const double span = std::max({hi_a - lo_a, hi_b - lo_b, 1.0}) * 1.1;
    const double s = std::min(box.width(), box.height()) / span;
    const double ca = 0.5 * (lo_a + hi_a), cb = 0.5 * (lo_b + hi_b);
    auto at = [&](const Vec3& q) { return QPointF(box.center().x() + s * (q[a] - ca), box.center().y() - s * (q[b] - cb)); };
    p.setPen(QColor(180, 180, 180));
    p.drawRect(box);
    p.setPen(Qt::black);
    p.drawText(QPointF(box.left(), box.top() - 5), names[k]);
    p.setPen(QPen(QColor(150, 150, 150), 1));
    for (std::size_t i = 1; i < raw_->p_mm.size(); ++i) p.drawLine(at(raw_->p_mm[i - 1]), at(raw_->p_mm[i]));
    if (!clean_) continue;
    const QColor seg_colours[2] = {QColor(0, 90, 200), QColor(220, 80, 0)};
    for (std::size_t i = 1; i < clean_->path.size(); ++i) {
      const auto& s0 = clean_->path[i - 1];
      const auto& s1 = clean_->path[i];
      const int seg = s1.segment;
      const bool arc = seg >= 0 && static_cast<std::size_t>(seg) < clean_->segments.size() &&
                       clean_->segments[static_cast<std::size_t>(seg)].kind == path::SegmentKind::kArc;
      p.setPen(QPen(seg_colours[arc ? 1 : 0], 2));
      p.drawLine(at(s0.p_mm), at(s1.p_mm));
    }
    p.setPen(QPen(Qt::black, 1));
    for (const auto& sg : clean_->segments) p.drawEllipse(at(clean_->path[static_cast<std::size_t>(sg.first)].p_mm), 3, 3);
    p.setPen(QPen(Qt::red, 2));
    for (int o : clean_->outliers) p.drawEllipse(at(raw_->p_mm[static_cast<std::size_t>(o)]), 4, 4);
    if (warn_mm_) {  // where the replay robot cannot follow
      const QPointF c = at(*warn_mm_);
      p.setPen(QPen(Qt::red, 3));
      p.drawLine(c + QPointF(-8, -8), c + QPointF(8, 8));
      p.drawLine(c + QPointF(-8, 8), c + QPointF(8, -8));
    }
  }
  if (warn_mm_) {
    p.setPen(Qt::red);
    p.drawText(QPointF(10, 14), "not reachable: " + warn_text_);
  }
  p.setPen(Qt::black);
  p.drawText(QPointF(10, height() - 6), "grey: recorded; blue: line segments; orange: arcs; dots: segment starts; red: outliers");
}

PathPage::PathPage(SessionRunner& runner, QWidget* parent) : QWidget(parent), runner_(runner) {
  auto* col = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  clean_btn_ = new QPushButton("Clean up the recording");
  save_btn_ = new QPushButton("Save path.csv");
  val2_btn_ = new QPushButton("Export VAL II");
  ur_btn_ = new QPushButton("Export URScript");
  save_as_btn_ = new QPushButton("Save path as...");
  save_as_btn_->setToolTip("the cleaned path, the recording (states.csv), VAL II or URScript under a name you choose");
  for (auto* b : {clean_btn_, save_btn_, val2_btn_, ur_btn_, save_as_btn_}) row->addWidget(b);
  col->addLayout(row);
  preview_ = new PathPreview;
  col->addWidget(preview_, 1);
  table_ = new QLabel;
  table_->setStyleSheet("font-family: monospace;");
  table_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  col->addWidget(table_);
  auto* rrow = new QHBoxLayout;
  replay_config_ = new QLineEdit;
  replay_config_->setPlaceholderText("replay config (plugins.robot, robot, replay)");
  speed_ = new QDoubleSpinBox;
  speed_->setRange(1, 100);
  speed_->setValue(15);
  speed_->setSuffix(" mm/s");
  dry_btn_ = new QPushButton("Dry run (reachability)");
  replay_btn_ = new QPushButton("Replay");
  open_cfg_btn_ = new QPushButton("Open replay config...");
  replay_btn_->setToolTip("the session checks reachability again before anything moves; Pause servo pauses it, STOP stops it");
  rrow->addWidget(new QLabel("replay:"));
  rrow->addWidget(replay_config_, 1);
  rrow->addWidget(open_cfg_btn_);
  rrow->addWidget(speed_);
  rrow->addWidget(dry_btn_);
  rrow->addWidget(replay_btn_);
  col->addLayout(rrow);
  connect(dry_btn_, &QPushButton::clicked, this, [this] { dry_run(); });
  connect(replay_btn_, &QPushButton::clicked, this, [this] { replay(); });
  status_ = new QLabel("record a run first");
  status_->setWordWrap(true);
  col->addWidget(status_);
  connect(clean_btn_, &QPushButton::clicked, this, [this] { clean_up(); });
  connect(save_btn_, &QPushButton::clicked, this, [this] { save_path_csv(); });
  connect(val2_btn_, &QPushButton::clicked, this, [this] { export_val2(); });
  connect(ur_btn_, &QPushButton::clicked, this, [this] { export_urscript(); });
  connect(save_as_btn_, &QPushButton::clicked, this, &PathPage::open_save_dialog);
  connect(open_cfg_btn_, &QPushButton::clicked, this, &PathPage::open_replay_config_dialog);
  recording_changed();
}

void PathPage::recording_changed() {
  const bool have = !runner_.record_path().empty() && !runner_.running();
  clean_btn_->setEnabled(have);
  for (auto* b : {save_btn_, val2_btn_, ur_btn_}) b->setEnabled(clean_.has_value() && !runner_.running());
  save_as_btn_->setEnabled(have);
  for (auto* b : {dry_btn_, replay_btn_}) b->setEnabled(!path_csv_.isEmpty() && !runner_.running());
}

void PathPage::set_replay_config(const QString& file) { replay_config_->setText(file); }
QString PathPage::replay_config() const { return replay_config_->text(); }

bool PathPage::dry_run() {
  if (path_csv_.isEmpty() || replay_config_->text().isEmpty()) {
    say("save path.csv and name the replay config first");
    return false;
  }
  std::size_t index = 0;
  std::string bad;
  try {
    bad = runner_.dry_run(replay_config_->text().toStdString(), path_csv_.toStdString(), index);
  } catch (const std::exception& e) {
    say(QString("dry run not possible: %1").arg(e.what()));
    return false;
  }
  if (bad.empty()) {
    preview_->set_warning(std::nullopt, {});
    say("dry run: every pose of the path is reachable within the joint margins, away from singularities");
    return true;
  }
  std::optional<Vec3> at;
  if (clean_ && index < clean_->path.size()) at = clean_->path[index].p_mm;
  preview_->set_warning(at, QString::fromStdString(bad));
  say(QString("dry run: NOT reachable: %1").arg(QString::fromStdString(bad)));
  return false;
}

bool PathPage::replay() {
  if (path_csv_.isEmpty() || replay_config_->text().isEmpty()) {
    say("save path.csv and name the replay config first");
    return false;
  }
  try {
    runner_.start_replay(replay_config_->text().toStdString(), path_csv_.toStdString(), speed_->value());
  } catch (const std::exception& e) {
    say(QString("replay not started: %1").arg(e.what()));
    return false;
  }
  say(QString("replaying %1 at %2 mm/s").arg(path_csv_).arg(speed_->value()));
  emit replay_started();
  recording_changed();
  return true;
}

void PathPage::say(const QString& s) { status_->setText(s); }
QString PathPage::status() const { return status_->text(); }

bool PathPage::clean_up() {
  const std::string file = runner_.record_path();
  if (file.empty()) {
    say("no recording yet");
    return false;
  }
  try {
    path::LoadedPath lp = path::load_path(file);
    clean_ = path::clean_path(lp.raw);
    raw_ = std::move(lp.raw);
    tip_ = lp.tip;
  } catch (const std::exception& e) {
    say(QString("cannot clean up %1: %2").arg(QString::fromStdString(file), e.what()));
    return false;
  }
  preview_->set_paths(&*raw_, &*clean_);
  table_->setText(QString::fromStdString(path::segment_table(clean_->segments)));
  say(QString("%1 recorded points (%2) -> %3 samples, %4 segments, %5 outliers removed")
          .arg(raw_->p_mm.size())
          .arg(tip_ ? "tip" : "TOB centre")
          .arg(clean_->path.size())
          .arg(clean_->segments.size())
          .arg(clean_->outliers.size()));
  recording_changed();
  return true;
}

namespace {
std::string in_out(const SessionRunner& r, const char* name) {
  return (std::filesystem::path(r.out_dir()) / name).string();
}
}  // namespace

QString PathPage::save_path_csv() {
  if (!clean_) return {};
  const std::string f = in_out(runner_, "path.csv");
  try {
    path::write_path_csv(f, clean_->path, tip_);
    path::write_segments_json(in_out(runner_, "segments.json"), clean_->segments);
  } catch (const std::exception& e) {
    say(QString("not saved: %1").arg(e.what()));
    return {};
  }
  say(QString("wrote %1 and segments.json").arg(QString::fromStdString(f)));
  path_csv_ = QString::fromStdString(f);
  recording_changed();
  return path_csv_;
}

QString PathPage::export_val2() {
  if (!clean_) return {};
  const std::string f = in_out(runner_, "SEAM.PG");
  try {
    write_file_atomic(f, path::write_val2(clean_->path, clean_->segments));
  } catch (const std::exception& e) {
    say(QString("VAL II not written: %1").arg(e.what()));
    return {};
  }
  say(QString("wrote %1").arg(QString::fromStdString(f)));
  return QString::fromStdString(f);
}

QString PathPage::export_urscript() {
  if (!clean_) return {};
  const std::string f = in_out(runner_, "seam.script");
  try {
    write_file_atomic(f, path::write_urscript(clean_->path, clean_->segments));
  } catch (const std::exception& e) {
    say(QString("URScript not written: %1").arg(e.what()));
    return {};
  }
  say(QString("wrote %1").arg(QString::fromStdString(f)));
  return QString::fromStdString(f);
}

namespace {
const char* const kSaveFilters[4] = {"cleaned path (*.csv)", "recording, states.csv (*.csv)", "VAL II program (*.PG)",
                                     "URScript program (*.script)"};
const char* const kSaveSuffix[4] = {"csv", "csv", "PG", "script"};

std::string read_all(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

void PathPage::open_save_dialog() {
  if (dialog_) dialog_->close();
  auto* d = new QFileDialog(this, "Save path as", QString::fromStdString(runner_.out_dir()));
  d->setAttribute(Qt::WA_DeleteOnClose);
  d->setOption(QFileDialog::DontUseNativeDialog);  // the same dialog everywhere, and testable
  d->setAcceptMode(QFileDialog::AcceptSave);
  QStringList filters;
  for (const char* f : kSaveFilters) filters << f;
  d->setNameFilters(filters);
  d->selectNameFilter(filters[clean_ ? 0 : 1]);
  connect(d, &QFileDialog::fileSelected, this, [this, d, filters](const QString& file) {
    const auto k = std::max<qsizetype>(0, filters.indexOf(d->selectedNameFilter()));
    // The filter's suffix when the name has none (a default suffix would not follow the filter).
    save_as(QFileInfo(file).suffix().isEmpty() ? file + "." + kSaveSuffix[k] : file, static_cast<SaveAs>(k));
  });
  dialog_ = d;
  d->open();
}

void PathPage::open_replay_config_dialog() {
  if (dialog_) dialog_->close();
  const QString now = replay_config_->text();
  auto* d = new QFileDialog(this, "Open replay config",
                            now.isEmpty() ? QString::fromStdString(runner_.out_dir()) : QFileInfo(now).absolutePath());
  d->setAttribute(Qt::WA_DeleteOnClose);
  d->setOption(QFileDialog::DontUseNativeDialog);
  d->setAcceptMode(QFileDialog::AcceptOpen);
  d->setFileMode(QFileDialog::ExistingFile);
  d->setNameFilters({"YAML config (*.yaml *.yml)", "any file (*)"});
  connect(d, &QFileDialog::fileSelected, this, [this](const QString& file) {
    set_replay_config(file);
    say(QString("replay config: %1").arg(file));
  });
  dialog_ = d;
  d->open();
}

QString PathPage::save_as(const QString& qfile, SaveAs kind) {
  const std::string file = qfile.toStdString();
  try {
    if (kind == SaveAs::Recording) {
      const std::string rec = runner_.record_path();
      if (rec.empty()) throw std::runtime_error("no recording yet");
      write_file_atomic(file, read_all(rec));
      const std::string sidecar = rec + "-metadata.json";
      if (std::filesystem::exists(sidecar)) write_file_atomic(file + "-metadata.json", read_all(sidecar));
      say(QString("wrote %1 (a copy of %2)").arg(qfile, QString::fromStdString(rec)));
      return qfile;
    }
    if (!clean_) throw std::runtime_error("clean up the recording first");
    if (kind == SaveAs::CleanedPath) {
      const std::filesystem::path p(file);
      const std::string segments = (p.parent_path() / (p.stem().string() + "_segments.json")).string();
      path::write_path_csv(file, clean_->path, tip_);
      path::write_segments_json(segments, clean_->segments);
      path_csv_ = qfile;
      recording_changed();
      say(QString("wrote %1 and %2; the dry run and the replay use it").arg(qfile, QString::fromStdString(segments)));
      return qfile;
    }
    write_file_atomic(file, kind == SaveAs::Val2 ? path::write_val2(clean_->path, clean_->segments)
                                                 : path::write_urscript(clean_->path, clean_->segments));
  } catch (const std::exception& e) {
    say(QString("%1 not written: %2").arg(qfile, e.what()));
    return {};
  }
  say(QString("wrote %1").arg(qfile));
  return qfile;
}

}  // namespace humanpt::gui
