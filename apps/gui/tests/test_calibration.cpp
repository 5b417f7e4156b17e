// The calibration pages of the operator's window (issue 14, item 5), each running the real `humanpt`
// beside the test binary as a QProcess, on data the repository has: ViSP's Franka eye-in-hand set
// (tests/data/visp_franka_eye_in_hand: real chessboard images, flange poses, the camera) for
// calibrate-camera and calibrate-handeye, board pairs rendered through the PSVS's two virtual cameras for
// calibrate-psvs and check-mirrors --from, and complex images rendered by psvs_render through a turned
// left camera for the live check-mirrors. The page's figures are compared with what the command wrote
// (read here by another reader) or printed; a failing command shows its exit status and message; a
// command that needs the cell is refused while the window's session runs, and the reverse.
#include "board_scenes.hpp"
#include "calibration_pages.hpp"
#include "main_window.hpp"

#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/process.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QTabWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace humanpt;
using namespace humanpt::gui;
namespace fs = std::filesystem;

namespace {

const QString kFranka = HUMANPT_SOURCE_DIR "/tests/data/visp_franka_eye_in_hand";

fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("gui_calib_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

QStringList franka(const char* stem, const char* ext) {
  QStringList out;
  for (int i = 1; i <= 8; ++i) out << QString("%1/franka_%2-%3.%4").arg(kFranka, stem).arg(i).arg(ext);
  return out;
}

QStringList franka_poses() {
  QStringList out;
  for (int i = 1; i <= 8; ++i) out << QString("%1/franka_pose_rPe_%2.yaml").arg(kFranka).arg(i);
  return out;
}

bool run_and_wait(CommandPage& page, int timeout_ms = 240000) {
  page.run();
  if (!page.running()) return false;
  return QTest::qWaitFor([&] { return !page.running(); }, timeout_ms);
}

double fig(const CommandPage& p, const char* name, int index = 0) {
  const QStringList parts = p.figure(name).split(' ', Qt::SkipEmptyParts);
  return index < parts.size() ? parts[index].toDouble() : NAN;
}

// A number the command printed: the first capture of `re` in its output.
double printed(const CommandPage& p, const char* re) {
  std::smatch m;
  const std::string out = p.output().toStdString();
  return std::regex_search(out, m, std::regex(re)) ? std::stod(m[1]) : NAN;
}

void set_board(BoardBox& b, const char* kind, int cols, int rows, double square_mm, double pitch_mm = 30) {
  b.kind->setCurrentText(kind);
  b.cols->setValue(cols), b.rows->setValue(rows);
  b.square_mm->setValue(square_mm), b.pitch_mm->setValue(pitch_mm);
}

// The window shown on its Calibration tab at `page`, as the operator sees it (the screenshots).
bool show_page(MainWindow& w, QWidget* page) {
  auto* tabs = qobject_cast<QTabWidget*>(w.calibration_pages()->parentWidget()->parentWidget());
  if (!tabs) return false;
  tabs->setCurrentWidget(w.calibration_pages());
  w.calibration_pages()->setCurrentWidget(page);
  w.show();
  return true;
}

// The plots the page shows are the PNGs the command wrote, at their size or scaled to 640 px wide.
void check_plots(const CommandPage& p, const QStringList& names) {
  QCOMPARE(p.plot_files().size(), names.size());
  for (int i = 0; i < names.size(); ++i) {
    QVERIFY2(p.plot_files()[i].endsWith(names[i]), qPrintable(p.plot_files()[i]));
    const QImage file(p.plot_files()[i]);
    QVERIFY(!file.isNull());
    const QLabel* img = p.plot_labels()[2 * i + 1];
    QVERIFY(!img->pixmap().isNull());
    QCOMPARE(img->pixmap().width(), std::min(file.width(), 640));
  }
}

}  // namespace

class TestCalibration : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void camera_page_on_the_franka_images();
  void failing_command_shows_its_exit_status_and_message();
  void handeye_page_on_the_franka_set();
  void psvs_page_then_mirror_check_from_its_folder();
  void live_mirror_check_shows_every_frame();
  void cell_commands_refused_while_the_session_runs_and_the_reverse();
  void cell_page_calibrates_then_the_check_finds_no_drift();
};

void TestCalibration::initTestCase() {
  if (!fs::exists((kFranka + "/franka_camera.xml").toStdString()))
    QSKIP("tests/data/visp_franka_eye_in_hand not found");
  QVERIFY2(QFileInfo(humanpt_program()).isExecutable(), qPrintable(humanpt_program()));
}

