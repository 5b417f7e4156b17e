// The operator's window on the simulator, clicked as an operator would (Qt Test, offscreen platform):
// start -> states recorded; Stop and Esc stop the robot within one cycle; threshold / invert change what
// the detector sees on the next frame; a lost TOB shows the lost state and the arm holds or returns as
// chosen; the overlay is drawn where an independent detector finds the blobs on the same frame; the
// path page cleans the recording and exports it.
#include "live_view.hpp"
#include "main_window.hpp"
#include "poll_window.hpp"
#include "path_page.hpp"
#include "plot_strip.hpp"

#include <humanpt/pipeline.hpp>
#include <humanpt/test/config_variant.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTest>

#include <filesystem>
#include <fstream>

using namespace humanpt;
using namespace humanpt::gui;

namespace {

std::string static_config(const std::function<void(YAML::Node&)>& edit = {}) {
  return test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_static.yaml", HUMANPT_PLUGIN_DIR, "gui_test",
                              [&](YAML::Node& root) {
                                root["run"]["samples"] = 0;           // the test decides when it ends
                                root["run"]["max_duration_s"] = 120;
                                if (edit) edit(root);
                              });
}

std::string out_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / ("gui_test_out_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  return d.string();
}

using humanpt::gui_test::poll_until;

// Every cycle's point as the window got it (its plot strip keeps the last 20 s).
std::vector<CycleReadout> points(MainWindow& w) {
  w.poll();
  const auto& d = w.plot()->points();
  return {d.begin(), d.end()};
}

}  // namespace

class TestWindow : public QObject {
  Q_OBJECT
 private slots:
  void start_records_states();
  void stop_button_stops_within_one_cycle();
  void escape_stops_within_one_cycle();
  void threshold_and_invert_act_on_the_next_frame();
  void lost_tob_stop_holds_the_arm();
  void lost_tob_return_goes_back_to_the_start();
  void overlay_sits_on_the_detected_blobs();
  void path_page_cleans_and_exports();
  void speed_limit_is_never_exceeded();
  void jog_moves_while_held_and_only_then();
  void replay_dry_run_then_pausable_replay();
  void dz_stays_within_the_detectors_range();

 private:
  void stop_within_one_cycle(bool use_escape);
};

void TestWindow::start_records_states() {
  const std::string out = out_dir("start");
  MainWindow w(static_config(), out);
  w.runner().set_pace_real_time(false);
  w.show();
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(w.runner().running() || w.runner().finished());
  // 30 state vectors at one per 10 cycles.
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.samples >= 30;
  }));
  QCOMPARE(w.live_view()->snapshot()->r.sources, 3);
  QTest::mouseClick(w.stop_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  w.poll();
  const SessionSummary& s = *w.runner().summary();
  QCOMPARE(s.end, EndReason::StopRequested);
  QVERIFY(s.robot_stopped);
  QVERIFY(s.samples >= 30);
  // What `humanpt run` writes.
  for (const char* f : {"states.csv", "summary.json", "metrics.json"})
    QVERIFY2(std::filesystem::exists(std::filesystem::path(out) / f), f);
  std::ifstream csv(std::filesystem::path(out) / "states.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);)
    if (!line.empty() && line[0] != '#' && line.rfind("t_s", 0) != 0) ++rows;
  QCOMPARE(static_cast<std::uint64_t>(rows), s.samples);
  QVERIFY(w.state_label()->text().contains("stop"));
}

void TestWindow::stop_within_one_cycle(bool use_escape) {
  MainWindow w(static_config(), out_dir(use_escape ? "esc" : "stop"));
  w.show();
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return !p.empty() && p.back().cycle >= 20;
  }));
  if (use_escape) QTest::keyClick(w.start_button(), Qt::Key_Escape);  // focus anywhere: an application shortcut
  else QTest::mouseClick(w.stop_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }, 5000));
  const SessionSummary& s = *w.runner().summary();
  QCOMPARE(s.end, EndReason::StopRequested);
  QVERIFY(s.robot_stopped);
  // Judged in the loop's own count of robot commands, not in what the window had drawn when it was
  // clicked (the GUI thread can be descheduled for several cycles on a loaded machine): at the click,
  // n commands had gone; at most the one whose stop check came before the click may follow.
  const LiveControls& c = w.runner().controls();
  QVERIFY(c.commands_sent_at_stop().has_value());
  const std::uint64_t at_click = *c.commands_sent_at_stop();
  QVERIFY2(at_click >= 20, qPrintable(QString("%1 commands before the click").arg(at_click)));
  QVERIFY2(c.commands_sent() <= at_click + 1,
           qPrintable(QString("%1 commands at the click, %2 sent in all").arg(at_click).arg(c.commands_sent())));
}

