// bench_calibration handeye: the hand-eye calibration's figures (docs/calibration.md).
//  1. Simulated cells with known fTc (core/handeye/tests/handeye_scenes.hpp): N stations, corner noise sigma px;
//     the error of every closed-form method and of the refinement on the same data, over seeds, and how well
//     the stated SDs match the errors.
//  2. Real data (ViSP's Franka eye-in-hand set, tests/data): the board's pose in the base as seen from each
//     station, its spread with each method's fTc and with ours.
#include "../core/handeye/tests/handeye_scenes.hpp"

#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/handeye/solver.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace {

using namespace humanpt;
using namespace humanpt::handeye;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

void simulated(const char* title, const testing::Cell& c, double distance_mm, int seeds, int n, double sigma) {
  std::printf("%s: %d cells x %d stations, chessboard 9 x 6 x 23.6 mm, %d x %d camera (fx %.0f px), corner noise sigma %.1f px, "
              "camera %.0f-%.0f mm from the board, tilts 20-40 deg\n", title, seeds, n, c.camera.width, c.camera.height, c.camera.fx, sigma,
              0.85 * distance_mm, 1.15 * distance_mm);
  std::map<std::string, std::vector<double>> e_mm, e_deg;
  std::vector<std::string> order;
  std::map<std::string, int> beaten;  // seeds where the refinement is better in both translation and rotation
  std::vector<double> z2;
  double time_ms = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto st = testing::pixel_stations(c, n, sigma, 1000 + seed, nullptr, distance_mm);
    SolverOptions o;
    o.shuffles = 0, o.leave_one_out = false;
    const auto t0 = std::chrono::steady_clock::now();
    const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
    time_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto [rmm, rdeg] = pose_difference(r.fTc, c.fTc);
    for (const auto& m : r.methods) {
      const std::string& name = m.solution.method;
      if (seed == 1) order.push_back(name);
      if (!m.solution.ok) {
        e_mm[name].push_back(INFINITY), e_deg[name].push_back(INFINITY);
        ++beaten[name];
        continue;
      }
      const auto [mm, deg] = pose_difference(m.solution.fTc, c.fTc);
      e_mm[name].push_back(mm), e_deg[name].push_back(deg);
      if (rmm < mm && rdeg < deg) ++beaten[name];
    }
    e_mm["refined"].push_back(rmm), e_deg["refined"].push_back(rdeg);
    const auto e = to_state(r.fTc).as_array(), t = to_state(c.fTc).as_array();
    for (int k = 0; k < 6; ++k) z2.push_back(std::pow((e[k] - t[k]) / r.sd.sd_state[k], 2));
  }
  order.push_back("refined");
  std::printf("%-18s %10s %10s %10s | %10s %10s %10s | %s\n", "method", "mm_median", "mm_p90", "mm_max", "deg_median", "deg_p90",
              "deg_max", "refined better (both) in");
  for (const auto& name : order) {
    std::printf("%-18s %10.4f %10.4f %10.4f | %10.5f %10.5f %10.5f |", name.c_str(), percentile(e_mm[name], 0.5), percentile(e_mm[name], 0.9),
                percentile(e_mm[name], 1.0), percentile(e_deg[name], 0.5), percentile(e_deg[name], 0.9), percentile(e_deg[name], 1.0));
    if (name != "refined") std::printf(" %d of %d seeds", beaten[name], seeds);
    std::printf("\n");
  }
  double mz = 0;
  for (double v : z2) mz += v;
  std::printf("stated SDs: mean of (error / SD)^2 over the 6 components and all seeds = %.2f (1 = the SDs are right)\n", mz / z2.size());
  std::printf("time per calibration (closed forms + refinement + scale fit): %.1f ms\n\n", time_ms / seeds);
}