void TestCalibration::camera_page_on_the_franka_images() {
  const fs::path d = temp_dir("camera");
  CameraCalibrationPage page([] { return QString(); });
  page.resize(1200, 800);
  set_board(*page.board, "chessboard", 9, 6, 23.6);
  page.images->set_files(franka("image", "png"));
  page.set_output_dir(QString::fromStdString((d / "out").string()));
  QVERIFY(run_and_wait(page));
  QCOMPARE(page.last_exit_code(), 0);
  QVERIFY2(page.status_label()->text().startsWith("exit 0"), qPrintable(page.status_label()->text()));
  QVERIFY(page.last_arguments().contains("--square-mm") && page.last_arguments().contains("23.6"));
  // The figures against camera.yaml as the calibration library reads it, and the printed summary.
  const calib::CameraModel c = calib::read_opencv_camera((d / "out" / "camera.yaml").string());
  QVERIFY(std::abs(fig(page, "fx (px)") - c.fx) < 1e-4);
  QVERIFY(std::abs(fig(page, "fy (px)") - c.fy) < 1e-4);
  QVERIFY(std::abs(fig(page, "cx (px)") - c.cx) < 1e-4);
  QVERIFY(std::abs(fig(page, "cy (px)") - c.cy) < 1e-4);
  QVERIFY(std::abs(fig(page, "k1") - c.dist[0]) < 1e-6);
  QVERIFY(std::abs(fig(page, "fx (px)") - printed(page, R"(fx ([0-9.]+) \+-)")) < 1e-3);
  QVERIFY(std::abs(fig(page, "RMS (px)") - printed(page, R"(RMS ([0-9.]+) px)")) < 1e-4);
  QCOMPARE(fig(page, "views used"), printed(page, R"(calibrated from (\d+) views)"));
  std::printf("camera page (Franka, 8 views): fx %s fy %s cx %s cy %s RMS %s px\n", qPrintable(page.figure("fx (px)")),
              qPrintable(page.figure("fy (px)")), qPrintable(page.figure("cx (px)")), qPrintable(page.figure("cy (px)")),
              qPrintable(page.figure("RMS (px)")));
  check_plots(page, {"view_rms.png", "residuals.png", "distortion.png", "uncertainty.png"});
  QVERIFY(page.grab().save(QString::fromStdString((d / "camera_page.png").string())));
  std::printf("screenshot: %s\n", (d / "camera_page.png").c_str());
  QVERIFY(page.log()->toPlainText().contains("board found in 8 of 8 images"));
}

void TestCalibration::failing_command_shows_its_exit_status_and_message() {
  const fs::path d = temp_dir("camera_fail");
  CameraCalibrationPage page([] { return QString(); });
  set_board(*page.board, "chessboard", 7, 5, 23.6);  // not the board in these images
  page.images->set_files(franka("image", "png"));
  page.set_output_dir(QString::fromStdString((d / "out").string()));
  QVERIFY(run_and_wait(page));
  QCOMPARE(page.last_exit_code(), 3);  // docs/cli.md: too few usable views
  const QString st = page.status_label()->text();
  QVERIFY2(st.startsWith("exit 3: ") && st.contains("too few usable views"), qPrintable(st));
  QVERIFY(page.figures().empty());
  QVERIFY(page.plot_files().isEmpty());
  QVERIFY(!fs::exists(d / "out" / "camera.yaml"));

  // Bad input never starts a process: the page says what is missing.
  CameraCalibrationPage empty([] { return QString(); });
  empty.set_output_dir(QString::fromStdString((d / "out2").string()));
  empty.run();
  QVERIFY(!empty.running());
  QVERIFY2(empty.status_label()->text().contains("add the board images"), qPrintable(empty.status_label()->text()));
  // A bad option value is the command's own exit 2 with its message.
  empty.images->set_files({QString::fromStdString((d / "missing.png").string())});
  QVERIFY(run_and_wait(empty));
  QVERIFY2(empty.last_exit_code() != 0, qPrintable(empty.status_label()->text()));
  QVERIFY2(empty.status_label()->text().startsWith(QString("exit %1").arg(empty.last_exit_code())), qPrintable(empty.status_label()->text()));
}