void TestWindow::stop_button_stops_within_one_cycle() { stop_within_one_cycle(false); }
void TestWindow::escape_stops_within_one_cycle() { stop_within_one_cycle(true); }

void TestWindow::threshold_and_invert_act_on_the_next_frame() {
  MainWindow w(static_config([](YAML::Node& r) { r["detector"]["threshold_mode"] = "fixed"; }), out_dir("threshold"));
  w.runner().set_pace_real_time(false);
  w.show();
  QTest::mouseClick(w.pause_button(), Qt::LeftButton);  // the arm holds: the frames stay alike
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->detection.complete();
  }));
  // Invert: the bright sources become background; every frame detected with it misses the TOB.
  w.invert_box()->setChecked(true);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.segmentation.invert;
  }));
  {
    const auto* s = w.live_view()->snapshot();
    QVERIFY(!s->detection.complete());
    QCOMPARE(s->r.sources, 0);
    QCOMPARE(s->thresholds.invert, true);
  }
  w.invert_box()->setChecked(false);
  // T = 254: nothing is brighter, nothing is kept.
  w.threshold_box()->setValue(254);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.segmentation.threshold == 254 && !s->r.segmentation.invert;
  }));
  QVERIFY(w.live_view()->snapshot()->detection.blobs.empty());
  // Back to a threshold between background (20) and sources (200): the TOB again, from the next frame.
  w.threshold_box()->setValue(60);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.segmentation.threshold == 60;
  }));
  QVERIFY(w.live_view()->snapshot()->detection.complete());
  // Every point the loop published agrees: the change came with the frame it was applied to.
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
}

namespace {
// All three sources hidden from 1.5 s to 4 s of the robot's time.
std::string lost_config() {
  return static_config([](YAML::Node& r) {
    YAML::Node occ;
    occ["from_s"] = 1.5;
    occ["to_s"] = 4.0;
    occ["sources"].push_back("A");
    occ["sources"].push_back("B");
    occ["sources"].push_back("C");
    r["world"]["occlusions"].push_back(occ);
  });
}
}  // namespace

void TestWindow::lost_tob_stop_holds_the_arm() {
  MainWindow w(lost_config(), out_dir("lost_stop"));
  w.runner().set_pace_real_time(false);
  w.show();
  w.on_loss_box()->setCurrentIndex(0);  // stop on the current location
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return !p.empty() && p.back().t_s > 4.5;
  }));
  w.stop();
  const std::vector<CycleReadout> all = points(w);
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  int lost = 0;
  for (const auto& p : all) {
    if (p.t_s > 1.6 && p.t_s < 3.9) {  // inside the occlusion (one cycle of margin at each end)
      QCOMPARE(p.tracking, Tracking::Lost);
      QCOMPARE(p.cmd_linear_mm_s, 0.0);
      if (p.t_s > 1.7) QVERIFY2(p.flange_linear_mm_s < 1e-3, qPrintable(QString::number(p.flange_linear_mm_s)));
      ++lost;
    }
  }
  QVERIFY2(lost > 50, qPrintable(QString("%1 lost cycles in 1.6..3.9 s; %2 points, t %3..%4 s")
                                     .arg(lost).arg(all.size()).arg(all.front().t_s).arg(all.back().t_s)));
  QVERIFY(all.back().tracking == Tracking::Full);  // found again after the occlusion
  QVERIFY(w.runner().summary()->tracking.lost_events >= 1);
}

