// The window's process: no Qt 5 library gets in (the plugins are dlopen'ed into it), and the headless
// contract through the real binaries:
//   humanpt gui --config F --out DIR --start --screenshot FILE.png --quit-after SECONDS
#include "session_runner.hpp"

#include <humanpt/pipeline.hpp>
#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/process.hpp>

#include <QApplication>
#include <QImage>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace humanpt;

namespace {

std::string maps() {
  std::ifstream in("/proc/self/maps");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// Every component of every shipped simulator config, created in this process next to Qt 6 Widgets:
// the process maps must hold Qt 6 (so the scan sees Qt at all) and no Qt 5 library.
TEST(GuiProcess, NoQt5AfterLoadingThePlugins) {
  int argc = 1;
  char name[] = "test_gui_process";
  char* argv[] = {name, nullptr};
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  std::vector<Owned<ImageSource>> sources;
  std::vector<Owned<FeatureDetector>> detectors;
  std::vector<Owned<PoseEstimator>> estimators;
  std::vector<Owned<RobotInterface>> robots;
  for (const char* c : {"sim_static.yaml", "sim_circle.yaml", "sim_trapezium.yaml"}) {
    const PluginSet p(Config::load(test::config_variant(std::string(HUMANPT_SOURCE_DIR "/configs/") + c,
                                                        HUMANPT_PLUGIN_DIR, "gui_proc", [](YAML::Node&) {})));
    sources.push_back(p.image_source());
    detectors.push_back(p.feature_detector());
    estimators.push_back(p.pose_estimator());
    robots.push_back(p.robot());
  }
  // The robot plugins the window can name besides the simulator (loaded, not connected).
  const PluginLoader loader({HUMANPT_PLUGIN_DIR});
  for (const char* plugin : {"puma_alter", "remote_robot", "psvs_camera"}) loader.load(plugin);
  const std::string m = maps();
  EXPECT_NE(m.find("libQt6Widgets"), std::string::npos) << "the scan does not see the Qt 6 libraries";
  EXPECT_NE(m.find("humanpt_tob_detector.so"), std::string::npos);
  EXPECT_NE(m.find("humanpt_sim_world.so"), std::string::npos);
  EXPECT_EQ(m.find("libQt5"), std::string::npos) << "a Qt 5 library is mapped into the window's process";
}

// The contract through `humanpt gui` (which runs humanpt-gui).
TEST(GuiProcess, HeadlessContract) {
  const auto dir = std::filesystem::temp_directory_path() / ("gui_headless_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string cfg = test::config_variant(HUMANPT_SOURCE_DIR "/configs/sim_static.yaml", HUMANPT_PLUGIN_DIR,
                                               "gui_proc", [](YAML::Node& r) { r["run"]["samples"] = 0; });
  const auto out = dir / "out", shot = dir / "window.png";
  const test::Shell r = test::run_shell("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " HUMANPT_BIN_DIR
                                        "/humanpt gui --config " + cfg + " --out " + out.string() +
                                        " --start --screenshot " + shot.string() + " --quit-after 3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + shot.string()), std::string::npos) << r.out;
  for (const char* f : {"states.csv", "summary.json", "metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f << "\n" << r.out;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["end_reason"], "stop_requested");
  EXPECT_EQ(j["robot_stopped"], true);
  // 3 s at the robot's real pace (28 ms cycles): about 107 cycles, 10 state vectors.
  EXPECT_GT(j["cycles"].get<int>(), 60);
  EXPECT_LT(j["cycles"].get<int>(), 140);
  EXPECT_GE(j["samples"].get<int>(), 6);
  const QImage png(QString::fromStdString(shot.string()));
  ASSERT_FALSE(png.isNull());
  EXPECT_GE(png.width(), 1000);
  EXPECT_FALSE(std::filesystem::exists(shot.string() + ".tmp.png"));
}

TEST(GuiProcess, BadConfigIsAnErrorNamingTheFile) {
  const test::Shell r = test::run_shell("env QT_QPA_PLATFORM=offscreen " HUMANPT_BIN_DIR
                                        "/humanpt gui --config /nonexistent/cell.yaml --quit-after 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/cell.yaml"), std::string::npos) << r.out;
  const test::Shell s = test::run_shell(HUMANPT_BIN_DIR "/humanpt gui --config x.yaml --screenshot a.png");
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_NE(s.out.find("--quit-after"), std::string::npos) << s.out;
}