void TestCalibration::handeye_page_on_the_franka_set() {
  const fs::path d = temp_dir("handeye");
  // In the window, as the operator sees it (the screenshot of docs/operator.md).
  MainWindow w(test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_static.yaml", HUMANPT_PLUGIN_DIR, "gui_calib",
                                    [](YAML::Node&) {}),
               (d / "session").string());
  QVERIFY(show_page(w, w.calibration_pages()->handeye));
  HandEyeCalibrationPage& page = *w.calibration_pages()->handeye;
  // Paths as an operator in the data folder types them (relative to the window's working directory,
  // which the command inherits); the screenshot then shows no machine's folders.
  const QString cwd = QDir::currentPath();
  QVERIFY(QDir::setCurrent(kFranka));
  page.camera->set_path("franka_camera.xml");
  set_board(*page.board, "chessboard", 9, 6, 23.6);
  QStringList images, poses;
  for (const QString& f : franka("image", "png")) images << QFileInfo(f).fileName();
  for (const QString& f : franka_poses()) poses << QFileInfo(f).fileName();
  page.images->set_files(images);
  page.poses->set_files(poses);
  page.set_output_dir(QString::fromStdString((d / "out").string()));
  const bool ran = run_and_wait(page);
  QDir::setCurrent(cwd);
  QVERIFY(ran);
  QCOMPARE(page.last_exit_code(), 0);
  std::ifstream in(d / "out" / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (int k = 0; k < 3; ++k) {
    QVERIFY(std::abs(fig(page, "fTc x y z (mm)", k) - j["fTc"][k].get<double>()) < 1e-4);
    QVERIFY(std::abs(fig(page, "fTc yaw pitch roll (deg)", k) - j["fTc"][3 + k].get<double>()) < 1e-4);
    QVERIFY(std::abs(fig(page, "SD x y z (mm)", k) - j["fTc_sd"][k].get<double>()) < 1e-4);
  }
  QVERIFY(std::abs(fig(page, "RMS (px)") - j["rms"].get<double>()) < 1e-4);
  QVERIFY(std::abs(fig(page, "held out (mm, deg)", 0) - j["refined_held_out"]["rms_mm"].get<double>()) < 1e-3);
  QVERIFY(std::abs(fig(page, "held out (mm, deg)", 1) - j["refined_held_out"]["rms_deg"].get<double>()) < 1e-4);
  double best_mm = 1e9;
  for (const auto& m : j["methods"])
    if (m["held_out"]["done"].get<bool>()) best_mm = std::min(best_mm, m["held_out"]["rms_mm"].get<double>());
  QVERIFY(std::abs(fig(page, "best closed form held out (mm, deg)", 0) - best_mm) < 1e-3);
  int used = 0;
  for (const auto& s : j["stations"]) used += s["used"].get<bool>();
  QCOMPARE(page.figure("stations used"), QString("%1 of %2").arg(used).arg(j["stations"].size()));
  std::printf("hand-eye page (Franka): fTc %s mm, %s deg, RMS %s px, stations %s\n", qPrintable(page.figure("fTc x y z (mm)")),
              qPrintable(page.figure("fTc yaw pitch roll (deg)")), qPrintable(page.figure("RMS (px)")),
              qPrintable(page.figure("stations used")));
  check_plots(page, {"stations.png"});
  QTest::qWait(50);
  QTest::qWait(200);  // the layout follows the new texts in the event loop
  QVERIFY(w.grab().save(QString::fromStdString((d / "handeye_window.png").string())));
  std::printf("screenshot: %s\n", (d / "handeye_window.png").c_str());

  // The default models the arm's pose errors; with the poses taken as exact the fit trades rotation for the
  // arm's position errors and predicts a left-out station's orientation worse (docs/calibration.md, hand-eye 5).
  QVERIFY(!page.last_arguments().contains("--exact-poses"));
  QVERIFY(j["variance_components"].is_object());
  const double modelled_deg = fig(page, "held out (mm, deg)", 1);
  page.exact_poses->setChecked(true);
  QVERIFY(QDir::setCurrent(kFranka));
  const bool again = run_and_wait(page);
  QDir::setCurrent(cwd);
  QVERIFY(again);
  QCOMPARE(page.last_exit_code(), 0);
  QVERIFY(page.last_arguments().contains("--exact-poses"));
  std::ifstream in2(d / "out" / "report.json");
  const nlohmann::json j2 = nlohmann::json::parse(in2);
  QVERIFY(!j2["arm_model"].get<bool>());
  QVERIFY(std::abs(fig(page, "held out (mm, deg)", 1) - j2["refined_held_out"]["rms_deg"].get<double>()) < 1e-4);
  std::printf("held out orientation: %.4f deg with the arm modelled, %.4f deg with the poses exact\n", modelled_deg,
              fig(page, "held out (mm, deg)", 1));
  QVERIFY(fig(page, "held out (mm, deg)", 1) > modelled_deg);
}

