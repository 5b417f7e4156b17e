// The calibration files on arbitrary bytes: camera.yaml (OpenCV FileStorage) and camera.xml (ViSP), its
// covariance, a vpPoseVector pose file, calibrate-cell's reference.yaml, OpenCV's stereo files. A file is
// read or refused with an error naming it (InputError, ConfigError, or the std::runtime_error that the
// OpenCV-format readers document); anything else that escapes (cv::Exception, YAML::Exception), a crash
// or a sanitizer report is a finding. Every number that comes out is finite.
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/cell_calibration/cell_files.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/pose_files.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace {
namespace calib = humanpt::calib;

void must_be_finite(double v) {
  if (!std::isfinite(v)) std::abort();
}
void must_be_finite(const calib::CameraModel& m) {
  for (double v : {m.fx, m.fy, m.cx, m.cy}) must_be_finite(v);
  for (double v : m.dist) must_be_finite(v);
}
void must_be_finite(const humanpt::Pose& p) {
  for (double v : humanpt::to_state(p).as_array()) must_be_finite(v);
}

void write(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
}

// Runs one reader; the documented refusals are fine.
template <class F>
void each(F&& read) {
  try {
    read();
  } catch (const humanpt::InputError&) {
  } catch (const humanpt::ConfigError&) {
  } catch (const std::runtime_error&) {  // read_opencv_camera / read_opencv_stereo's documented refusal
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = "/tmp/humanpt_fuzz_files_" + std::to_string(::getpid());
  static const bool made = ::mkdir(dir.c_str(), 0700) == 0 || errno == EEXIST;
  if (!made) std::abort();
  for (const char* name : {"/camera.yaml", "/camera.xml", "/pose.yaml", "/reference.yaml"})
    write(dir + name, data, size);
  // The stereo pair: the first half as intrinsics.yml, the second as extrinsics.yml.
  write(dir + "/intrinsics.yml", data, size / 2);
  write(dir + "/extrinsics.yml", data + size / 2, size - size / 2);

  each([&] { must_be_finite(humanpt::handeye::read_camera(dir + "/camera.yaml")); });
  each([&] { must_be_finite(humanpt::handeye::read_camera(dir + "/camera.xml")); });
  each([&] {
    const auto c = humanpt::handeye::read_camera_covariance(dir + "/camera.yaml");
    if (!c.cov.allFinite()) std::abort();
  });
  each([&] { must_be_finite(calib::read_opencv_camera(dir + "/camera.yaml")); });
  each([&] { must_be_finite(humanpt::handeye::read_visp_pose(dir + "/pose.yaml")); });
  each([&] {
    const auto r = humanpt::cellcal::read_reference(dir);
    must_be_finite(r.cell.fTc);
    must_be_finite(r.sigma_px);
    for (const auto& p : r.cell.wP_mm)
      if (!p.allFinite()) std::abort();
  });
  each([&] {
    const auto s = calib::read_opencv_stereo(dir + "/intrinsics.yml", dir + "/extrinsics.yml");
    must_be_finite(s.right.camera);
    must_be_finite(s.left.camera);
    for (int i = 0; i < 3; ++i) must_be_finite(s.T_mm[i]);
    for (int i = 0; i < 9; ++i) must_be_finite(s.R.val[i]);
  });
  return 0;
}