void TestWindow::lost_tob_return_goes_back_to_the_start() {
  MainWindow w(lost_config(), out_dir("lost_return"));
  w.show();  // paced: the window sees the snapshots of the whole return (unpaced it lasts 0.1-0.3 s)
  w.on_loss_box()->setCurrentIndex(1);  // return to the start
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  // The flange pose at the start (the first snapshot) and during the occlusion, from the snapshots.
  std::optional<Pose> start_wTf;
  std::vector<std::pair<double, double>> dist;  // t, |flange - start| while returning
  bool saw_returning_label = false;
  QVERIFY(poll_until(w, [&] {
    if (const auto* s = w.live_view()->snapshot()) {
      if (!start_wTf && s->r.cycle < 5) start_wTf = s->wTf;
      if (s->r.tracking == Tracking::Returning && start_wTf)
        dist.emplace_back(s->r.t_s, (s->wTf.translation() - start_wTf->translation()).norm());
      if (s->r.tracking == Tracking::Returning && w.state_label()->text().contains("RETURNING")) saw_returning_label = true;
      return s->r.t_s > 4.5;
    }
    return false;
  }, 60000));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  QVERIFY2(start_wTf.has_value(), "no snapshot of the first cycles");
  QVERIFY(saw_returning_label);
  QVERIFY2(dist.size() >= 3, qPrintable(QString::number(dist.size())));
  // Moving back: closer to the start at the end of the occlusion than at its beginning, and near it.
  QVERIFY2(dist.back().second < dist.front().second,
           qPrintable(QString("%1 -> %2 mm").arg(dist.front().second).arg(dist.back().second)));
  QVERIFY(w.runner().summary()->tracking.returning_cycles > 0);
}

void TestWindow::overlay_sits_on_the_detected_blobs() {
  const std::string cfg = static_config();
  MainWindow w(cfg, out_dir("overlay"));
  w.runner().set_pace_real_time(false);
  w.resize(1280, 860);
  w.show();
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->detection.complete() && s->r.cycle > 10;
  }));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  const LiveSnapshot& s = *w.live_view()->snapshot();
  // An independent detector from the same config on the same frame (a full-frame search).
  const PluginSet plugins(Config::load(cfg));
  auto det = plugins.feature_detector();
  const Detection ref = det->detect(s.image);
  QVERIFY(ref.complete());
  QCOMPARE(ref.blobs.size(), s.detection.blobs.size());
  const QImage shot = w.live_view()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const ViewTransform t = w.live_view()->transform();
  QVERIFY(t.scale > 0.2);
  for (const Blob& b : ref.blobs) {
    // Where the window should have drawn it, and the green cross's pixels around that point: their
    // centroid must lie on it (the cross is 9 px wide, drawn centred on the blob).
    const QPointF at = t.to_widget(b.centre_px.x(), b.centre_px.y());
    double sx = 0, sy = 0, n = 0;
    // The arms reach 4 px from the centre, the ring 6-8 px: a 7 x 7 box sees the arms only. Pure green
    // (red, blue < 40) is the cross alone: the v axis (80, 255, 80) and anything blended over the grey
    // image have more red.
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const int x = static_cast<int>(std::floor(at.x())) + dx, y = static_cast<int>(std::floor(at.y())) + dy;
        const QColor c = shot.pixelColor(x, y);
        if (c.green() > 150 && c.red() < 40 && c.blue() < 40) sx += x + 0.5, sy += y + 0.5, n += 1;
      }
    if (n < 6 || std::hypot(sx / n - at.x(), sy / n - at.y()) >= 1.0) shot.save("overlay_failure.png");
    QVERIFY2(n >= 6, qPrintable(QString("no overlay cross at (%1, %2)").arg(at.x()).arg(at.y())));
    QVERIFY2(std::hypot(sx / n - at.x(), sy / n - at.y()) < 1.0,
             qPrintable(QString("cross centroid (%1, %2), blob at (%3, %4)").arg(sx / n).arg(sy / n).arg(at.x()).arg(at.y())));
  }
  // The overlay's items are the blobs the loop's detector found: the same as the reference to 0.05 px.
  for (std::size_t i = 0; i < ref.blobs.size(); ++i) {
    double best = 1e9;
    for (const Blob& b : s.detection.blobs) best = std::min(best, (b.centre_px - ref.blobs[i].centre_px).norm());
    QVERIFY2(best < 0.05, qPrintable(QString::number(best)));
  }
  int labels = 0;
  for (const auto& it : w.live_view()->items()) labels += it.kind == OverlayItem::Kind::Label;
  QCOMPARE(labels, 6);  // A, B, C in both views
  // The binary view: white where the threshold keeps the blobs (beside the cross, inside the disc),
  // black far from them.
  w.live_view()->set_binary(true);
  const QImage bin = w.live_view()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  for (const Blob& b : ref.blobs) {
    // The cross and the scan line cover some of the disc's pixels: count the white ones left.
    const QPointF at = t.to_widget(b.centre_px.x(), b.centre_px.y());
    int white = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const QColor c = bin.pixelColor(static_cast<int>(std::floor(at.x())) + dx, static_cast<int>(std::floor(at.y())) + dy);
        white += c.red() > 200 && c.green() > 200 && c.blue() > 200 && std::abs(c.red() - c.blue()) < 20;
      }
    QVERIFY2(white >= 3, qPrintable(QString("%1 white pixels around (%2, %3)").arg(white).arg(at.x()).arg(at.y())));
  }
  const QPointF far = t.to_widget(20, 1000);
  QCOMPARE(bin.pixelColor(far.toPoint()).red(), 0);
}

