// The robot link readout of the operator's window (issue 14, item 3), on the three robots a config can
// name: the simulator (no link), the PUMA through ALTER with its emulator on a pty, and the robot server
// over ZeroMQ. The counters move with the cycles as frames flow, agree with the emulator's own counters
// (its --stats-file), and a dropped line or server shows DOWN with the reason once the run has ended.
#include "link_readout.hpp"
#include "live_view.hpp"
#include "main_window.hpp"
#include "poll_window.hpp"

#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/process.hpp>

#include <QTest>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

using namespace humanpt;
using namespace humanpt::gui;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("gui_link_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string variant(const char* base, const std::function<void(YAML::Node&)>& edit) {
  return test::config_variant(std::string(HUMANPT_SOURCE_DIR "/configs/") + base, HUMANPT_PLUGIN_DIR, "gui_link",
                              [&](YAML::Node& root) {
                                root["run"]["samples"] = 0;  // the test decides when it ends
                                root["run"]["max_duration_s"] = 120;
                                edit(root);
                              });
}

// sim_static with the PUMA behind ALTER: the emulator on a pty, as fast as the host answers.
std::string alter_config(const fs::path& stats, const std::vector<std::string>& faults) {
  return variant("sim_static.yaml", [&](YAML::Node& c) {
    c["plugins"]["robot"] = "puma_alter:puma762_alter";
    YAML::Node a = c["robot"]["alter"];
    a["emulator"] = true;
    a["emulator_path"] = HUMANPT_BIN_DIR "/alter_emulator";
    a["report_timeout_ms"] = 200;
    a["emulator_args"].push_back("--time-scale");
    a["emulator_args"].push_back("0");
    a["emulator_args"].push_back("--stats-file");
    a["emulator_args"].push_back(stats.string());
    for (const auto& f : faults) a["emulator_args"].push_back(f);
  });
}

using humanpt::gui_test::poll_until;

// The next snapshot the window shows with a link state, at least `after_cycle`.
const LiveSnapshot* link_snapshot(MainWindow& w, std::uint64_t after_cycle) {
  const LiveSnapshot* s = nullptr;
  poll_until(w, [&] {
    s = w.live_view()->snapshot();
    return s && s->link && s->r.cycle >= after_cycle;
  });
  return s && s->link && s->r.cycle >= after_cycle ? s : nullptr;
}

// The link's counters at two snapshots: the first after cycle 20, the second 60 cycles later.
struct LinkSpan {
  RobotLinkState a, b;
  double cycles = 0;  ///< cycles between the two snapshots
};
std::optional<LinkSpan> link_span(MainWindow& w) {
  const LiveSnapshot* first = link_snapshot(w, 20);
  if (!first) return std::nullopt;
  LinkSpan span;
  span.a = *first->link;
  const std::uint64_t from = first->r.cycle;
  const LiveSnapshot* second = link_snapshot(w, from + 60);
  if (!second) return std::nullopt;
  span.b = *second->link;
  span.cycles = static_cast<double>(second->r.cycle - from);
  return span;
}

std::map<std::string, double> read_stats(const fs::path& file) {
  std::map<std::string, double> m;
  std::ifstream in(file);
  std::string k;
  double v;
  while (in >> k >> v) m[k] = v;
  return m;
}

