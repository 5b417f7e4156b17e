// The window's tip calibration page on the simulator's pivot scene (Qt Test, offscreen platform): the
// page's live estimate converges to the scene's tip (world.tip_mm) within calibrate-tip's tolerance,
// it is updated while the loop runs, and the tob_tip.yaml it writes reads back equal to the one
// `humanpt calibrate-tip` writes for the same config. Also the path page's file dialogs, driven by
// setting their file name (no modal dialog).
#include "live_view.hpp"
#include "main_window.hpp"
#include "poll_window.hpp"
#include "path_page.hpp"
#include "tip_page.hpp"

#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/process.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTest>

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace humanpt;
using namespace humanpt::gui;

namespace {

std::string out_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / ("gui_tip_test_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

using humanpt::gui_test::poll_until;

// The shipped pivot scene as calibrate-tip's tests run it (30 tilts, P' shown alone first), with the
// build's plugin folder.
std::string pivot_config() {
  return test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_calibrate_tip.yaml", HUMANPT_PLUGIN_DIR, "gui_tip_test",
                              [](YAML::Node&) {});
}

// The dialog's OK as the operator clicks it, for the name and filter set (QFileDialog::accept is
// protected; QDialog's is the public slot the button calls).
void accept(QFileDialog* d) { static_cast<QDialog*>(d)->accept(); }

Vec3 vec3(const YAML::Node& n) { return Vec3(n[0].as<double>(), n[1].as<double>(), n[2].as<double>()); }

}  // namespace

class TestTipPage : public QObject {
  Q_OBJECT
 private slots:
  void pivot_scene_converges_and_matches_the_cli();
  void stop_midway_calibrates_the_poses_taken();
  void closing_the_window_midway_writes_the_calibration();
  void save_as_dialog_writes_the_chosen_kind();
  void replay_config_dialog_fills_the_field();
};

void TestTipPage::pivot_scene_converges_and_matches_the_cli() {
  constexpr int kPoses = 30;  // the config's calibration.poses
  const std::string cfg = pivot_config();
  const std::string out = out_dir("tip");
  MainWindow w(cfg, out);
  w.runner().set_pace_real_time(false);
  w.resize(1280, 860);
  w.show();
  TipPage* page = w.tip_page();
  QVERIFY(page);
  // The page starts from the config's calibration section.
  QCOMPARE(page->poses_box()->value(), kPoses);
  QCOMPARE(page->method_box()->currentIndex(), 0);  // pivot
  QVERIFY(!page->point_known_box()->isChecked());   // no calibration.point_mm: measured from the mark
  QTest::mouseClick(page->start_button(), Qt::LeftButton);
  QVERIFY2(page->calibrating(), qPrintable(page->status()));
  w.poll();
  QVERIFY(!w.start_button()->isEnabled() || w.runner().finished());

  // While the loop runs the page shows estimates with fewer poses than asked for: it is live.
  std::size_t live_estimates = 0, last_poses = 0;
  bool saw_point = false;
  QVERIFY(poll_until(w, [&] {
    if (page->calibrating() && page->progress()) {
      const auto& g = *page->progress();
      if (g.pivot && g.poses < static_cast<std::size_t>(kPoses) && g.poses != last_poses) ++live_estimates;
      last_poses = g.poses;
      saw_point = saw_point || g.point_samples > 0;
    }
    return !page->calibrating();
  }, 240000));
  QVERIFY2(live_estimates >= 3, qPrintable(page->readout()));
  QVERIFY(saw_point);
  // N poses taken (the hook ends the run), or the simulated operator's path ended with the last pause.
  const EndReason end = w.runner().summary()->end;
  QVERIFY2(end == EndReason::ClientStopped || end == EndReason::Completed, to_string(end));
  QVERIFY(w.runner().summary()->robot_stopped);

  const calibration::TipProgress& g = *page->progress();
  QCOMPARE(g.poses, static_cast<std::size_t>(kPoses));
  QVERIFY(g.pivot && g.paper);
  // The scene's truth, independently from the config: world.tip_mm.
  const Vec3 truth = vec3(YAML::LoadFile(cfg)["world"]["tip_mm"]);
  QVERIFY(g.true_gTp_mm);
  QVERIFY(((*g.true_gTp_mm) - truth).norm() < 1e-6);
  const double err = (g.pivot->gTp_mm - truth).norm();
  QVERIFY2(err < 0.5, qPrintable(QString("pivot error %1 mm").arg(err)));  // calibrate-tip's tolerance
  QVERIFY2((g.paper->gTp_mm - truth).norm() < 0.5, qPrintable(page->readout()));
  QVERIFY(page->readout().contains("error against the simulator's tip"));
  QCOMPARE(g.residual_mm.size(), static_cast<std::size_t>(kPoses));

  // What it wrote, and where it said.
  const calibration::TipFiles& f = page->files();
  QCOMPARE(f.yaml, (std::filesystem::path(out) / "calibrate_tip" / "tob_tip.yaml").string());
  QVERIFY2(page->status().contains(QString::fromStdString(f.yaml)), qPrintable(page->status()));
  for (const std::string& file : {f.yaml, f.poses_csv, f.plot, f.error_json})
    QVERIFY2(std::filesystem::exists(file), file.c_str());
  const YAML::Node mine = YAML::LoadFile(f.yaml);
  QVERIFY((vec3(mine["tip"]) - g.pivot->gTp_mm).norm() < 1e-4);  // 4 decimals in the file

  // The window on the tip page, for docs/operator_tip.png.
  w.findChild<QTabWidget*>()->setCurrentWidget(page);
  QCoreApplication::processEvents();
  const std::string shot = (std::filesystem::path(out) / "operator_tip.png").string();
  QVERIFY(w.grab().save(QString::fromStdString(shot), "PNG"));
  std::printf("tip page screenshot: %s\n", shot.c_str());

  // The CLI on the same config: its tob_tip.yaml reads back equal, key by key.
  const std::string cli_out = out_dir("tip_cli");
  const test::Shell r = test::run_shell(std::string(HUMANPT_BIN_DIR "/humanpt") + " calibrate-tip --quiet --config " +
                                        cfg + " --out " + cli_out);
  QVERIFY2(r.code == 0, r.out.c_str());
  const YAML::Node cli = YAML::LoadFile(cli_out + "/tob_tip.yaml");
  QVERIFY(cli.size() == mine.size());
  for (const auto& kv : cli) {
    const std::string key = kv.first.as<std::string>();
    QVERIFY2(mine[key], key.c_str());
    YAML::Emitter a, b;
    a << kv.second;
    b << mine[key];
    QVERIFY2(std::string(a.c_str()) == b.c_str(), (key + ": CLI " + a.c_str() + ", window " + b.c_str()).c_str());
  }
}

