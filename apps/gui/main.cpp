// humanpt-gui: the operator's window (Qt 6 Widgets) over the core session. `humanpt gui ...` runs it.
// The headless contract for scripts and tests:
//   humanpt gui --config F --out DIR --start --screenshot FILE.png --quit-after SECONDS
// starts the servo, runs, saves a screenshot of the whole window, stops the robot and exits 0 with DIR
// holding what `humanpt run` writes; a run that failed exits with the run's code (docs/operator.md).
#include "live_view.hpp"
#include "main_window.hpp"
#include "path_page.hpp"

#include <humanpt/errors.hpp>

#include <CLI/CLI.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QPixmap>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

struct Options {
  std::string config, out, screenshot, replay_config;
  bool start = false;
  double quit_after_s = 0;
};

// The window as a PNG, written under a temporary name and renamed: complete or absent.
bool save_screenshot(QWidget& w, const std::string& file) {
  const std::string tmp = file + ".tmp.png";
  const QPixmap shot = w.grab();
  if (shot.isNull() || !shot.save(QString::fromStdString(tmp), "PNG")) {
    std::cerr << "humanpt gui: " << file << ": cannot write the screenshot\n";
    std::filesystem::remove(tmp);
    return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::cerr << "humanpt gui: " << file << ": cannot rename the screenshot (" << ec.message() << ")\n";
    std::filesystem::remove(tmp);
    return false;
  }
  std::printf("wrote %s\n", file.c_str());
  return true;
}

int finish(humanpt::gui::MainWindow& w) {
  auto& r = w.runner();
  r.stop();
  r.join();
  w.poll();
  if (!r.error().empty()) {
    std::cerr << "humanpt gui: could not start: " << r.error() << "\n";
    return 2;
  }
  if (!r.summary()) return 0;  // never started
  const humanpt::SessionSummary& s = *r.summary();
  std::printf("%s: %s (%s); %llu cycles, %llu state vectors; robot %s\n", s.experiment.c_str(), humanpt::to_string(s.end),
              s.end_detail.c_str(), static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.samples),
              s.robot_stopped ? "stopped" : "NOT stopped");
  for (const auto& f : {s.csv_path, s.metrics_path, s.summary_path})
    if (!f.empty()) std::printf("  %s\n", f.c_str());
  // The operator's (or the timer's) stop is the normal end of a window's run.
  return s.end == humanpt::EndReason::StopRequested ? 0 : s.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HumanPT operator window: live view, controls on the running loop, recording, path"};
  app.option_defaults()->always_capture_default();  // defaults shown in --help, as humanpt's (docs/cli.md)
  Options o;
  app.add_option("--config", o.config, "YAML config (the same as humanpt run)")->required();
  app.add_option("--out", o.out, "output folder (default: run.out or results/gui_<experiment>)");
  app.add_option("--replay-config", o.replay_config, "config of the replay robot (default: --config)");
  app.add_flag("--start", o.start, "start the servo when the window opens");
  app.add_option("--screenshot", o.screenshot, "with --quit-after: save a PNG of the whole window before quitting");
  app.add_option("--quit-after", o.quit_after_s, "stop the robot and quit after SECONDS (headless self-test; 0: never)")
      ->check(CLI::Range(0.0, 86400.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!o.screenshot.empty() && !(o.quit_after_s > 0)) {
    std::cerr << "humanpt gui: --screenshot needs --quit-after SECONDS\n";
    return 2;
  }
  // A script on a machine without a display: draw off screen rather than fail to open one.
  if (o.quit_after_s > 0 && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") && !std::getenv("QT_QPA_PLATFORM"))
    setenv("QT_QPA_PLATFORM", "offscreen", 1);

  QApplication qapp(argc, argv);
  std::unique_ptr<humanpt::gui::MainWindow> w;
  try {
    w = std::make_unique<humanpt::gui::MainWindow>(o.config, o.out);
  } catch (const humanpt::ConfigError& e) {
    std::cerr << "humanpt gui: config error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "humanpt gui: " << e.what() << "\n";
    return 2;
  }
  w->path_page()->set_replay_config(QString::fromStdString(o.replay_config.empty() ? o.config : o.replay_config));
  w->show();
  if (o.start) QTimer::singleShot(0, w.get(), &humanpt::gui::MainWindow::start);
  int code = 0;
  if (o.quit_after_s > 0) {
    QTimer::singleShot(static_cast<int>(o.quit_after_s * 1000), w.get(), [&] {
      w->poll();
      // The picture should show the loop's latest cycle: wait up to 1 s for a snapshot newer than the
      // one on screen (none comes when the run already ended).
      QElapsedTimer waited;
      waited.start();
      const auto* before = w->live_view()->snapshot();
      while (w->runner().running() && w->live_view()->snapshot() == before && waited.elapsed() < 1000) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
        w->poll();
      }
      QCoreApplication::processEvents();
      const bool shot_ok = o.screenshot.empty() || save_screenshot(*w, o.screenshot);
      code = finish(*w);
      if (!shot_ok && code == 0) code = 3;
      qapp.exit(code);
    });
  }
  const int rc = qapp.exec();
  if (o.quit_after_s > 0) return code;
  finish(*w);
  return rc;
}
