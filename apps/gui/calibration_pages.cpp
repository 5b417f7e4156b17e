#include "calibration_pages.hpp"

#include <humanpt/config.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <opencv2/core/persistence.hpp>

#include <algorithm>
#include <cmath>

namespace humanpt::gui {
namespace {

QDoubleSpinBox* spin(double lo, double hi, double value, int decimals, const QString& suffix) {
  auto* b = new QDoubleSpinBox;
  b->setRange(lo, hi), b->setDecimals(decimals), b->setValue(value), b->setSuffix(suffix);
  return b;
}

// The mirror check as calibrate-psvs and check-mirrors print it (print_check in calibrate_psvs_command.cpp).
void mirror_figures(const QString& output, std::vector<Figure>& f) {
  static const QRegularExpression rot(R"(mirrors: rotation between the virtual cameras ([-+0-9.]+) ([-+0-9.]+) ([-+0-9.]+) deg)");
  static const QRegularExpression disp(
      R"(vertical disparity at ([0-9.]+) mm: ([-+0-9.]+) px \(tolerance ([0-9.]+) px\): parallel-camera model \(eq\. 2-6\) (holds|does NOT hold))");
  if (const auto m = rot.match(output); m.hasMatch())
    f.push_back({"mirror rotation x y z (deg)", m.captured(1) + " " + m.captured(2) + " " + m.captured(3)});
  if (const auto m = disp.match(output); m.hasMatch()) {
    f.push_back({"vertical disparity (px)", m.captured(2)});
    f.push_back({"at distance (mm)", m.captured(1)});
    f.push_back({"tolerance (px)", m.captured(3)});
    f.push_back({"parallel model", m.captured(4)});
  }
}


}  // namespace

// ---- calibrate-camera ------------------------------------------------------------------------------

CameraCalibrationPage::CameraCalibrationPage(std::function<QString()> cell_owner, QWidget* parent)
    : CommandPage("calibrate-camera", std::move(cell_owner), parent) {
  board = new BoardBox;
  images = new FileList("Board images", "Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.pgm);;All files (*)");
  form()->addRow(board);
  form()->addRow("board images", images);
}

QString CameraCalibrationPage::build_arguments(QStringList& args) const {
  if (images->files().isEmpty()) return "add the board images";
  board->append_args(args);
  args << images->files();
  return {};
}

void CameraCalibrationPage::read_results(int code, const QString& out, const QString&, std::vector<Figure>& f,
                                         QStringList& pngs) {
  if (code != 0) return;  // the status line has the command's reason; nothing was written
  const QString yaml = QDir(out).filePath("camera.yaml");
  if (!need_file(yaml, f)) return;
  try {
    cv::FileStorage fs(yaml.toStdString(), cv::FileStorage::READ);
    cv::Mat K, D;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    if (K.rows != 3 || K.cols != 3 || D.total() < 4) throw std::runtime_error("no camera_matrix / distortion_coefficients");
    K.convertTo(K, CV_64F), D.convertTo(D, CV_64F);
    f.push_back({"fx (px)", num(K.at<double>(0, 0), 4)});
    f.push_back({"fy (px)", num(K.at<double>(1, 1), 4)});
    f.push_back({"cx (px)", num(K.at<double>(0, 2), 4)});
    f.push_back({"cy (px)", num(K.at<double>(1, 2), 4)});
    const char* names[5] = {"k1", "k2", "p1", "p2", "k3"};
    for (int i = 0; i < static_cast<int>(D.total()) && i < 5; ++i) f.push_back({names[i], num(D.at<double>(i), 6)});
    f.push_back({"RMS (px)", num(static_cast<double>(fs["avg_reprojection_error"]), 4)});
    f.push_back({"views used", QString::number(static_cast<int>(fs["nr_of_frames"]))});
  } catch (const std::exception& e) {
    f.push_back({"camera.yaml", QString("cannot be read: %1").arg(e.what())});
  }
  for (const char* p : {"view_rms.png", "residuals.png", "distortion.png", "uncertainty.png"})
    if (QFileInfo::exists(QDir(out).filePath(p))) pngs << QDir(out).filePath(p);
}

// ---- calibrate-psvs --------------------------------------------------------------------------------

PsvsCalibrationPage::PsvsCalibrationPage(std::function<QString()> cell_owner, QWidget* parent)
    : CommandPage("calibrate-psvs", std::move(cell_owner), parent) {
  board = new BoardBox;
  const QString filter = "Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.pgm);;All files (*)";
  right = new FileList("Images through the right path", filter);
  left = new FileList("Images through the left path", filter);
  right->setToolTip("the left light path covered");
  left->setToolTip("the right path covered; the n-th image shows the board where the n-th right one had it");
  thickness_mm = spin(0.01, 100, 1.0, 3, " mm");
  refraction_index = spin(1.0, 3.0, 1.5, 4, "");
  omega1_deg = spin(0.1, 89.9, 45.0, 3, " deg");
  distance_mm = spin(1, 100000, 600, 0, " mm");
  row_tolerance_px = spin(0.01, 100, 2.5, 2, " px");
  form()->addRow(board);
  form()->addRow("right images", right);
  form()->addRow("left images", left);
  form()->addRow("splitter thickness d", thickness_mm);
  form()->addRow("refraction index n", refraction_index);
  form()->addRow("omega1", omega1_deg);
  form()->addRow("check distance", distance_mm);
  form()->addRow("row tolerance", row_tolerance_px);
}

QString PsvsCalibrationPage::build_arguments(QStringList& args) const {
  const QStringList r = right->files(), l = left->files();
  if (r.isEmpty() || l.isEmpty()) return "add the right and the left images";
  if (r.size() != l.size())
    return QString("%1 right but %2 left images: the n-th of each shows the same board pose").arg(r.size()).arg(l.size());
  board->append_args(args);
  args << "--right" << r << "--left" << l;
  args << "--thickness-mm" << QString::number(thickness_mm->value(), 'g', 10) << "--refraction-index"
       << QString::number(refraction_index->value(), 'g', 10) << "--omega1-deg" << QString::number(omega1_deg->value(), 'g', 10)
       << "--distance-mm" << QString::number(distance_mm->value(), 'g', 10) << "--row-tolerance-px"
       << QString::number(row_tolerance_px->value(), 'g', 10);
  return {};
}

void PsvsCalibrationPage::read_results(int code, const QString& out, const QString& output, std::vector<Figure>& f,
                                       QStringList& pngs) {
  if (code != 0) return;
  const QString yaml = QDir(out).filePath("psvs.yaml");
  if (!need_file(yaml, f)) return;
  try {
    // The core's own reader: what the loop would make of this file.
    const PsvsParams p = PsvsParams::from_config(Config::load(yaml.toStdString()).section("psvs"));
    f.push_back({"au av (px)", num(p.au, 4) + " " + num(p.av, 4)});
    if (p.au_left || p.av_left)
      f.push_back({"au av left (px)", num(p.au_left.value_or(p.au), 4) + " " + num(p.av_left.value_or(p.av), 4)});
    f.push_back({"u0R v0R (px)", num(p.u0R, 4) + " " + num(p.v0R, 4)});
    f.push_back({"u0L v0L (px)", num(p.u0L, 4) + " " + num(p.v0L, 4)});
    f.push_back({"b (mm)", num(p.b_mm, 4)});
    if (p.left_rotation_deg)
      f.push_back({"left_rotation_deg", num(p.left_rotation_deg->x(), 4) + " " + num(p.left_rotation_deg->y(), 4) + " " +
                                            num(p.left_rotation_deg->z(), 4)});
  } catch (const std::exception& e) {
    f.push_back({"psvs.yaml", QString("cannot be read: %1").arg(e.what())});
  }
  mirror_figures(output, f);
  for (const char* p : {"right_residuals.png", "right_uncertainty.png", "left_residuals.png", "left_uncertainty.png"})
    if (QFileInfo::exists(QDir(out).filePath(p))) pngs << QDir(out).filePath(p);
}

// ---- check-mirrors ---------------------------------------------------------------------------------

MirrorCheckPage::MirrorCheckPage(std::function<QString()> cell_owner, const QString& session_config, QWidget* parent)
    : CommandPage("check-mirrors", std::move(cell_owner), parent) {
  hide_output_dir();  // it writes nothing: the figures are what it prints
  mode = new QComboBox;
  mode->addItem("from a calibrate-psvs folder (--from)");
  mode->addItem("live from the TOB (--config)");
  from_dir = new PathField(PathField::Kind::Folder, "A calibrate-psvs output folder");
  config = new PathField(PathField::Kind::OpenFile, "Config", "YAML (*.yaml *.yml);;All files (*)");
  config->set_path(session_config);
  frames = new QSpinBox;
  frames->setRange(0, 1000000);
  frames->setValue(0);
  frames->setSpecialValueText("until the source ends (or Cancel)");
  images = new FileList("Complex images instead of the config's source", "Images (*.png *.jpg *.pgm *.tif);;All files (*)");
  distance_mm = spin(1, 100000, 600, 0, " mm");
  row_tolerance_px = spin(0.01, 100, 2.5, 2, " px");
  form()->addRow("mode", mode);
  form()->addRow("calibration folder", from_dir);
  form()->addRow("live: config", config);
  form()->addRow("live: frames", frames);
  form()->addRow("live: images (optional)", images);
  form()->addRow("check distance", distance_mm);
  form()->addRow("row tolerance", row_tolerance_px);
  auto sync = [this] {
    const bool live = mode_live();
    from_dir->setEnabled(!live);
    config->setEnabled(live), frames->setEnabled(live), images->setEnabled(live);
  };
  connect(mode, qOverload<int>(&QComboBox::currentIndexChanged), this, sync);
  sync();

  latest = new QLabel;
  latest->setStyleSheet("font-size: 15px; font-weight: bold;");
  latest->setWordWrap(true);
  table = new QTableWidget(0, 6);
  table->setHorizontalHeaderLabels({"frame", "rx deg", "ry deg", "rz deg", "disparity px", "model"});
  table->verticalHeader()->setVisible(false);
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table->setMinimumHeight(160);
  live_area()->addWidget(latest);
  live_area()->addWidget(table);
}

bool MirrorCheckPage::mode_live() const { return mode->currentIndex() == 1; }

QString MirrorCheckPage::uses_cell() const { return mode_live() ? "reads the cell's camera" : QString(); }

QString MirrorCheckPage::build_arguments(QStringList& args) const {
  if (mode_live()) {
    if (config->path().isEmpty()) return "choose the config (psvs, tob, image_source, feature_detector)";
    args << "--config" << config->path();
    if (frames->value() > 0) args << "--frames" << QString::number(frames->value());
    args << images->files();
  } else {
    if (from_dir->path().isEmpty()) return "choose a calibrate-psvs output folder";
    args << "--from" << from_dir->path();
  }
  args << "--distance-mm" << QString::number(distance_mm->value(), 'g', 10) << "--row-tolerance-px"
       << QString::number(row_tolerance_px->value(), 'g', 10);
  return {};
}

void MirrorCheckPage::on_start() {
  table->setRowCount(0);
  latest->clear();
}

void MirrorCheckPage::on_line(const QString& line) {
  // The live lines of check_mirrors_live.cpp, as they are printed (one per frame).
  static const QRegularExpression frame(
      R"(^frame +(\d+): +([-+0-9.]+) +([-+0-9.]+) +([-+0-9.]+) deg \(TOB at ([0-9.]+) mm.*vertical disparity at [0-9.]+ mm ([-+0-9.]+) px: (holds|does NOT hold))");
  static const QRegularExpression no_tob(R"(^frame +(\d+): no TOB: (.*)$)");
  QStringList cells;
  if (const auto m = frame.match(line); m.hasMatch()) {
    cells = {m.captured(1), m.captured(2), m.captured(3), m.captured(4), m.captured(6), m.captured(7)};
    latest->setText(QString("frame %1: %2 %3 %4 deg, disparity %5 px: %6")
                        .arg(m.captured(1), m.captured(2), m.captured(3), m.captured(4), m.captured(6), m.captured(7)));
    latest->setStyleSheet(QString("font-size: 15px; font-weight: bold; color: %1;").arg(m.captured(7) == "holds" ? "#1e8449" : "#c0392b"));
  } else if (const auto n = no_tob.match(line); n.hasMatch()) {
    cells = {n.captured(1), "", "", "", "", "no TOB: " + n.captured(2)};
  } else {
    return;
  }
  const int row = table->rowCount();
  table->insertRow(row);
  for (int c = 0; c < cells.size(); ++c) table->setItem(row, c, new QTableWidgetItem(cells[c]));
  table->scrollToBottom();
}

void MirrorCheckPage::read_results(int, const QString&, const QString& output, std::vector<Figure>& f, QStringList&) {
  static const QRegularExpression mean(
      R"(mean of (\d+) frames: ([-+0-9.]+) ([-+0-9.]+) ([-+0-9.]+) deg \(SD of one frame ([0-9.]+) ([0-9.]+) ([0-9.]+)\))");
  if (const auto m = mean.match(output); m.hasMatch()) {
    f.push_back({"frames with the TOB", m.captured(1)});
    f.push_back({"mean left turn x y z (deg)", m.captured(2) + " " + m.captured(3) + " " + m.captured(4)});
    f.push_back({"SD of one frame (deg)", m.captured(5) + " " + m.captured(6) + " " + m.captured(7)});
  }
  mirror_figures(output, f);
}

// ---- calibrate-handeye -----------------------------------------------------------------------------

HandEyeCalibrationPage::HandEyeCalibrationPage(std::function<QString()> cell_owner, const QString& session_config,
                                               QWidget* parent)
    : CommandPage("calibrate-handeye", std::move(cell_owner), parent) {
  mode = new QComboBox;
  mode->addItem("offline: board images and flange poses");
  mode->addItem("live: the arm moves through stations (the TOB, or the config's cell_calibration.board)");
  camera = new PathField(PathField::Kind::OpenFile, "Camera file", "Camera (*.yaml *.yml *.xml);;All files (*)");
  board = new BoardBox;
  images = new FileList("Board images, one per station", "Images (*.png *.jpg *.jpeg *.bmp *.tif);;All files (*)");
  poses = new FileList("Flange poses: pose_fPe_N.yaml (one per image) or one CSV", "Poses (*.yaml *.yml *.csv);;All files (*)");
  free_scale = new QCheckBox("also estimate the board's scale (--free-scale)");
  // The arm's pose errors are modelled by default; the report's held-out table compares with exact poses.
  exact_poses = new QCheckBox("take the robot's poses as exact (--exact-poses)");
  config = new PathField(PathField::Kind::OpenFile, "Config with a cell_calibration section", "YAML (*.yaml *.yml);;All files (*)");
  config->set_path(session_config);
  stations = new QSpinBox;
  stations->setRange(0, 200);
  stations->setSpecialValueText("the config's count");
  form()->addRow("mode", mode);
  form()->addRow("camera (camera.yaml / .xml)", camera);
  form()->addRow(board);
  form()->addRow("board images", images);
  form()->addRow("flange poses", poses);
  form()->addRow(free_scale);
  form()->addRow(exact_poses);
  form()->addRow("live: config", config);
  form()->addRow("live: stations", stations);
  auto sync = [this] {
    const bool live = mode->currentIndex() == 1;
    for (QWidget* w : std::initializer_list<QWidget*>{camera, board, images, poses, free_scale}) w->setEnabled(!live);
    config->setEnabled(live), stations->setEnabled(live);
  };
  connect(mode, qOverload<int>(&QComboBox::currentIndexChanged), this, sync);
  sync();
}

QString HandEyeCalibrationPage::uses_cell() const { return mode->currentIndex() == 1 ? "moves the robot" : QString(); }

QString HandEyeCalibrationPage::build_arguments(QStringList& args) const {
  if (mode->currentIndex() == 1) {
    if (config->path().isEmpty()) return "choose the config (its cell_calibration section)";
    args << "--config" << config->path();
    if (stations->value() > 0) args << "--stations" << QString::number(stations->value());
    if (exact_poses->isChecked()) args << "--exact-poses";
    return {};
  }
  if (camera->path().isEmpty()) return "choose the camera file (calibrate-camera's camera.yaml, or a ViSP camera.xml)";
  if (images->files().isEmpty() || poses->files().isEmpty()) return "add the board images and the flange poses";
  args << "--camera" << camera->path();
  board->append_args(args);
  args << "--images" << images->files() << "--poses" << poses->files();
  if (free_scale->isChecked()) args << "--free-scale";
  if (exact_poses->isChecked()) args << "--exact-poses";
  return {};
}

void HandEyeCalibrationPage::read_results(int code, const QString& out, const QString&, std::vector<Figure>& f,
                                          QStringList& pngs) {
  if (code != 0) return;
  const QString path = QDir(out).filePath("report.json");
  if (!need_file(path, f)) return;
  QFile file(path);
  QJsonParseError err{};
  const QJsonDocument doc = file.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(file.readAll(), &err) : QJsonDocument();
  if (!doc.isObject()) {
    f.push_back({"report.json", "cannot be read: " + (file.isOpen() ? err.errorString() : file.errorString())});
    return;
  }
  const QJsonObject j = doc.object();
  auto six = [](const QJsonValue& v, int a, int b, int decimals) {
    const QJsonArray x = v.toArray();
    QStringList s;
    for (int i = a; i < b && i < x.size(); ++i) s << num(x[i].toDouble(), decimals);
    return s.join(' ');
  };
  f.push_back({"fTc x y z (mm)", six(j["fTc"], 0, 3, 4)});
  f.push_back({"fTc yaw pitch roll (deg)", six(j["fTc"], 3, 6, 4)});
  f.push_back({"SD x y z (mm)", six(j["fTc_sd"], 0, 3, 4)});
  f.push_back({"SD yaw pitch roll (deg)", six(j["fTc_sd"], 3, 6, 4)});
  f.push_back({QString("RMS (%1)").arg(j["unit"].toString()), num(j["rms"].toDouble(), 4)});
  // A station predicted from the others: what a recorded point's error is, this fit beside the best closed form.
  const QJsonObject ho = j["refined_held_out"].toObject();
  if (ho["done"].toBool()) {
    double best_mm = INFINITY, best_deg = INFINITY;
    for (const QJsonValue& m : j["methods"].toArray()) {
      const QJsonObject h = m.toObject()["held_out"].toObject();
      if (!h["done"].toBool()) continue;
      best_mm = std::min(best_mm, h["rms_mm"].toDouble()), best_deg = std::min(best_deg, h["rms_deg"].toDouble());
    }
    f.push_back({"held out (mm, deg)", num(ho["rms_mm"].toDouble(), 3) + " " + num(ho["rms_deg"].toDouble(), 4)});
    if (std::isfinite(best_mm)) f.push_back({"best closed form held out (mm, deg)", num(best_mm, 3) + " " + num(best_deg, 4)});
  }
  int used = 0, all = 0;
  for (const QJsonValue& s : j["stations"].toArray()) ++all, used += s.toObject()["used"].toBool() ? 1 : 0;
  f.push_back({"stations used", QString("%1 of %2").arg(used).arg(all)});
  f.push_back({"refused inputs", QString::number(j["refused"].toArray().size())});
  f.push_back({"largest rotation (deg)", num(j["largest_rotation_deg"].toDouble(), 2)});
  QStringList warnings;
  for (const QJsonValue& w : j["warnings"].toArray()) warnings << w.toObject()["reason"].toString();
  f.push_back({"warnings", warnings.isEmpty() ? "none" : warnings.join("; ")});
  if (QFileInfo::exists(QDir(out).filePath("stations.png"))) pngs << QDir(out).filePath("stations.png");
}

// ---- the tab --------------------------------------------------------------------------------------

CalibrationPages::CalibrationPages(std::function<QString()> cell_owner, const QString& session_config,
                                   const QString& base_out, QWidget* parent)
    : QTabWidget(parent) {
  camera = new CameraCalibrationPage(cell_owner);
  psvs = new PsvsCalibrationPage(cell_owner);
  mirrors = new MirrorCheckPage(cell_owner, session_config);
  handeye = new HandEyeCalibrationPage(cell_owner, session_config);
  const QDir out(QDir(base_out).filePath("calibration"));
  camera->set_output_dir(out.filePath("camera"));
  psvs->set_output_dir(out.filePath("psvs"));
  handeye->set_output_dir(out.filePath("handeye"));
  cell = new CellCalibrationPage(cell_owner, session_config);
  cell_check = new CellCheckPage(cell_owner, session_config);
  cell->set_output_dir(out.filePath("cell"));
  connect(cell, &CommandPage::finished, this, [this](int code) {
    if (code == 0) cell_check->against->set_path(cell->output_dir());
  });
  addTab(camera, "Camera");
  addTab(psvs, "PSVS");
  addTab(mirrors, "Mirror check");
  addTab(handeye, "Hand-eye");
  addTab(cell, "Cell");
  addTab(cell_check, "Cell check");
}

QString CalibrationPages::holding_cell() const {
  if (handeye->holds_cell()) return "calibrate-handeye (live) is moving the robot";
  if (cell->holds_cell()) return "calibrate-cell is moving the robot";
  if (cell_check->holds_cell()) return "check-cell is moving the robot";
  if (mirrors->holds_cell()) return "check-mirrors (live) is reading the camera";
  return {};
}

}  // namespace humanpt::gui