// The refined fTc's error against the corner noise (the PSVS's camera), with Park's (the best closed form
// above) on the same data: how the error scales, and what noise the 0.2 mm / 0.02 deg target needs.
void noise_sweep(int seeds, int n) {
  const testing::Cell c = testing::psvs_camera_cell();
  std::printf("1c. Noise sweep, the PSVS's camera, %d cells x %d stations: median (p90) error of fTc\n", seeds, n);
  std::printf("%8s | %18s %20s | %18s %20s | %s\n", "sigma_px", "refined_mm", "refined_deg", "park_mm", "park_deg", "median stated SD (mm, deg)");
  for (double sigma : {0.1, 0.25, 0.5, 1.0, 2.0}) {
    std::vector<double> rmm, rdeg, pmm, pdeg, sdmm, sddeg;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto st = testing::pixel_stations(c, n, sigma, 2000 + seed, nullptr, 330);
      SolverOptions o;
      o.shuffles = 0, o.leave_one_out = false;
      const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
      const auto [a, b] = pose_difference(r.fTc, c.fTc);
      rmm.push_back(a), rdeg.push_back(b);
      for (const auto& m : r.methods)
        if (m.solution.method == "opencv-park" && m.solution.ok) {
          const auto [x, y] = pose_difference(m.solution.fTc, c.fTc);
          pmm.push_back(x), pdeg.push_back(y);
        }
      const auto& l = r.sd.sd_local;
      sdmm.push_back(std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2])), sddeg.push_back(std::sqrt(l[3] * l[3] + l[4] * l[4] + l[5] * l[5]));
    }
    std::printf("%8.2f | %8.4f (%7.4f) %9.5f (%8.5f) | %8.4f (%7.4f) %9.5f (%8.5f) | %.4f mm, %.5f deg\n", sigma, percentile(rmm, 0.5),
                percentile(rmm, 0.9), percentile(rdeg, 0.5), percentile(rdeg, 0.9), percentile(pmm, 0.5), percentile(pmm, 0.9),
                percentile(pdeg, 0.5), percentile(pdeg, 0.9), percentile(sdmm, 0.5), percentile(sddeg, 0.5));
  }
  std::printf("\n");
}