nlohmann::json summary_json(const std::string& out) {
  std::ifstream in(fs::path(out) / "summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

class TestLink : public QObject {
  Q_OBJECT
 private slots:
  void simulator_has_no_link();
  void alter_counters_move_with_the_cycles();
  void alter_bad_checksums_are_counted_as_the_emulator_injects_them();
  void alter_closed_line_shows_down();
  void robot_server_counters_and_a_dead_server();
  void replay_through_alter_shows_the_link_live();
};

void TestLink::simulator_has_no_link() {
  const fs::path out = temp_dir("sim");
  MainWindow w(variant("sim_static.yaml", [](YAML::Node&) {}), out.string());
  w.runner().set_pace_real_time(false);
  QVERIFY(w.link_readout()->text().contains("not started"));
  w.start();
  QVERIFY(poll_until(w, [&] { return w.live_view()->snapshot() && w.live_view()->snapshot()->r.cycle >= 20; }));
  QVERIFY(!w.live_view()->snapshot()->link);
  QVERIFY(!w.link_readout()->shown());
  QVERIFY2(w.link_readout()->text().contains("none (in-process robot)"), qPrintable(w.link_readout()->text()));
  w.stop();
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  w.poll();
  QVERIFY(!w.runner().summary()->link);
  QVERIFY(!summary_json(out.string()).contains("robot_link"));
}

void TestLink::alter_counters_move_with_the_cycles() {
  const fs::path dir = temp_dir("alter");
  const fs::path stats = dir / "emulator_stats.txt";
  const std::string out = (dir / "out").string();
  std::optional<RobotLinkState> end;
  {
    MainWindow w(alter_config(stats, {}), out);
    w.runner().set_pace_real_time(false);
    w.start();
    const std::optional<LinkSpan> span = link_span(w);
    QVERIFY(span);
    const RobotLinkState &ka = span->a, &kb = span->b;
    QCOMPARE(kb.kind, LinkKind::Serial);
    QVERIFY2(QString::fromStdString(kb.endpoint).startsWith("/dev/pts/"), kb.endpoint.c_str());
    QVERIFY(kb.connected);
    // One report in and one correction out per cycle (the snapshot is taken after the cycle's command).
    const double dcycles = span->cycles;
    QVERIFY2(std::abs(static_cast<double>(kb.received - ka.received) - dcycles) <= 2,
             qPrintable(QString("reports +%1 over %2 cycles").arg(kb.received - ka.received).arg(dcycles)));
    QVERIFY2(std::abs(static_cast<double>(kb.sent - ka.sent) - dcycles) <= 2,
             qPrintable(QString("frames sent +%1 over %2 cycles").arg(kb.sent - ka.sent).arg(dcycles)));
    QCOMPARE(kb.bad_checksum + kb.resyncs + kb.missed + kb.late, std::uint64_t{0});  // a clean line
    QVERIFY(std::isfinite(kb.last_report_age_s) && kb.last_report_age_s >= 0 && kb.last_report_age_s < 1.0);
    QVERIFY(std::isnan(kb.round_trip_s));
    // What the operator reads.
    w.poll();
    const QString text = w.link_readout()->text();
    QVERIFY2(text.contains("UP") && text.contains("/dev/pts/") && text.contains("bad checksum 0"), qPrintable(text));
    w.stop();
    QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
    w.poll();
    const SessionSummary& s = *w.runner().summary();
    QVERIFY(s.robot_stopped);
    QVERIFY(s.link && s.link->received >= kb.received && s.link->sent > kb.sent);  // stop() answered once more
    QVERIFY(w.link_readout()->text().contains("run ended"));
    const nlohmann::json j = summary_json(out);
    QVERIFY(j.contains("robot_link"));
    QCOMPARE(j["robot_link"]["kind"].get<std::string>(), std::string("serial"));
    QCOMPARE(j["robot_link"]["received"].get<std::uint64_t>(), s.link->received);
    end = s.link;
  }  // the window goes: the robot closes the line, the emulator exits and writes its counters
  QVERIFY(QTest::qWaitFor([&] { return fs::exists(stats); }, 10000));
  const auto em = read_stats(stats);
  // The emulator's own count: every report it sent reached us (a clean line), give or take the ones in
  // flight when the counters were read (two, and one more per late answer); every correction it applied is one we sent.
  QVERIFY(em.count("cycles") && em.count("answers") && em.count("places"));
  const double reports = em.at("cycles") + em.at("places");  // a Place restarts the cycle with a fresh report
  std::printf("ALTER link: emulator reports %.0f answers %.0f late %.0f places %.0f; host reports %llu frames sent %llu\n",
              reports, em.at("answers"), em.at("late_answers"), em.at("places"),
              static_cast<unsigned long long>(end->received), static_cast<unsigned long long>(end->sent));
  // Each late answer is a cycle the host fell behind by, so that many more can be in flight at the close.
  QVERIFY(std::abs(static_cast<double>(end->received) - reports) <= 2 + em.at("late_answers"));
  QVERIFY(static_cast<double>(end->sent) >= em.at("answers") + em.at("places"));
}

void TestLink::alter_bad_checksums_are_counted_as_the_emulator_injects_them() {
  const fs::path dir = temp_dir("alter_bad");
  const fs::path stats = dir / "emulator_stats.txt";
  std::optional<RobotLinkState> end;
  {
    MainWindow w(alter_config(stats, {"--bad-checksum-every", "25"}), (dir / "out").string());
    w.runner().set_pace_real_time(false);
    w.start();
    const LiveSnapshot* a = link_snapshot(w, 20);
    QVERIFY(a);
    const std::uint64_t bad_a = a->link->bad_checksum;
    const LiveSnapshot* b = link_snapshot(w, a->r.cycle + 200);
    QVERIFY(b);
    QVERIFY2(b->link->bad_checksum > bad_a, "the bad checksum counter did not move");
    w.poll();
    QVERIFY(w.link_readout()->text().contains(QString("bad checksum %1").arg(w.link_readout()->shown()->bad_checksum)));
    w.stop();
    QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
    end = w.runner().summary()->link;
  }
  QVERIFY(end);
  QVERIFY(QTest::qWaitFor([&] { return fs::exists(stats); }, 10000));
  const auto em = read_stats(stats);
  // The emulator spoils every 25th report it sends (cycles + places of them); each one is a frame our
  // reader dropped for its checksum, and every other report was received, give or take the ones in flight
  // at the close (two, and one more per late answer, as above).
  const double sent_reports = em.at("cycles") + em.at("places");
  const double expected_bad = std::floor(sent_reports / 25);
  std::printf("ALTER link with --bad-checksum-every 25: emulator reports %.0f, host bad checksum %llu (expected %.0f), "
              "reports %llu, frames sent %llu, emulator answers %.0f\n",
              sent_reports, static_cast<unsigned long long>(end->bad_checksum), expected_bad,
              static_cast<unsigned long long>(end->received), static_cast<unsigned long long>(end->sent), em.at("answers"));
  QVERIFY(std::abs(static_cast<double>(end->bad_checksum) - expected_bad) <= 1);
  QVERIFY(std::abs(static_cast<double>(end->received + end->bad_checksum) - sent_reports) <= 2 + em.at("late_answers"));
  QVERIFY(static_cast<double>(end->sent) >= em.at("answers"));
}

void TestLink::alter_closed_line_shows_down() {
  const fs::path dir = temp_dir("alter_closed");
  const std::string out = (dir / "out").string();
  MainWindow w(alter_config(dir / "stats.txt", {"--close-at-cycle", "80"}), out);
  w.runner().set_pace_real_time(false);
  w.start();
  QVERIFY(link_snapshot(w, 10));
  QVERIFY(w.link_readout()->shown()->connected);
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  w.poll();
  const SessionSummary& s = *w.runner().summary();
  QCOMPARE(s.end, EndReason::RobotFault);
  QVERIFY(s.link && !s.link->connected);
  QVERIFY2(s.link->last_error.find("closed") != std::string::npos, s.link->last_error.c_str());
  const QString text = w.link_readout()->text();
  QVERIFY2(text.contains("DOWN") && text.contains("run ended") && text.contains("closed"), qPrintable(text));
  QCOMPARE(summary_json(out)["robot_link"]["connected"].get<bool>(), false);
  w.resize(1280, 1000);
  QTest::qWait(50);
  QVERIFY(w.grab().save(QString::fromStdString((dir / "alter_down.png").string())));
  std::printf("screenshot: %s\n", (dir / "alter_down.png").c_str());
}

void TestLink::robot_server_counters_and_a_dead_server() {
  const fs::path dir = temp_dir("remote");
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(21000 + getpid() % 20000);
  const fs::path server_cfg = dir / "server.yaml";
  std::ofstream(server_cfg) << "plugins:\n  search_path: [" << HUMANPT_PLUGIN_DIR << "]\n  robot: sim_robot:puma762\n"
                            << "robot:\n  period_s: 0.028\n  base: [0, 0, 300, 0, 0, 0]\n"
                            << "server:\n  bind: " << endpoint << "\n";
  test::Process server({HUMANPT_BIN_DIR "/humanpt", "robot-server", "--config", server_cfg.string()}, dir, "server");
  const std::string out = (dir / "out").string();
  MainWindow w(variant("sim_static.yaml",
                       [&](YAML::Node& c) {
                         c["plugins"]["robot"] = "remote_robot:remote";
                         c["remote"]["endpoint"] = endpoint;
                         c["remote"]["timeout_ms"] = 500;
                         c["remote"]["slow_timeout_ms"] = 10000;  // the server loads its plugin first
                       }),
               out);
  w.runner().set_pace_real_time(false);
  w.start();
  const std::optional<LinkSpan> span = link_span(w);
  QVERIFY(span);
  const RobotLinkState &ka = span->a, &kb = span->b;
  const double dcycles = span->cycles;
  QCOMPARE(kb.kind, LinkKind::Network);
  QCOMPARE(kb.endpoint, endpoint);
  QVERIFY(kb.connected);
  // A read and a command per cycle, each answered.
  QVERIFY2(std::abs(static_cast<double>(kb.sent - ka.sent) - 2 * dcycles) <= 2,
           qPrintable(QString("requests +%1 over %2 cycles").arg(kb.sent - ka.sent).arg(dcycles)));
  QCOMPARE(kb.received - ka.received, kb.sent - ka.sent);
  QCOMPARE(kb.timeouts + kb.bad_replies + kb.stale_replies + kb.reconnects, std::uint64_t{0});
  QVERIFY(std::isfinite(kb.round_trip_s) && kb.round_trip_s > 0 && kb.round_trip_s < 0.5);
  w.poll();
  QVERIFY2(w.link_readout()->text().contains("UP") && w.link_readout()->text().contains("round trip"),
           qPrintable(w.link_readout()->text()));
  std::printf("robot server link: %llu requests over %.0f cycles, round trip %.3f ms\n",
              static_cast<unsigned long long>(kb.sent - ka.sent), dcycles, 1e3 * kb.round_trip_s);
  w.resize(1280, 1150);  // tall enough for every readout and the link (docs/operator_link.png)
  QTest::qWait(50);
  w.poll();
  QVERIFY(w.grab().save(QString::fromStdString((dir / "remote_up.png").string())));
  std::printf("screenshot: %s\n", (dir / "remote_up.png").c_str());

  server.signal(SIGKILL);  // the server dies: the next call gets no reply within timeout_ms
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }));
  w.poll();
  const SessionSummary& s = *w.runner().summary();
  QCOMPARE(s.end, EndReason::RobotFault);
  QVERIFY(s.link && !s.link->connected);
  QVERIFY(s.link->timeouts >= 1 && s.link->reconnects >= 1);
  QVERIFY2(s.link->last_error.find("no reply") != std::string::npos, s.link->last_error.c_str());
  const QString text = w.link_readout()->text();
  QVERIFY2(text.contains("DOWN") && text.contains("no reply"), qPrintable(text));
  const nlohmann::json j = summary_json(out);
  QCOMPARE(j["robot_link"]["kind"].get<std::string>(), std::string("network"));
  QVERIFY(j["robot_link"]["timeouts"].get<int>() >= 1);
}