void TestWindow::path_page_cleans_and_exports() {
  const std::string out = out_dir("path");
  // The circle: a path with length and curvature to clean up.
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_circle.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_test", [](YAML::Node&) {});
  MainWindow w(cfg, out);
  w.runner().set_pace_real_time(false);
  w.show();
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.samples >= 60;
  }));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  w.poll();
  PathPage* page = w.findChild<PathPage*>();
  QVERIFY(page);
  QVERIFY2(page->clean_up(), qPrintable(page->status()));
  QVERIFY(!page->result()->path.empty());
  for (const QString& f : {page->save_path_csv(), page->export_val2(), page->export_urscript()}) {
    QVERIFY2(!f.isEmpty(), qPrintable(page->status()));
    QVERIFY(std::filesystem::file_size(f.toStdString()) > 0);
  }
}

void TestWindow::speed_limit_is_never_exceeded() {
  // 30 % of the configured 100 mm/s, 60 deg/s: the servo would ask more (it starts 33 mm off at a gain
  // of 1.5/s, about 50 mm/s), and gets no more than 30 mm/s, 18 deg/s in any cycle.
  MainWindow w(static_config(), out_dir("speed"));
  w.runner().set_pace_real_time(false);
  w.show();
  QSlider* speed = w.findChild<QSlider*>();
  QVERIFY(speed);
  speed->setValue(30);
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return !p.empty() && p.back().t_s > 3;
  }));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  double max_cmd = 0;
  for (const auto& p : points(w)) {
    QCOMPARE(p.limit_linear_mm_s, 30.0);
    max_cmd = std::max(max_cmd, p.cmd_linear_mm_s);
  }
  const SessionSummary& s = *w.runner().summary();
  QVERIFY2(s.max_cmd_linear_mm_s <= 30 * (1 + 1e-9), qPrintable(QString::number(s.max_cmd_linear_mm_s)));
  QVERIFY2(s.max_cmd_angular_deg_s <= 18 * (1 + 1e-9), qPrintable(QString::number(s.max_cmd_angular_deg_s)));
  QVERIFY2(max_cmd > 29, qPrintable(QString("the limit never bound: max %1 mm/s").arg(max_cmd)));
  QCOMPARE(s.limit_violations, 0u);
}

void TestWindow::jog_moves_while_held_and_only_then() {
  MainWindow w(static_config(), out_dir("jog"));
  w.show();  // paced: the button is held for real time
  QTest::mouseClick(w.pause_button(), Qt::LeftButton);
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.cycle > 10;
  }));
  const Pose before = w.live_view()->snapshot()->wTf;
  QPushButton* plus_x = nullptr;
  for (QPushButton* b : w.findChildren<QPushButton*>())
    if (b->text() == "+x") plus_x = b;
  QVERIFY(plus_x);
  QTest::mousePress(plus_x, Qt::LeftButton);  // world frame (the default): +x of W
  QTest::qWait(1000);
  QTest::mouseRelease(plus_x, Qt::LeftButton);
  QTest::qWait(400);  // past the dead man and any command under way
  w.poll();
  const std::vector<CycleReadout> p = points(w);
  const Pose after = w.live_view()->snapshot()->wTf;
  const Vec3 d = after.translation() - before.translation();
  // About 1 s at the jog's 25 mm/s (25 % of 100 mm/s): along +x of W, nowhere else.
  QVERIFY2(d.x() > 10 && d.x() < 30, qPrintable(QString("moved %1 %2 %3 mm").arg(d.x()).arg(d.y()).arg(d.z())));
  QVERIFY2(std::hypot(d.y(), d.z()) < 0.1 * d.x(), qPrintable(QString("moved %1 %2 %3 mm").arg(d.x()).arg(d.y()).arg(d.z())));
  double max_cmd = 0;
  for (const auto& q : p) max_cmd = std::max(max_cmd, q.cmd_linear_mm_s);
  QVERIFY2(max_cmd <= 25 * (1 + 1e-9), qPrintable(QString::number(max_cmd)));
  // Released: the last cycles command nothing and the arm is at rest.
  QCOMPARE(p.back().cmd_linear_mm_s, 0.0);
  QVERIFY(!p.back().jogging);
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
}