void real_data(const std::string& dir, double robot_sd_mm, double robot_sd_deg) {
  namespace fs = std::filesystem;
  std::printf("2. Real data: %s (ViSP's Franka eye-in-hand set, 8 stations, chessboard 9 x 6 x 23.6 mm, GPL-2.0+)\n", dir.c_str());
  if (!fs::exists(fs::path(dir) / "franka_camera.xml")) {
    std::printf("   SKIPPED: %s/franka_camera.xml not found\n", dir.c_str());
    return;
  }
  const calib::CameraModel cam = read_camera(dir + "/franka_camera.xml");
  calib::BoardSpec board;
  board.cols = 9, board.rows = 6, board.square_mm = 23.6;
  std::vector<std::string> images;
  std::vector<Pose> bTf;
  for (int i = 1; i <= 8; ++i) {
    images.push_back(dir + "/franka_image-" + std::to_string(i) + ".png");
    bTf.push_back(read_visp_pose(dir + "/franka_pose_rPe_" + std::to_string(i) + ".yaml"));
  }
  cv::Size size;
  const auto views = calib::detect_in_images(images, board, size);
  std::vector<Station> st;
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (!views[i].problem.empty()) {
      std::printf("   %s: %s\n", views[i].name.c_str(), views[i].problem.c_str());
      continue;
    }
    Station s;
    s.name = fs::path(views[i].name).filename().string(), s.bTf = bTf[i];
    for (std::size_t j = 0; j < views[i].image_px.size(); ++j)
      s.target_mm.emplace_back(views[i].object_mm[j].x, views[i].object_mm[j].y, 0), s.image_px.emplace_back(views[i].image_px[j].x, views[i].image_px[j].y);
    st.push_back(s);
  }
  SolverOptions o;
  o.stated_size_mm = 23.6;
  o.robot_sd_mm = robot_sd_mm, o.robot_sd_deg = robot_sd_deg;
  const HandEyeResult r = calibrate_hand_eye(st, &cam, o);
  if (robot_sd_mm > 0) std::printf("   the arm's pose error modelled: prior %.1f mm, %.2f deg per station\n", robot_sd_mm, robot_sd_deg);
  std::printf("   board found in %zu of 8 images; the board's pose in the base seen from each station (spread = RMS about the mean):\n", st.size());
  std::printf("   %-18s %10s %10s %10s %10s %10s %10s | %10s %10s | %8s\n", "method", "x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg",
              "spread_mm", "spread_deg", "rms_px");
  double best_cv = INFINITY, best_cv_deg = INFINITY;
  for (const auto& m : r.methods) {
    if (!m.solution.ok) {
      std::printf("   %-18s FAILED: %s\n", m.solution.method.c_str(), m.solution.failure.c_str());
      continue;
    }
    const auto s = to_state(m.solution.fTc).as_array();
    std::printf("   %-18s %10.3f %10.3f %10.3f %10.4f %10.4f %10.4f | %10.3f %10.4f | %8.3f\n", m.solution.method.c_str(), s[0], s[1], s[2], s[3], s[4],
                s[5], m.spread_mm, m.spread_deg, m.rms);
    if (m.solution.method.rfind("opencv", 0) == 0) best_cv = std::min(best_cv, m.spread_mm), best_cv_deg = std::min(best_cv_deg, m.spread_deg);
  }
  const auto s = to_state(r.fTc).as_array();
  std::printf("   %-18s %10.3f %10.3f %10.3f %10.4f %10.4f %10.4f | %10.3f %10.4f | %8.3f\n", "refined (ours)", s[0], s[1], s[2], s[3], s[4], s[5],
              r.refined_spread_mm, r.refined_spread_deg, r.rms);
  std::printf("   SD of fTc: %.3f %.3f %.3f mm, %.4f %.4f %.4f deg; leave-one-out max %.3f mm %.4f deg; shuffled max %.5f mm\n", r.sd.sd_state[0],
              r.sd.sd_state[1], r.sd.sd_state[2], r.sd.sd_state[3], r.sd.sd_state[4], r.sd.sd_state[5], r.leave_one_out.max_mm,
              r.leave_one_out.max_deg, r.shuffled.max_mm);
  std::printf("   board scale fitted from the robot's motion: %.4f +- %.4f\n", r.fitted_scale, r.fitted_scale_sd);
  for (const auto& w : r.warnings) std::printf("   warning: %s\n", w.reason.c_str());
  std::printf("   target: refined spread %.3f mm <= best OpenCV spread %.3f mm: %s; %.4f deg <= best OpenCV %.4f deg: %s\n\n",
              r.refined_spread_mm, best_cv, r.refined_spread_mm <= best_cv ? "met" : "NOT met", r.refined_spread_deg, best_cv_deg,
              r.refined_spread_deg <= best_cv_deg ? "met" : "NOT met");
}

}  // namespace

int run_handeye_bench(int argc, char** argv) {
  CLI::App app{"bench_calibration handeye: hand-eye calibration accuracy against every closed-form method"};
  int seeds = 20, stations = 15;
  double sigma = 2.0;
  std::string real = HUMANPT_SOURCE_DIR "/tests/data/visp_franka_eye_in_hand";
  app.add_option("--seeds", seeds, "simulated cells");
  app.add_option("--stations", stations, "stations per cell");
  app.add_option("--sigma", sigma, "corner noise, px");
  app.add_option("--real", real, "folder of ViSP's Franka eye-in-hand data");
  CLI11_PARSE(app, argc, argv);
  simulated("1a. Simulated, the test camera", testing::default_cell(), 420, seeds, stations, sigma);
  simulated("1b. Simulated, the PSVS's camera", testing::psvs_camera_cell(), 330, seeds, stations, sigma);
  noise_sweep(seeds, stations);
  real_data(real, 0, 0);
  real_data(real, 5.0, 0.2);
  real_data(real, 1.0, 0.05);
  return 0;
}