// A replay (the recorded trapezium's tip, configs/alter_replay.yaml: the PUMA behind ALTER on the
// emulator): the link readout follows the line while the arm moves, as in a teach run, and the replay's
// own readout stays the replay's (path time, tip to path).
void TestLink::replay_through_alter_shows_the_link_live() {
  const fs::path dir = temp_dir("replay");
  const auto rec = test::run_shell(HUMANPT_BIN_DIR "/humanpt run --quiet --config " HUMANPT_SOURCE_DIR
                                   "/configs/sim_trapezium.yaml --out " + (dir / "rec").string());
  QVERIFY2(rec.code == 0, rec.out.c_str());
  const std::string replay_cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/alter_replay.yaml", HUMANPT_PLUGIN_DIR,
                                                      "gui_link_replay", [](YAML::Node& c) {
                                                        c["robot"]["alter"]["emulator_path"] = HUMANPT_BIN_DIR "/alter_emulator";
                                                      });
  MainWindow w(variant("sim_static.yaml", [](YAML::Node&) {}), (dir / "out").string());
  w.runner().set_pace_real_time(false);
  w.runner().start_replay(replay_cfg, (dir / "rec" / "states.csv").string(), 40);
  QVERIFY(w.runner().replaying());
  std::optional<RobotLinkState> a, b;
  QVERIFY(poll_until(w, [&] {
    a = w.link_readout()->shown();
    return a && a->received >= 20;
  }));
  QVERIFY(poll_until(w, [&] {
    b = w.link_readout()->shown();
    return b && b->received >= a->received + 60;
  }));
  QVERIFY(!w.runner().finished());  // shown while the replay runs, not from its summary
  QCOMPARE(b->kind, LinkKind::Serial);
  QVERIFY2(QString::fromStdString(b->endpoint).startsWith("/dev/pts/"), b->endpoint.c_str());
  QVERIFY(b->connected);
  // One report in and one correction out per cycle.
  QVERIFY2(std::abs(static_cast<double>(b->sent - a->sent) - static_cast<double>(b->received - a->received)) <= 2,
           qPrintable(QString("sent +%1, received +%2").arg(b->sent - a->sent).arg(b->received - a->received)));
  QCOMPARE(b->bad_checksum, 0u);
  QVERIFY2(w.link_readout()->text().contains("/dev/pts/"), qPrintable(w.link_readout()->text()));
  QVERIFY2(w.readout_label()->text().contains("path time"), qPrintable(w.readout_label()->text()));  // the replay's readout
  QVERIFY(poll_until(w, [&] { return w.runner().finished(); }, 120000));
  w.poll();
  const SessionSummary& s = *w.runner().summary();
  QCOMPARE(s.end, EndReason::Completed);
  QVERIFY(s.robot_stopped);
  QVERIFY(s.link);
  QVERIFY(s.link->received >= b->received);
}

QTEST_MAIN(TestLink)
#include "test_link.moc"