void TestCalibration::psvs_page_then_mirror_check_from_its_folder() {
  const fs::path d = temp_dir("psvs");
  // 10 square-grid pairs through the paper's PSVS (aligned mirrors), as test_calibrate_psvs_command renders them.
  calib::BoardSpec spec;
  spec.kind = calib::BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const PsvsModel model{PsvsParams{}};
  const BoardCamera rc = BoardCamera::psvs_view(model, false), lc = BoardCamera::psvs_view(model, true);
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  const auto views = calib::testing::calibration_views(spec, rc, 10, ro, 31, 750);
  QStringList right, left;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const fs::path rf = d / ("right_" + std::to_string(i) + ".png"), lf = d / ("left_" + std::to_string(i) + ".png");
    QVERIFY(cv::imwrite(rf.string(), views[i].view.image));
    QVERIFY(cv::imwrite(lf.string(), render_board(calib::testing::pattern_of(spec), lc, views[i].cTb, ro).image));
    right << QString::fromStdString(rf.string()), left << QString::fromStdString(lf.string());
  }
  PsvsCalibrationPage page([] { return QString(); });
  set_board(*page.board, "squares", 7, 5, 20, 30);
  page.right->set_files(right);
  page.left->set_files(left);
  const fs::path out = d / "out";
  page.set_output_dir(QString::fromStdString(out.string()));
  QVERIFY(run_and_wait(page));
  QCOMPARE(page.last_exit_code(), 0);
  const YAML::Node y = YAML::LoadFile((out / "psvs.yaml").string())["psvs"];
  QVERIFY(std::abs(fig(page, "au av (px)", 0) - y["au"].as<double>()) < 1e-4);
  QVERIFY(std::abs(fig(page, "u0R v0R (px)", 0) - y["u0R"].as<double>()) < 1e-4);
  QVERIFY(std::abs(fig(page, "u0L v0L (px)", 1) - y["v0L"].as<double>()) < 1e-4);
  QVERIFY(std::abs(fig(page, "b (mm)") - y["b"].as<double>()) < 1e-4);
  QVERIFY(std::abs(fig(page, "b (mm)") - PsvsParams{}.b_mm) < 0.2);  // the renderer's truth, as the command's test
  QCOMPARE(page.figure("parallel model"), QString("holds"));
  check_plots(page, {"right_residuals.png", "right_uncertainty.png", "left_residuals.png", "left_uncertainty.png"});
  const double disparity = fig(page, "vertical disparity (px)");
  QVERIFY(std::isfinite(disparity));

  MirrorCheckPage mirrors([] { return QString(); }, QString());
  mirrors.mode->setCurrentIndex(0);
  mirrors.from_dir->set_path(QString::fromStdString(out.string()));
  QVERIFY(run_and_wait(mirrors));
  QCOMPARE(mirrors.last_exit_code(), 0);  // the parallel model holds
  QCOMPARE(mirrors.figure("parallel model"), QString("holds"));
  // The same check, recomputed from intrinsics.yml / extrinsics.yml.
  QVERIFY(std::abs(fig(mirrors, "vertical disparity (px)") - disparity) <= 0.002);
  QVERIFY(!mirrors.last_arguments().contains("--out"));
}

