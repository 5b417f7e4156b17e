// One logger for the host and the plugins: --log-level filters stderr, --log-file gets the same
// messages with UTC timestamps and levels, results stay on stdout whatever the level, and the progress
// line has no carriage returns when stderr is not a terminal.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {
const std::string kBin = HUMANPT_BIN_DIR;
const std::string kSrc = HUMANPT_SOURCE_DIR;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_logging_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Logging, TheLogFileHasTimestampsAndLevelsAndResultsStayOnStdout) {
  const fs::path dir = fresh("file");
  const fs::path log = dir / "humanpt.log";
  const Ended e = run_process({kBin + "/humanpt", "--log-file", log.string(), "detect", "--config",
                               kSrc + "/configs/psvs_example.yaml", "--json", (dir / "missing.png").string()},
                              dir, 60, "detect");
  EXPECT_EQ(e.exit_code, 1) << e.err;
  EXPECT_NE(e.err.find("missing.png: cannot read image"), std::string::npos) << e.err;  // stderr, as before
  EXPECT_NE(e.out.find("\"error\""), std::string::npos) << e.out;                     // the JSON result
  const std::string text = read_text(log);
  const std::regex line(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z error humanpt detect: .*missing\.png: cannot read image)");
  EXPECT_TRUE(std::regex_search(text, line)) << text;
}

TEST(Logging, LevelOffSilencesDiagnosticsButNotResults) {
  const fs::path dir = fresh("off");
  const Ended e = run_process({kBin + "/humanpt", "detect", "--config", kSrc + "/configs/psvs_example.yaml", "--json",
                               (dir / "missing.png").string(), "--log-level", "off"},  // after the command: fallthrough
                              dir, 60, "detect");
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_EQ(e.err, "") << e.err;
  EXPECT_NE(e.out.find("missing.png"), std::string::npos) << e.out;
}

// A plugin's message (the video source says what it opened) goes through the same logger.
TEST(Logging, APluginsMessageObeysTheHostsLevel) {
  const fs::path dir = fresh("plugin");
  const Ended render = run_process({kBin + "/psvs_render", "--config", kSrc + "/configs/psvs_example.yaml", "--out",
                                    (dir / "png").string(), "--count", "1", "--seed", "77", "--conditions", "nominal"},
                                   dir, 60, "render");
  ASSERT_EQ(render.exit_code, 0) << render.err;
  // A two-frame video of the rendered image.
  {
    cv::VideoWriter w((dir / "tob.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(1280, 1024),
                      false);
    if (!w.isOpened()) GTEST_SKIP() << "OpenCV cannot write an MJPG .avi here";
    const cv::Mat frame = cv::imread((dir / "png" / "nominal_000.png").string(), cv::IMREAD_GRAYSCALE);
    w.write(frame);
    w.write(frame);
  }
  std::string cfg = read_text(kSrc + "/configs/psvs_example.yaml");
  cfg.replace(cfg.find("psvs_camera:files"), 17, "psvs_camera:video");
  cfg += "\nimage_source:\n  video: " + (dir / "tob.avi").string() + "\n";
  std::ofstream(dir / "video.yaml") << cfg;
  const Ended info = run_process({kBin + "/humanpt", "detect", "--config", (dir / "video.yaml").string()}, dir, 60, "info");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.err.find("video "), std::string::npos) << info.err;
  EXPECT_NE(info.err.find(" fps"), std::string::npos) << info.err;
  const Ended warn = run_process({kBin + "/humanpt", "--log-level", "warn", "detect", "--config",
                                  (dir / "video.yaml").string()}, dir, 60, "warn");
  ASSERT_EQ(warn.exit_code, 0) << warn.err;
  EXPECT_EQ(warn.err.find(" fps"), std::string::npos) << warn.err;
  EXPECT_EQ(warn.out, info.out) << "the results do not depend on the level";
}

TEST(Logging, ABadLevelOrFileIsAUsageError) {
  const fs::path dir = fresh("bad");
  const Ended level = run_process({kBin + "/humanpt", "--log-level", "loud", "keygen", "--out", dir.string()}, dir, 30, "l");
  EXPECT_EQ(level.exit_code, 2);
  EXPECT_NE(level.err.find("--log-level: expected trace, debug, info, warn, error or off, got 'loud'"), std::string::npos)
      << level.err;
  // Under a regular file: no folder can be made there (a missing folder is created, as for --out).
  std::ofstream(dir / "plain") << "x";
  const std::string bad = (dir / "plain" / "x.log").string();
  const Ended file = run_process({kBin + "/humanpt", "--log-file", bad, "keygen", "--out", dir.string()}, dir, 30, "f");
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_NE(file.err.find("--log-file " + bad + ": cannot open"), std::string::npos) << file.err;
  EXPECT_FALSE(fs::exists(dir / "humanpt.key")) << "nothing ran";
}

TEST(Logging, ProgressIntoAFileIsWholeLines) {
  const fs::path dir = fresh("progress");
  const Ended e = run_process({kBin + "/humanpt", "run", "--config", kSrc + "/configs/sim_static.yaml", "--out",
                               (dir / "out").string()},
                              dir, 300, "run");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(e.err.find('\r'), std::string::npos);
  const std::regex progress(R"((^|\n)  t = +[0-9.]+ s  cycle +[0-9]+  samples)");
  EXPECT_TRUE(std::regex_search(e.err, progress)) << e.err;
}
