#include "cell_pages.hpp"

#include <humanpt/config.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/tob_layout.hpp>

#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QRegularExpression>
#include <QSpinBox>
#include <QVBoxLayout>

namespace humanpt::gui {
namespace {

QSpinBox* station_count(const QString& zero_text) {
  auto* s = new QSpinBox;
  s->setRange(0, 200);
  s->setSpecialValueText(zero_text);
  return s;
}

// What both commands print about the acquisition (cell_command.cpp, the acquisition's summary line).
void acquisition_figures(const QString& output, std::vector<Figure>& f) {
  static const QRegularExpression visited(R"(Acquisition: (\d+) stations visited, (\d+) complete)");
  static const QRegularExpression check_stations(R"((\d+) stations, ([0-9.]+) s of robot time)");
  static const QRegularExpression stopped(R"(robot stopped: (yes|no))");
  if (const auto m = visited.match(output); m.hasMatch())
    f.push_back({"stations visited, complete", m.captured(1) + ", " + m.captured(2)});
  else if (const auto c = check_stations.match(output); c.hasMatch())
    f.push_back({"stations", c.captured(1)});
  if (const auto m = stopped.match(output); m.hasMatch()) f.push_back({"robot stopped", m.captured(1)});
}

}  // namespace

// ---- calibrate-cell --------------------------------------------------------------------------------

CellCalibrationPage::CellCalibrationPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent)
    : CommandPage("calibrate-cell", std::move(cell_owner), parent) {
  config = new PathField(PathField::Kind::OpenFile, "Config with a cell_calibration section", "YAML (*.yaml *.yml);;All files (*)");
  config->set_path(session_config);
  stations = station_count("the config's count");
  form()->addRow("config", config);
  form()->addRow("stations", stations);
  progress = new QLabel;
  live_area()->addWidget(progress);
}

QString CellCalibrationPage::build_arguments(QStringList& args) const {
  if (config->path().isEmpty()) return "choose the config (its cell_calibration section)";
  args << "--config" << config->path();
  if (stations->value() > 0) args << "--stations" << QString::number(stations->value());
  return {};
}

void CellCalibrationPage::on_start() { progress->clear(); }

void CellCalibrationPage::on_line(const QString& line) {
  static const QRegularExpression station(R"(^\s*station\s+(\d+): (.*)$)");
  if (const auto m = station.match(line); m.hasMatch()) progress->setText("station " + m.captured(1) + ": " + m.captured(2));
}

void CellCalibrationPage::read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f,
                                       QStringList& pngs) {
  acquisition_figures(output, f);
  if (code != 0) return;
  static const QRegularExpression rms(R"(RMS residual ([0-9.]+) px)");
  if (const auto m = rms.match(output); m.hasMatch()) f.push_back({"RMS residual (px)", m.captured(1)});
  const QString yaml = QDir(out).filePath("cell.yaml");
  if (!need_file(yaml, f)) return;
  try {
    // The core's own readers: what a run config that takes this file would use.
    const Config c = Config::load(yaml.toStdString());
    const PsvsParams p = PsvsParams::from_config(c.section("psvs"));
    f.push_back({"au av (px)", num(p.au, 3) + " " + num(p.av, 3)});
    f.push_back({"u0R v0R (px)", num(p.u0R, 3) + " " + num(p.v0R, 3)});
    f.push_back({"u0L v0L (px)", num(p.u0L, 3) + " " + num(p.v0L, 3)});
    f.push_back({"b (mm)", num(p.b_mm, 4)});
    const StateVector s = c.section("cell").require<StateVector>("fTc");
    f.push_back({"fTc x y z (mm)", num(s.x_mm, 3) + " " + num(s.y_mm, 3) + " " + num(s.z_mm, 3)});
    f.push_back({"fTc yaw pitch roll (deg)", num(s.yaw_deg, 4) + " " + num(s.pitch_deg, 4) + " " + num(s.roll_deg, 4)});
    const TobLayout tob = TobLayout::from_config(c.section("tob"));
    const auto src = tob.sources_in_g();
    const char* names[3] = {"A", "B", "C"};
    for (std::size_t k = 0; k < src.size() && k < 3; ++k)
      f.push_back({QString("TOB source %1 in G (mm)").arg(names[k]),
                   num(src[k].x(), 3) + " " + num(src[k].y(), 3) + " " + num(src[k].z(), 3)});
  } catch (const std::exception& e) {
    f.push_back({"cell.yaml", QString("cannot be read: %1").arg(e.what())});
  }
  for (const char* png : {"stations.png", "residuals.png"})
    if (QFileInfo::exists(QDir(out).filePath(png))) pngs << QDir(out).filePath(png);
}

// ---- check-cell ------------------------------------------------------------------------------------

CellCheckPage::CellCheckPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent)
    : CommandPage("check-cell", std::move(cell_owner), parent) {
  hide_output_dir();  // it writes nothing: the verdict is what it prints
  config = new PathField(PathField::Kind::OpenFile, "Config (the one the replay will use)", "YAML (*.yaml *.yml);;All files (*)");
  config->set_path(session_config);
  against = new PathField(PathField::Kind::Folder, "A calibrate-cell output folder");
  stations = station_count("the config's check_stations");
  form()->addRow("config", config);
  form()->addRow("against (calibrate-cell folder)", against);
  form()->addRow("stations", stations);
  verdict = new QLabel;
  QFont big = verdict->font();
  big.setPointSizeF(big.pointSizeF() * 1.6);
  big.setBold(true);
  verdict->setFont(big);
  verdict->setWordWrap(true);
  live_area()->addWidget(verdict);
}

QString CellCheckPage::build_arguments(QStringList& args) const {
  if (config->path().isEmpty()) return "choose the config";
  args << "--config" << config->path();
  if (!against->path().isEmpty()) args << "--against" << against->path();
  if (stations->value() > 0) args << "--stations" << QString::number(stations->value());
  return {};
}

void CellCheckPage::on_start() { verdict->clear(); }

void CellCheckPage::read_results(int code, const QString&, const QString& output, std::vector<Figure>& f, QStringList&) {
  acquisition_figures(output, f);
  static const QRegularExpression line(R"(^(no drift|DRIFT): (.*)$)", QRegularExpression::MultilineOption);
  const auto m = line.match(output);
  if (!m.hasMatch()) return;  // it did not get that far: the status line and the log say why
  f.push_back({"verdict", m.captured(1)});
  f.push_back({"figures", m.captured(2)});
  const bool drift = m.captured(1) == "DRIFT";
  verdict->setText(drift ? "DRIFT: recalibrate (calibrate-cell)" : "no drift");
  verdict->setStyleSheet(drift ? "color: #c00000" : "color: #008000");
  (void)code;  // 0 no drift, 1 drift: the verdict line says which
}

}  // namespace humanpt::gui