void TestTipPage::stop_midway_calibrates_the_poses_taken() {
  const std::string cfg = pivot_config();
  const std::string out = out_dir("tip_stop");
  MainWindow w(cfg, out);
  w.runner().set_pace_real_time(false);
  w.show();
  TipPage* page = w.tip_page();
  QVERIFY(page->start());
  QVERIFY(!page->start());  // one run at a time
  QVERIFY(page->status().contains("under way"));
  QVERIFY(poll_until(w, [&] { return page->progress() && page->progress()->poses >= 6; }, 120000));
  QTest::mouseClick(page->stop_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] { return !page->calibrating(); }, 20000));
  QCOMPARE(w.runner().summary()->end, EndReason::StopRequested);
  QVERIFY(w.runner().summary()->robot_stopped);
  const calibration::TipProgress& g = *page->progress();
  QVERIFY(g.poses >= 6 && g.poses < 30);
  const Vec3 truth = vec3(YAML::LoadFile(cfg)["world"]["tip_mm"]);
  QVERIFY2((g.pivot->gTp_mm - truth).norm() < 0.5, qPrintable(page->readout()));
  YAML::Node y = YAML::LoadFile(page->files().yaml);
  QCOMPARE(y["poses"].as<std::size_t>(), g.poses);
  QCOMPARE(y["method"].as<std::string>(), std::string("pivot_ls"));
  QVERIFY(page->status().contains(QString("%1 of the 30 poses").arg(g.poses)));
  // Save again with the paper's method (P' was measured from the mark): the file follows the choice.
  QVERIFY(page->save_button()->isEnabled());
  page->method_box()->setCurrentIndex(1);
  QTest::mouseClick(page->save_button(), Qt::LeftButton);
  y = YAML::LoadFile(page->files().yaml);
  QCOMPARE(y["method"].as<std::string>(), std::string("paper_eq10_13"));
  QVERIFY((vec3(y["tip"]) - g.paper->gTp_mm).norm() < 1e-4);
}

void TestTipPage::closing_the_window_midway_writes_the_calibration() {
  const std::string cfg = pivot_config();
  const std::string out = out_dir("tip_close");
  MainWindow w(cfg, out);
  w.runner().set_pace_real_time(false);
  w.show();
  TipPage* page = w.tip_page();
  QVERIFY(page->start());
  QVERIFY(poll_until(w, [&] { return page->progress() && page->progress()->poses >= 4; }, 120000));
  QVERIFY(w.close());  // the operator closes the window mid-run
  QVERIFY(!page->calibrating());
  QVERIFY(w.runner().summary() && w.runner().summary()->robot_stopped);
  const std::size_t poses = page->progress()->poses;
  QVERIFY(poses >= 4 && poses < 30);
  QVERIFY2(std::filesystem::exists(page->files().yaml), qPrintable(page->status()));
  YAML::Node y = YAML::LoadFile(page->files().yaml);
  QCOMPARE(y["poses"].as<std::size_t>(), poses);
  const Vec3 truth = vec3(YAML::LoadFile(cfg)["world"]["tip_mm"]);
  QVERIFY2((vec3(y["tip"]) - truth).norm() < 0.5, qPrintable(page->readout()));
}

namespace {
// A short recording of the circle, cleaned: the path page's input.
bool record_circle(MainWindow& w) {
  w.runner().set_pace_real_time(false);
  w.start();
  if (!poll_until(w, [&] {
        const auto* s = w.live_view()->snapshot();
        return s && s->r.samples >= 60;
      }, 60000))
    return false;
  w.stop();
  return poll_until(w, [&] { return w.runner().finished(); }, 20000);
}
}  // namespace