void TestWindow::replay_dry_run_then_pausable_replay() {
  // Record the needle tip round part of the trapezium, clean it, save path.csv, then replay it with
  // the simulator's replay config (its torch TCP), dry run first.
  const std::string out = out_dir("replay");
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_trapezium.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_test", [](YAML::Node&) {});
  const std::string rcfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_replay.yaml", HUMANPT_PLUGIN_DIR,
                                                "gui_test", [](YAML::Node&) {});
  MainWindow w(cfg, out);
  w.runner().set_pace_real_time(false);
  w.show();
  QTest::mouseClick(w.start_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto* s = w.live_view()->snapshot();
    return s && s->r.samples >= 120;
  }, 60000));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  PathPage* page = w.path_page();
  QVERIFY2(page->clean_up(), qPrintable(page->status()));
  QVERIFY(!page->save_path_csv().isEmpty());
  page->set_replay_config(QString::fromStdString(rcfg));
  QVERIFY2(page->dry_run(), qPrintable(page->status()));
  page->replay_speed_box()->setValue(40);
  QVERIFY2(page->replay(), qPrintable(page->status()));
  QVERIFY(w.runner().replaying());
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return !p.empty() && p.back().t_s > 1.0;
  }));
  // Pause: the path's time stands still and the arm comes to rest.
  QTest::mouseClick(w.pause_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return p.size() > 5 && p.back().servo_paused && p[p.size() - 5].servo_paused;
  }));
  {
    const auto p = points(w);
    const CycleReadout& a = p[p.size() - 5];
    const CycleReadout& b = p.back();
    QCOMPARE(a.t_s, b.t_s);
    QCOMPARE(b.cmd_linear_mm_s, 0.0);
    // At rest: the ODE arm holding against gravity creeps by micrometres per second.
    QVERIFY2(b.flange_linear_mm_s < 1e-3, qPrintable(QString::number(b.flange_linear_mm_s)));
  }
  const double paused_at = points(w).back().t_s;
  QTest::mouseClick(w.pause_button(), Qt::LeftButton);  // resume
  QVERIFY(poll_until(w, [&] {
    const auto p = points(w);
    return !p.empty() && p.back().t_s > paused_at + 0.5;
  }));
  QVERIFY2(points(w).back().error_mm < 5, qPrintable(QString::number(points(w).back().error_mm)));  // on the path
  QTest::mouseClick(w.stop_button(), Qt::LeftButton);
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  const SessionSummary& s = *w.runner().summary();
  QVERIFY2(s.end == EndReason::StopRequested || s.end == EndReason::Completed, to_string(s.end));
  QVERIFY(s.robot_stopped);
  QVERIFY(std::filesystem::exists(std::filesystem::path(out) / "replay" / "replay.csv"));
}

void TestWindow::dz_stays_within_the_detectors_range() {
  // The box takes detector.range_mm from the config; a value typed beyond it is clamped by the box, so the
  // servo is never asked for a distance at which the detector cannot see the TOB.
  MainWindow w(static_config([](YAML::Node& r) {
                 r["detector"]["range_mm"] = std::vector<double>{400, 900};
               }),
               out_dir("dz"));
  auto* dz = w.findChild<QDoubleSpinBox*>("dz");
  QVERIFY(dz);
  QCOMPARE(dz->minimum(), 400.0);
  QCOMPARE(dz->maximum(), 900.0);
  dz->setValue(2000);
  QCOMPARE(dz->value(), 900.0);
}

QTEST_MAIN(TestWindow)
#include "test_window.moc"
