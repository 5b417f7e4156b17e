#pragma once
// humanpt check-mirrors --config F [--frames N] [IMAGES...]: the live mirror check from the TOB
// (check_mirrors_live.cpp). Without IMAGES the config's image source (a camera, a video, the simulator).
#include <humanpt/camera_calibration/stereo.hpp>

#include <string>
#include <vector>

namespace humanpt::cli {

/// Exit 0 when the mean turn keeps the parallel model within tol_px, 1 when not, 3 when no frame showed the
/// TOB. @throws InputError / ConfigError / PluginError naming the file, key or device.
int run_check_mirrors_live(const std::string& config_path, const std::vector<std::string>& images, int frames,
                           double distance_mm, double tol_px, void (*print_check)(const calib::MirrorCheck&));

}  // namespace humanpt::cli
