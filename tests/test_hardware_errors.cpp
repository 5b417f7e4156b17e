// A camera, a video file or a serial device that cannot be opened: exit 2 and a message naming the
// device and the reason, never a signal, in every command that opens it.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {

const std::string kBin = std::string(HUMANPT_BIN_DIR) + "/humanpt";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_hw_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A config with the shipped PSVS and TOB, the given image source and robot sections.
std::string config(const fs::path& dir, const std::string& source_plugin, const std::string& source_section,
                   const std::string& robot_plugin, const std::string& robot_section) {
  const fs::path file = dir / "config.yaml";
  std::ofstream out(file);
  out << "plugins:\n  search_path: [" << HUMANPT_PLUGIN_DIR << "]\n  image_source: " << source_plugin
      << "\n  feature_detector: tob_detector:seed_cross\n  pose_estimator: tob_pose:rigid_fit\n  robot: " << robot_plugin
      << "\npsvs: {image_width: 1280, image_height: 1024, au: 1400, av: 1400, u0R: 636.2, v0R: 509.1, u0L: 645.8, "
         "v0L: 511.4, b: 100, mirror_thickness: 1, refraction_index: 1.5, omega1_deg: 45}\n"
      << "image_source: " << source_section << "\nrobot: " << robot_section << "\n"
      << "replay: {out: " << (dir / "replay").string() << "}\n";
  return file.string();
}

const char* kSimRobot = "sim_robot:puma762";
const char* kMissingSerial = "{alter: {device: /dev/ttyUSB7, emulator: false}}";

void expect_device_error(const Ended& e, const std::string& device, const std::string& reason) {
  ASSERT_FALSE(e.timed_out);
  EXPECT_EQ(e.term_signal, 0) << "killed by signal " << e.term_signal << "\n" << e.err;
  EXPECT_EQ(e.exit_code, 2) << e.out << e.err;
  EXPECT_NE(e.err.find(device), std::string::npos) << e.err;
  EXPECT_NE(e.err.find(reason), std::string::npos) << e.err;
}

}  // namespace

TEST(HardwareErrors, RunWithNoCameraAtTheIndex) {
  const fs::path dir = fresh_dir("camera");
  // Index 57: /dev/video57 exists on no test machine.
  const auto e = run_process({kBin, "run", "--quiet", "--config",
                              config(dir, "psvs_camera:camera", "{device: 57}", kSimRobot, "{}")}, dir);
  expect_device_error(e, "camera 57", "cannot open");
}

TEST(HardwareErrors, RunWithAMissingVideoFile) {
  const fs::path dir = fresh_dir("video");
  const auto e = run_process({kBin, "run", "--quiet", "--config",
                              config(dir, "psvs_camera:video", "{video: no_such.avi}", kSimRobot, "{}")}, dir);
  expect_device_error(e, "no_such.avi", "no such file");
}

TEST(HardwareErrors, RunWithAFileThatIsNotAVideo) {
  const fs::path dir = fresh_dir("not_video");
  std::ofstream(dir / "notes.avi") << "this is text, not a video\n";
  const auto e = run_process({kBin, "run", "--quiet", "--config",
                              config(dir, "psvs_camera:video", "{video: notes.avi}", kSimRobot, "{}")}, dir);
  expect_device_error(e, "notes.avi", "not a video");
  EXPECT_FALSE(fs::exists(dir / "results"));
}

TEST(HardwareErrors, RunWithAMissingSerialDevice) {
  const fs::path dir = fresh_dir("serial_run");
  const auto e = run_process({kBin, "run", "--quiet", "--config",
                              config(dir, "psvs_camera:video", "{video: no_such.avi}", "puma_alter:puma762_alter",
                                     kMissingSerial)}, dir);
  expect_device_error(e, "/dev/ttyUSB7", "No such file or directory");
}

TEST(HardwareErrors, RobotServerWithAMissingSerialDevice) {
  const fs::path dir = fresh_dir("serial_server");
  const auto e = run_process({kBin, "robot-server", "--config",
                              config(dir, "psvs_camera:video", "{video: x.avi}", "puma_alter:puma762_alter",
                                     kMissingSerial)}, dir, 30);
  expect_device_error(e, "/dev/ttyUSB7", "No such file or directory");
}

TEST(HardwareErrors, ReplayWithAMissingSerialDevice) {
  const fs::path dir = fresh_dir("serial_replay");
  std::ofstream(dir / "path.csv") << "s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,110,1378,448,0,0,-90\n"
                                     "10,120,1378,448,0,0,-90\n";
  const auto e = run_process({kBin, "replay", "--quiet", "--config",
                              config(dir, "psvs_camera:video", "{video: x.avi}", "puma_alter:puma762_alter",
                                     kMissingSerial),
                              (dir / "path.csv").string()}, dir, 30);
  expect_device_error(e, "/dev/ttyUSB7", "No such file or directory");
}

TEST(HardwareErrors, CalibrateTipWithNoCamera) {
  const fs::path dir = fresh_dir("camera_tip");
  const auto e = run_process({kBin, "calibrate-tip", "--quiet", "--config",
                              config(dir, "psvs_camera:camera", "{device: /dev/video57}", kSimRobot, "{}")}, dir);
  expect_device_error(e, "/dev/video57", "cannot open");
}