void TestCalibration::live_mirror_check_shows_every_frame() {
  const fs::path d = temp_dir("mirrors_live");
  // Complex images through a left camera turned by (0.25, -0.1, 0.3) deg (the renderer's truth), read by a
  // config that assumes aligned mirrors, as test_check_mirrors_cli does.
  std::string example = test::read_text(HUMANPT_SOURCE_DIR "/configs/psvs_example.yaml");
  const auto at = example.find("\npsvs:\n");
  QVERIFY(at != std::string::npos);
  std::string turned = example;
  turned.insert(at + 7, "  left_rotation_deg: [0.25, -0.1, 0.3]\n");
  std::ofstream(d / "render.yaml") << turned;
  const auto r = test::run_shell(HUMANPT_BIN_DIR "/psvs_render --config " + (d / "render.yaml").string() + " --out " +
                                 (d / "frames").string() + " --count 8 --seed 777 --conditions nominal");
  QVERIFY2(r.code == 0, r.out.c_str());
  std::ofstream(d / "live.yaml") << example << "\nimage_source:\n  files: [\"" << (d / "frames").string() << "/*.png\"]\n";

  MirrorCheckPage page([] { return QString(); }, QString::fromStdString((d / "live.yaml").string()));
  page.resize(1200, 800);
  page.mode->setCurrentIndex(1);
  QVERIFY(run_and_wait(page));
  QCOMPARE(page.last_exit_code(), 1);  // 0.25 deg about x is out of the 2.5 px tolerance
  QCOMPARE(page.table->rowCount(), 8);
  double sum[3] = {0, 0, 0};
  for (int row = 0; row < 8; ++row) {
    QCOMPARE(page.table->item(row, 0)->text().toInt(), row + 1);
    const double truth[3] = {0.25, -0.10, 0.30}, tol[3] = {0.04, 0.04, 0.2};
    for (int k = 0; k < 3; ++k) {
      const double v = page.table->item(row, 1 + k)->text().toDouble();
      QVERIFY2(std::abs(v - truth[k]) < tol[k], qPrintable(QString("frame %1 axis %2: %3").arg(row + 1).arg(k).arg(v)));
      sum[k] += v;
    }
    QCOMPARE(page.table->item(row, 5)->text(), QString("does NOT hold"));
  }
  // The printed mean is the mean of the rows the page shows.
  for (int k = 0; k < 3; ++k) QVERIFY(std::abs(fig(page, "mean left turn x y z (deg)", k) - sum[k] / 8) < 2e-4);
  QCOMPARE(page.figure("frames with the TOB"), QString("8"));
  QCOMPARE(page.figure("parallel model"), QString("does NOT hold"));
  QVERIFY(page.latest->text().startsWith("frame 8:"));
  QTest::qWait(200);  // the layout follows the new texts in the event loop
  page.grab().save(QString::fromStdString((d / "mirrors_live_page.png").string()));
}

void TestCalibration::cell_commands_refused_while_the_session_runs_and_the_reverse() {
  const fs::path d = temp_dir("refuse");
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_handeye.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_calib", [](YAML::Node& c) {
                                                 c["run"]["samples"] = 0;
                                                 c["run"]["max_duration_s"] = 120;
                                               });
  MainWindow w(cfg, (d / "out").string());
  w.runner().set_pace_real_time(false);
  HandEyeCalibrationPage& he = *w.calibration_pages()->handeye;
  QCOMPARE(he.config->path(), QString::fromStdString(cfg));  // the window's config is the live default
  he.mode->setCurrentIndex(1);
  w.start();
  QVERIFY(w.runner().running());
  he.run();
  QVERIFY(!he.running());
  QVERIFY2(he.status_label()->text().startsWith("refused: this command moves the robot"), qPrintable(he.status_label()->text()));
  MirrorCheckPage& mc = *w.calibration_pages()->mirrors;
  mc.mode->setCurrentIndex(1);
  mc.run();
  QVERIFY(!mc.running());
  QVERIFY2(mc.status_label()->text().contains("reads the cell's camera"), qPrintable(mc.status_label()->text()));
  // An offline command needs no cell: it runs beside the session.
  CameraCalibrationPage& cam = *w.calibration_pages()->camera;
  set_board(*cam.board, "chessboard", 9, 6, 23.6);
  cam.images->set_files(franka("image", "png").mid(0, 5));
  cam.run();
  QVERIFY(cam.running());
  w.stop();
  QVERIFY(QTest::qWaitFor([&] { w.poll(); return w.runner().finished(); }, 20000));
  w.poll();
  QVERIFY(QTest::qWaitFor([&] { return !cam.running(); }, 120000));
  QCOMPARE(cam.last_exit_code(), 0);

  // The reverse: while the live hand-eye moves the robot, the window does not start its session.
  he.stations->setValue(40);  // long enough to be still moving when the window tries
  he.run();
  QVERIFY(he.running() && he.holds_cell());
  w.start();
  QVERIFY(!w.runner().running());
  QVERIFY2(w.last_message().contains("calibrate-handeye (live) is moving the robot"), qPrintable(w.last_message()));
  he.cancel();  // SIGTERM: the command stops its robot and exits
  QVERIFY(QTest::qWaitFor([&] { return !he.running(); }, 30000));
  QVERIFY2(he.last_exit_code() != 0, qPrintable(he.status_label()->text()));
  w.start();  // free again
  QVERIFY(w.runner().running());
  w.stop();
  QVERIFY(QTest::qWaitFor([&] { w.poll(); return w.runner().finished(); }, 20000));
}