void TestTipPage::save_as_dialog_writes_the_chosen_kind() {
  const std::string out = out_dir("save_as");
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_circle.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_tip_test", [](YAML::Node&) {});
  MainWindow w(cfg, out);
  w.show();
  QVERIFY(record_circle(w));
  w.poll();
  PathPage* page = w.path_page();
  const std::filesystem::path elsewhere = out_dir("save_as_elsewhere");

  // Before a clean-up the dialog offers the recording; a copy of states.csv and its sidecar.
  page->open_save_dialog();
  QFileDialog* d = page->file_dialog();
  QVERIFY(d);
  d->selectNameFilter("recording, states.csv (*.csv)");
  d->selectFile(QString::fromStdString((elsewhere / "teach.csv").string()));
  accept(d);
  QVERIFY2(std::filesystem::exists(elsewhere / "teach.csv"), qPrintable(page->status()));
  QCOMPARE(test::read_text(elsewhere / "teach.csv"), test::read_text(std::filesystem::path(out) / "states.csv"));
  QVERIFY(std::filesystem::exists(elsewhere / "teach.csv-metadata.json"));

  // The path kinds need the clean-up first: said, nothing written.
  page->open_save_dialog();
  page->file_dialog()->selectNameFilter("cleaned path (*.csv)");
  page->file_dialog()->selectFile(QString::fromStdString((elsewhere / "early.csv").string()));
  accept(page->file_dialog());
  QVERIFY(!std::filesystem::exists(elsewhere / "early.csv"));
  QVERIFY2(page->status().contains("clean up the recording first"), qPrintable(page->status()));

  QVERIFY2(page->clean_up(), qPrintable(page->status()));
  // The cleaned path: the same bytes as Save path.csv writes, its segments next to it, and the replay
  // now uses it.
  page->open_save_dialog();
  page->file_dialog()->selectNameFilter("cleaned path (*.csv)");
  page->file_dialog()->selectFile(QString::fromStdString((elsewhere / "seam.csv").string()));
  accept(page->file_dialog());
  QVERIFY2(std::filesystem::exists(elsewhere / "seam.csv"), qPrintable(page->status()));
  QVERIFY(std::filesystem::exists(elsewhere / "seam_segments.json"));
  QCOMPARE(page->path_csv(), QString::fromStdString((elsewhere / "seam.csv").string()));
  const QString fixed = page->save_path_csv();
  QVERIFY(!fixed.isEmpty());
  QCOMPARE(test::read_text(elsewhere / "seam.csv"), test::read_text(fixed.toStdString()));
  QCOMPARE(test::read_text(elsewhere / "seam_segments.json"), test::read_text(std::filesystem::path(out) / "segments.json"));

  // The programs, the suffix added from the filter when the name has none.
  page->open_save_dialog();
  page->file_dialog()->selectNameFilter("VAL II program (*.PG)");
  page->file_dialog()->selectFile(QString::fromStdString((elsewhere / "WELD").string()));
  accept(page->file_dialog());
  QVERIFY2(std::filesystem::exists(elsewhere / "WELD.PG"), qPrintable(page->status()));
  QCOMPARE(test::read_text(elsewhere / "WELD.PG"), test::read_text(page->export_val2().toStdString()));
  page->open_save_dialog();
  page->file_dialog()->selectNameFilter("URScript program (*.script)");
  page->file_dialog()->selectFile(QString::fromStdString((elsewhere / "weld.script").string()));
  accept(page->file_dialog());
  QCOMPARE(test::read_text(elsewhere / "weld.script"), test::read_text(page->export_urscript().toStdString()));

  // A folder that does not exist: the page says so and claims nothing.
  QVERIFY(page->save_as(QString::fromStdString((elsewhere / "no" / "such" / "x.csv").string()), PathPage::SaveAs::CleanedPath)
              .isEmpty());
  QVERIFY2(page->status().contains("not written"), qPrintable(page->status()));
}

void TestTipPage::replay_config_dialog_fills_the_field() {
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_static.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_tip_test", [](YAML::Node&) {});
  MainWindow w(cfg, out_dir("open_cfg"));
  w.show();
  PathPage* page = w.path_page();
  page->set_replay_config("typed/by/a/script.yaml");  // the text field stays for scripts
  QCOMPARE(page->replay_config(), QString("typed/by/a/script.yaml"));
  page->open_replay_config_dialog();
  QFileDialog* d = page->file_dialog();
  QVERIFY(d);
  QCOMPARE(d->fileMode(), QFileDialog::ExistingFile);
  const QString replay = HUMANPT_SOURCE_DIR "/configs/sim_replay.yaml";
  d->selectFile(replay);
  accept(d);
  QCOMPARE(QFileInfo(page->replay_config()).canonicalFilePath(), QFileInfo(replay).canonicalFilePath());
  QTRY_VERIFY(!page->file_dialog());  // closed (and deleted): nothing left open
}

QTEST_MAIN(TestTipPage)
#include "test_tip_page.moc"