// calibrate-cell on the simulated cell as built (configs/sim_calibrate_cell.yaml: its truth differs from the
// nominal values the config starts from), then check-cell against that folder. The page's figures are read
// back from cell.yaml by yaml-cpp here and compared with the simulator's truth.
void TestCalibration::cell_page_calibrates_then_the_check_finds_no_drift() {
  const fs::path d = temp_dir("cell");
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_cell.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_cell", [](YAML::Node&) {});
  MainWindow w(cfg, (d / "out").string());
  QVERIFY(show_page(w, w.calibration_pages()->cell_check));
  CellCalibrationPage& cal = *w.calibration_pages()->cell;
  CellCheckPage& chk = *w.calibration_pages()->cell_check;
  QCOMPARE(cal.config->path(), QString::fromStdString(cfg));
  QVERIFY(chk.against->path().isEmpty());
  QVERIFY(run_and_wait(cal));
  QVERIFY2(cal.last_exit_code() == 0, qPrintable(cal.output()));
  QCOMPARE(cal.figure("robot stopped"), QString("yes"));
  QCOMPARE(cal.figure("stations visited, complete"), QString("15, 15"));
  QVERIFY2(cal.progress->text().startsWith("station 14"), qPrintable(cal.progress->text()));
  const YAML::Node truth = YAML::LoadFile(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_cell.yaml")["cell_calibration"]["truth"];
  const double b_true = truth["psvs"]["b"].as<double>(), au_true = truth["psvs"]["au"].as<double>();
  // docs/calibration.md section 6: b within 0.1 %, au within a few tenths of a px on this cell.
  QVERIFY2(std::abs(fig(cal, "b (mm)") - b_true) < 0.001 * b_true, qPrintable(cal.figure("b (mm)")));
  QVERIFY2(std::abs(fig(cal, "au av (px)") - au_true) < 1.0, qPrintable(cal.figure("au av (px)")));
  QVERIFY2(std::abs(fig(cal, "fTc x y z (mm)", 2) - truth["fTc"][2].as<double>()) < 0.2, qPrintable(cal.figure("fTc x y z (mm)")));
  // The page's figures are the file's (read here by another reader).
  const YAML::Node file = YAML::LoadFile(cal.output_dir().toStdString() + "/cell.yaml");
  QCOMPARE(cal.figure("b (mm)"), QString::number(file["psvs"]["b"].as<double>(), 'f', 4));
  QVERIFY(fig(cal, "RMS residual (px)") < 0.05);
  check_plots(cal, {"stations.png", "residuals.png"});

  // The check follows the calibration just made.
  QCOMPARE(chk.against->path(), cal.output_dir());
  QVERIFY(run_and_wait(chk));
  QVERIFY2(chk.last_exit_code() == 0, qPrintable(chk.output()));
  QCOMPARE(chk.figure("verdict"), QString("no drift"));
  QCOMPARE(chk.figure("robot stopped"), QString("yes"));
  QCOMPARE(chk.verdict->text(), QString("no drift"));
  QCOMPARE(chk.last_arguments().mid(0, 5),
           (QStringList{"check-cell", "--config", QString::fromStdString(cfg), "--against", cal.output_dir()}));

  // Against the nominal values (no folder): the cell as built differs from them, so the check says so.
  chk.against->set_path("");
  QVERIFY(run_and_wait(chk));
  QCOMPARE(chk.last_exit_code(), 1);
  QCOMPARE(chk.figure("verdict"), QString("DRIFT"));
  QVERIFY(chk.verdict->text().startsWith("DRIFT"));
  QCOMPARE(chk.figure("robot stopped"), QString("yes"));
  QTest::qWait(200);  // the layout follows the new texts in the event loop, as the operator sees it
  QVERIFY(w.grab().save(QString::fromStdString((d / "cell_check_window.png").string())));
}

QTEST_MAIN(TestCalibration)
#include "test_calibration.moc"
