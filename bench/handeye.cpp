// bench_calibration handeye: the hand-eye calibration's figures (docs/calibration.md).
//  0. The target set-up: rendered stations (core/handeye/tests/rendered_stations.hpp): the board
//     rendered at each of N generated stations through a camera with lens distortion, blur 0.8 px and image
//     noise sigma 2 grey levels, its corners found by the project's detector, the intrinsics known or from a
//     calibrate-camera run on separate views; every closed form and the refinement against the truth, over
//     seeds, and the errors against the reported SDs.
//  1. Robustness: Gaussian noise of sigma px added to ideal corners (core/handeye/tests/handeye_scenes.hpp),
//     the same comparison, and a sweep of that corner noise.
//  2. Real data (ViSP's Franka eye-in-hand set, tests/data): the board's pose in the base as seen from each
//     station, its spread with each method's fTc and with ours.
#include "../core/handeye/tests/handeye_scenes.hpp"
#include "../core/handeye/tests/rendered_stations.hpp"

#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/intrinsics.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/handeye/solver.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

namespace {

using namespace humanpt;
using namespace humanpt::handeye;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

// Errors of one method over seeds, and how often the refinement beat it in both translation and rotation.
struct MethodErrors {
  std::vector<double> mm, deg;
  int beaten = 0;
};

struct RenderedTally {
  std::vector<std::string> order;
  std::map<std::string, MethodErrors> by_method;
  std::vector<double> z2;                 // (error / SD)^2 per state component, refined
  std::vector<double> ratio_mm, ratio_deg;  // |error| / |SD| (translation, rotation in F), refined
  std::vector<double> ratio_he_mm, ratio_he_deg;  // the same against the SDs were the intrinsics exact
  // The intrinsics used against the truth: |error| and error / SD (refined: the result's SD; fixed: the file's).
  std::vector<double> fx_pct, cx_px, cy_px, z_fx, z_cx, z_cy;
  bool intrinsics = false;
  std::vector<double> corner_sigma;       // the solver's pooled PnP residual, px

  void add(const HandEyeResult& r, const Pose& truth, bool first) {
    const auto [rmm, rdeg] = pose_difference(r.fTc, truth);
    for (const auto& m : r.methods) {
      const std::string& name = m.solution.method;
      if (first) order.push_back(name);
      MethodErrors& e = by_method[name];
      if (!m.solution.ok) {
        e.mm.push_back(INFINITY), e.deg.push_back(INFINITY), ++e.beaten;
        continue;
      }
      const auto [mm, deg] = pose_difference(m.solution.fTc, truth);
      e.mm.push_back(mm), e.deg.push_back(deg);
      if (rmm < mm && rdeg < deg) ++e.beaten;
    }
    if (first) order.push_back("refined");
    by_method["refined"].mm.push_back(rmm), by_method["refined"].deg.push_back(rdeg);
    const auto e = to_state(r.fTc).as_array(), t = to_state(truth).as_array();
    for (int k = 0; k < 6; ++k) z2.push_back(std::pow((e[k] - t[k]) / r.sd.sd_state[k], 2));
    const auto& l = r.sd.sd_local;
    ratio_mm.push_back(rmm / std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]));
    ratio_deg.push_back(rdeg / std::sqrt(l[3] * l[3] + l[4] * l[4] + l[5] * l[5]));
    const auto& h = r.intrinsics.fTc_sd_hand_eye_only.sd_local;
    ratio_he_mm.push_back(rmm / std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]));
    ratio_he_deg.push_back(rdeg / std::sqrt(h[3] * h[3] + h[4] * h[4] + h[5] * h[5]));
    corner_sigma.push_back(r.corner_sigma_px);
  }

  // The intrinsics the result used, against the renderer's camera.
  void add_intrinsics(const HandEyeResult& r, const calib::CameraModel& truth) {
    intrinsics = true;
    const auto& u = r.intrinsics.used;
    const auto& sd = r.intrinsics.sd;
    fx_pct.push_back(std::abs(100 * (u.fx / truth.fx - 1))), cx_px.push_back(std::abs(u.cx - truth.cx)), cy_px.push_back(std::abs(u.cy - truth.cy));
    z_fx.push_back(sd[0] > 0 ? (u.fx - truth.fx) / sd[0] : NAN), z_cx.push_back(sd[2] > 0 ? (u.cx - truth.cx) / sd[2] : NAN);
    z_cy.push_back(sd[3] > 0 ? (u.cy - truth.cy) / sd[3] : NAN);
  }

  void print(int seeds) const {
    if (order.empty()) {
      std::printf("   (no result)\n");
      return;
    }
    std::printf("   %-18s %10s %10s | %10s %10s | %s\n", "method", "mm_median", "mm_max", "deg_median", "deg_max", "refined better (both) in");
    for (const auto& name : order) {
      const MethodErrors& e = by_method.at(name);
      std::printf("   %-18s %10.4f %10.4f | %10.5f %10.5f |", name.c_str(), percentile(e.mm, 0.5), percentile(e.mm, 1.0),
                  percentile(e.deg, 0.5), percentile(e.deg, 1.0));
      if (name != "refined") std::printf(" %d of %d seeds", e.beaten, seeds);
      std::printf("\n");
    }
    double mz = 0;
    for (double v : z2) mz += v;
    std::printf("   refined against its SDs: RMS(error / SD) over the 6 state components and the seeds %.2f (1 = right);"
                " |error| / |SD|: translation median %.2f max %.2f, rotation median %.2f max %.2f\n",
                std::sqrt(mz / std::max<std::size_t>(1, z2.size())), percentile(ratio_mm, 0.5), percentile(ratio_mm, 1.0),
                percentile(ratio_deg, 0.5), percentile(ratio_deg, 1.0));
    std::printf("   |error| / |SD| with the SDs were the intrinsics exact (the hand-eye alone): translation median %.2f max %.2f, rotation median"
                " %.2f max %.2f\n", percentile(ratio_he_mm, 0.5), percentile(ratio_he_mm, 1.0), percentile(ratio_he_deg, 0.5),
                percentile(ratio_he_deg, 1.0));
    if (intrinsics) {
      auto rms = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x * x;
        return std::sqrt(s / std::max<std::size_t>(1, v.size()));
      };
      std::printf("   intrinsics used against the truth: |fx error| median %.4f %% max %.4f %%, |cx error| median %.3f max %.3f px, |cy error|"
                  " median %.3f max %.3f px; RMS(error / SD) fx %.2f cx %.2f cy %.2f\n", percentile(fx_pct, 0.5), percentile(fx_pct, 1.0),
                  percentile(cx_px, 0.5), percentile(cx_px, 1.0), percentile(cy_px, 0.5), percentile(cy_px, 1.0), rms(z_fx), rms(z_cx), rms(z_cy));
    }
    const MethodErrors& ref = by_method.at("refined");
    bool better = true;
    for (const auto& name : order) {
      if (name == "refined") continue;
      const MethodErrors& e = by_method.at(name);
      better = better && percentile(ref.mm, 0.5) < percentile(e.mm, 0.5) && percentile(ref.deg, 0.5) < percentile(e.deg, 0.5) &&
               percentile(ref.mm, 1.0) < percentile(e.mm, 1.0) && percentile(ref.deg, 1.0) < percentile(e.deg, 1.0);
    }
    const bool within = percentile(ref.mm, 1.0) <= 0.2 && percentile(ref.deg, 1.0) <= 0.02;
    const bool within_median = percentile(ref.mm, 0.5) <= 0.2 && percentile(ref.deg, 0.5) <= 0.02;
    std::printf("   target (within 0.2 mm and 0.02 deg, better than every closed form): median %s, worst %s; better than every closed"
                " form in median and worst: %s\n", within_median ? "met" : "NOT met", within ? "met" : "NOT met", better ? "yes" : "NO");
  }
};

// The target set-up: rendered boards at generated stations, image noise in grey levels.
// only_calibrated: c) alone (the intrinsics from a calibration: fixed, and refined), without a), b), the
// control and d) (CPU time on a shared machine).
bool only_calibrated = false;

void rendered(const char* title, bool psvs_camera, calib::BoardKind kind, int seeds, int n, double noise_grey, bool calibrate,
              bool lens = true) {
  testing::RenderedCell cell = testing::rendered_cell(psvs_camera, kind);
  cell.stations.count = n;
  if (!lens) cell.camera.distortion.clear();
  const auto& c = cell.camera;
  std::printf("%s: %d seeds x %d stations, %s %d x %d (%.1f mm), %d x %d camera (fx %.0f px, k1 %.2f), blur 0.8 px, image noise "
              "sigma %.1f grey levels; stations: camera %.0f +- %.0f mm from the board, tilts up to %.0f deg, spins up to +-%.0f deg\n",
              title, seeds, n, calib::to_string(kind), cell.board.cols, cell.board.rows, cell.board.square_mm, c.width, c.height, c.fx,
              c.distortion.empty() ? 0.0 : c.distortion[0], noise_grey, cell.stations.dz_mm, cell.stations.depth_spread_mm,
              cell.stations.tilt_deg, cell.stations.spin_deg);
  RenderedTally plain, known, control, calibrated, calibrated_pinhole, calibrated_all, recalibrated;
  std::vector<double> corner_plain, corner_lens, fx_err, cx_err, cy_err, maxproj, fx_err2, cx_err2, cy_err2, maxproj2, auto_chi2;
  int detected_plain = 0, detected = 0, detected_c = 0, half_turns = 0, calib_failed = 0, calibrated_seeds = 0;
  std::vector<std::string> refusals;
  double t_render_ms = 0;
  const calib::CameraModel truth_model = testing::model_of(c);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  for (int seed = 1; seed <= seeds; ++seed) {
    BoardRenderOptions ro;
    ro.blur_sigma_px = 0.8, ro.noise_sigma = noise_grey, ro.seed = unsigned(seed);
    const auto t0 = std::chrono::steady_clock::now();
    const testing::RenderedViews views = testing::render_stations(cell, ro, 3000 + unsigned(seed));
    t_render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!only_calibrated) {
    // a) the corners found in the image as it is; b) through the known lens.
    const testing::RenderedStations rp = testing::detect_stations(views, cell.board, nullptr);
    const testing::RenderedStations rs = testing::detect_stations(views, cell.board, &truth_model);
    detected_plain += int(rp.stations.size()), detected += int(rs.stations.size()), half_turns += rs.half_turns + rp.half_turns;
    corner_plain.insert(corner_plain.end(), rp.corner_error_px.begin(), rp.corner_error_px.end());
    corner_lens.insert(corner_lens.end(), rs.corner_error_px.begin(), rs.corner_error_px.end());
    for (const auto& why : rs.refused) refusals.push_back("seed " + std::to_string(seed) + " " + why);
    plain.add(calibrate_hand_eye(rp.stations, &truth_model, o), cell.fTc, seed == 1);
    const HandEyeResult rk = calibrate_hand_eye(rs.stations, &truth_model, o);
    known.add(rk, cell.fTc, seed == 1);
    {
      // Control: the renderer's true corners with Gaussian noise of the detector's residual SD, the same
      // stations: what the solver gives without any systematic error of the corners.
      std::vector<Station> ideal = rs.stations;
      std::mt19937 rng(9000 + unsigned(seed));
      std::normal_distribution<double> N(0, rk.corner_sigma_px);
      for (std::size_t i = 0; i < ideal.size(); ++i)
        for (std::size_t j = 0; j < ideal[i].image_px.size(); ++j) ideal[i].image_px[j] = rs.truth_px[i][j] + Vec2(N(rng), N(rng));
      control.add(calibrate_hand_eye(ideal, &truth_model, o), cell.fTc, seed == 1);
    }
    }
    if (!calibrate) continue;
    try {
      calib::CalibrationResult second;
      const calib::CalibrationResult cr = testing::calibrated_intrinsics(c, 20, ro, 500 + unsigned(seed), only_calibrated ? nullptr : &second);
      fx_err.push_back(100 * (cr.camera.fx / c.fx - 1)), cx_err.push_back(cr.camera.cx - c.cx), cy_err.push_back(cr.camera.cy - c.cy);
      maxproj.push_back(calib::max_projection_difference_px(truth_model, cr.camera));
      const testing::RenderedStations rc = testing::detect_stations(views, cell.board, &cr.camera);
      detected_c += int(rc.stations.size());
      SolverOptions oc = o;
      oc.intrinsics_covariance = testing::covariance_of(cr);  // as calibrate-camera's camera.yaml carries it
      const HandEyeResult fixed = calibrate_hand_eye(rc.stations, &cr.camera, oc);
      calibrated.add(fixed, cell.fTc, calibrated.order.empty());
      calibrated.add_intrinsics(fixed, truth_model);
      oc.refine_intrinsics = IntrinsicsMode::pinhole;
      const HandEyeResult pin = calibrate_hand_eye(rc.stations, &cr.camera, oc);
      calibrated_pinhole.add(pin, cell.fTc, calibrated_pinhole.order.empty());
      calibrated_pinhole.add_intrinsics(pin, truth_model);
      oc.refine_intrinsics = IntrinsicsMode::all;
      const HandEyeResult all = calibrate_hand_eye(rc.stations, &cr.camera, oc);
      calibrated_all.add(all, cell.fTc, calibrated_all.order.empty());
      calibrated_all.add_intrinsics(all, truth_model);
      // What --refine-intrinsics auto (the command's default) decides: `all` kept when the change is within
      // the camera file's uncertainty.
      auto_chi2.push_back(auto_intrinsics_mode(oc.intrinsics_covariance) == IntrinsicsMode::all
                              ? intrinsics_change_chi2(cr.camera, all.intrinsics.used, oc.intrinsics_covariance)
                              : std::numeric_limits<double>::infinity());  // auto would not try `all`
      ++calibrated_seeds;
      if (only_calibrated) continue;
      fx_err2.push_back(100 * (second.camera.fx / c.fx - 1)), cx_err2.push_back(second.camera.cx - c.cx), cy_err2.push_back(second.camera.cy - c.cy);
      maxproj2.push_back(calib::max_projection_difference_px(truth_model, second.camera));
      const testing::RenderedStations rc2 = testing::detect_stations(views, cell.board, &second.camera);
      recalibrated.add(calibrate_hand_eye(rc2.stations, &second.camera, o), cell.fTc, recalibrated.order.empty());
    } catch (const std::exception& e) {
      ++calib_failed;
      std::printf("   seed %d: camera calibration failed: %s\n", seed, e.what());
    }
  }
  if (!only_calibrated) {
  std::printf("   boards detected at %d of %d stations in the image as it is, %d through the known lens (%d detections in the half-turned"
              " order, put back); rendering %.0f ms per station\n", detected_plain, seeds * n, detected, half_turns,
              t_render_ms / std::max(1, seeds * n));
  std::printf("   corner error against the renderer's truth: as it is median %.4f px, p90 %.4f px, max %.4f px; through the lens median %.4f px,"
              " p90 %.4f px, max %.4f px\n", percentile(corner_plain, 0.5), percentile(corner_plain, 0.9), percentile(corner_plain, 1.0),
              percentile(corner_lens, 0.5), percentile(corner_lens, 0.9), percentile(corner_lens, 1.0));
  for (std::size_t k = 0; k < refusals.size() && k < 5; ++k) std::printf("   refused: %s\n", refusals[k].c_str());
  std::printf("   a) intrinsics known, corners found in the image as it is (detect_board); corner SD the solver saw: median %.4f px\n",
              percentile(plain.corner_sigma, 0.5));
  plain.print(seeds);
  std::printf("   b) intrinsics known, corners found through the known lens (detect_board_through_lens, what calibrate-handeye does);"
              " corner SD the solver saw: median %.4f px\n", percentile(known.corner_sigma, 0.5));
  known.print(seeds);
  std::printf("   control: the true corners plus Gaussian noise of b)'s SD (no corner bias), intrinsics known\n");
  control.print(seeds);
  }
  if (calibrate && calibrated_seeds > 0) {
    auto absv = [](std::vector<double> v) { for (double& x : v) x = std::abs(x); return v; };
    std::printf("   c) intrinsics from calibrate-camera on 20 separate square-grid views (same renderer, same noise), corners through that lens:"
                " |fx error| median %.4f %% max %.4f %%, |cx error| median %.3f max %.3f px, |cy error| median %.3f max %.3f px, largest"
                " projection error over the image median %.3f px%s\n", percentile(absv(fx_err), 0.5), percentile(absv(fx_err), 1.0),
                percentile(absv(cx_err), 0.5), percentile(absv(cx_err), 1.0), percentile(absv(cy_err), 0.5), percentile(absv(cy_err), 1.0),
                percentile(maxproj, 0.5), calib_failed ? " (some calibrations failed, above)" : "");
    std::printf("   boards found through c)'s lens at %d of %d stations\n", detected_c, calibrated_seeds * n);
    std::printf("   c) the intrinsics held fixed (--refine-intrinsics off; fTc's SDs with the calibration's covariance propagated):\n");
    calibrated.print(calibrated_seeds);
    std::printf("   c) with --refine-intrinsics pinhole (fx fy cx cy refined with the hand-eye, the calibration's covariance as the prior):\n");
    calibrated_pinhole.print(calibrated_seeds);
    std::printf("   c) with --refine-intrinsics all (and the five distortion coefficients):\n");
    calibrated_all.print(calibrated_seeds);
    std::printf("   --refine-intrinsics auto (the default for such a camera.yaml) keeps `all` where the change's chi-square (9 dof) is"
                " below %.1f: in %d of %zu seeds (chi-square", kIntrinsicsChangeChi2Limit,
                int(std::count_if(auto_chi2.begin(), auto_chi2.end(), [](double x) { return x <= kIntrinsicsChangeChi2Limit; })),
                auto_chi2.size());
    for (double x : auto_chi2) std::printf(" %.1f", x);
    std::printf("); elsewhere it gives the fixed row\n");
    if (!only_calibrated) {
    std::printf("   d) as c), the calibration views' corners found again through c)'s lens and the camera calibrated once more (a second pass"
                " that calibrate-camera does not make): |fx error| median %.4f %% max %.4f %%, |cx error| median %.3f max %.3f px, |cy error|"
                " median %.3f max %.3f px, largest projection error over the image median %.3f px\n", percentile(absv(fx_err2), 0.5),
                percentile(absv(fx_err2), 1.0), percentile(absv(cx_err2), 0.5), percentile(absv(cx_err2), 1.0), percentile(absv(cy_err2), 0.5),
                percentile(absv(cy_err2), 1.0), percentile(maxproj2, 0.5));
    recalibrated.print(calibrated_seeds);
    }
  }
  std::printf("\n");
}

void simulated(const char* title, const testing::Cell& c, double distance_mm, int seeds, int n, double sigma) {
  std::printf("%s: %d cells x %d stations, chessboard 9 x 6 x 23.6 mm, %d x %d camera (fx %.0f px), Gaussian CORNER noise sigma %.1f px"
              " added to the ideal corners (no image), "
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
  std::printf("1c. Corner-noise sweep (Gaussian noise in px on ideal corners, no image), the PSVS's camera, %d cells x %d stations:"
              " median (p90) error of fTc\n", seeds, n);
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

// One run on the real set; returns the square size the robot's motion fits (0: skipped).
double real_data(const std::string& dir, double robot_sd_mm, double robot_sd_deg, bool estimate = false, double square_mm = 23.6) {
  namespace fs = std::filesystem;
  std::printf("2. Real data: %s (ViSP's Franka eye-in-hand set, 8 stations, chessboard 9 x 6, stated 23.6 mm, GPL-2.0+), square %.3f mm\n",
              dir.c_str(), square_mm);
  if (!fs::exists(fs::path(dir) / "franka_camera.xml")) {
    std::printf("   SKIPPED: %s/franka_camera.xml not found\n", dir.c_str());
    return 0;
  }
  const calib::CameraModel cam = read_camera(dir + "/franka_camera.xml");
  calib::BoardSpec board;
  board.cols = 9, board.rows = 6, board.square_mm = square_mm;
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
  o.stated_size_mm = square_mm;
  o.robot_sd_mm = robot_sd_mm, o.robot_sd_deg = robot_sd_deg, o.estimate_variances = estimate;
  const HandEyeResult r = calibrate_hand_eye(st, &cam, o);
  if (estimate)
    std::printf("   the SDs estimated from the residuals (variance components, started at %.1f mm, %.2f deg): corners %.4f px, the arm %.3f mm and"
                " %.4f deg per axis, %d iterations%s (redundancy %.1f, %.1f, %.1f)%s%s\n", robot_sd_mm, robot_sd_deg, r.variances.observation_sd,
                r.variances.robot_sd_mm, r.variances.robot_sd_deg, r.variances.iterations, r.variances.converged ? "" : ", NOT settled",
                r.variances.redundancy[0], r.variances.redundancy[1], r.variances.redundancy[2], r.variances.note.empty() ? "" : "; ",
                r.variances.note.c_str());
  else if (robot_sd_mm > 0) std::printf("   the arm's pose error modelled: prior %.1f mm, %.2f deg per station\n", robot_sd_mm, robot_sd_deg);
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
  std::printf("   target: refined spread %.3f mm <= best OpenCV spread %.3f mm: %s; %.4f deg <= best OpenCV %.4f deg: %s\n",
              r.refined_spread_mm, best_cv, r.refined_spread_mm <= best_cv ? "met" : "NOT met", r.refined_spread_deg, best_cv_deg,
              r.refined_spread_deg <= best_cv_deg ? "met" : "NOT met");
  // The spread is measured on the stations each method was solved from; a left-out station is not.
  std::printf("   held out (each station predicted from the other %zu):\n   %-18s %10s %10s %10s\n", st.size() - 1, "method", "rms_mm", "rms_deg", "rms_px");
  double ho_mm = INFINITY, ho_deg = INFINITY, ho_px = INFINITY;
  for (const auto& m : r.methods) {
    if (!m.solution.ok || !m.held_out.done) continue;
    std::printf("   %-18s %10.3f %10.4f %10.3f\n", m.solution.method.c_str(), m.held_out.rms_mm, m.held_out.rms_deg, m.held_out.rms_residual);
    if (m.solution.method.rfind("opencv", 0) == 0)
      ho_mm = std::min(ho_mm, m.held_out.rms_mm), ho_deg = std::min(ho_deg, m.held_out.rms_deg), ho_px = std::min(ho_px, m.held_out.rms_residual);
  }
  const HeldOut& h = r.refined_held_out;
  std::printf("   %-18s %10.3f %10.4f %10.3f\n", "refined (ours)", h.rms_mm, h.rms_deg, h.rms_residual);
  std::printf("   held out against the best OpenCV: %.3f / %.3f mm %s, %.4f / %.4f deg %s, %.3f / %.3f px %s\n\n", h.rms_mm, ho_mm,
              h.rms_mm <= ho_mm ? "better" : "worse", h.rms_deg, ho_deg, h.rms_deg <= ho_deg ? "better" : "worse", h.rms_residual, ho_px,
              h.rms_residual <= ho_px ? "better" : "worse");
  return square_mm * r.fitted_scale;
}

}  // namespace

int run_handeye_bench(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // long runs: each line as it comes, also into a file
  CLI::App app{"bench_calibration handeye: hand-eye calibration accuracy against every closed-form method"};
  int seeds = 20, stations = 15;
  double sigma = 2.0;
  std::string real = HUMANPT_SOURCE_DIR "/tests/data/visp_franka_eye_in_hand";
  double noise_grey = 2.0;
  std::vector<std::string> parts, cameras;  // empty: all (CLI11 appends to a default, so none is set)
  app.add_option("--seeds", seeds, "simulated cells");
  app.add_option("--stations", stations, "stations per cell");
  app.add_option("--sigma", sigma, "corner noise of the robustness part, px");
  app.add_option("--noise-grey", noise_grey, "image noise of the rendered part, grey levels");
  app.add_flag("--only-calibrated", only_calibrated, "rendered parts: only c) (intrinsics from a calibration: held fixed, and refined)");
  app.add_option("--cameras", cameras, "rendered parts: test (800 x 600), psvs (1280 x 1024); default both");
  app.add_option("--real", real, "folder of ViSP's Franka eye-in-hand data");
  app.add_option("--parts", parts, "squares, chessboard (rendered; the chessboard's SB detector is slow), corner, real (default all); "
                 "nolens: the rendered test camera without its lens (a diagnosis)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (parts.empty()) parts = {"squares", "chessboard", "corner", "real"};
  if (cameras.empty()) cameras = {"test", "psvs"};
  auto want = [&](const char* p) { return std::find(parts.begin(), parts.end(), p) != parts.end(); };
  if (want("nolens")) {
    rendered("0x. Rendered without lens distortion, the test camera, square grid", false, calib::BoardKind::squares, seeds, stations, noise_grey,
             false, false);
  }
  auto cam = [&](const char* c) { return std::find(cameras.begin(), cameras.end(), c) != cameras.end(); };
  if (want("squares") && cam("test"))
    rendered("0a. Rendered, the test camera, the paper's square grid", false, calib::BoardKind::squares, seeds, stations, noise_grey, true);
  if (want("squares") && cam("psvs"))
    rendered("0b. Rendered, the PSVS's camera, the paper's square grid", true, calib::BoardKind::squares, seeds, stations, noise_grey, true);
  if (want("chessboard") && cam("test"))
    rendered("0c. Rendered, the test camera, chessboard", false, calib::BoardKind::chessboard, seeds, stations, noise_grey, true);
  if (want("chessboard") && cam("psvs"))
    rendered("0d. Rendered, the PSVS's camera, chessboard", true, calib::BoardKind::chessboard, seeds, stations, noise_grey, true);
  if (want("corner")) {
    simulated("1a. Robustness, corner noise in px, the test camera", testing::default_cell(), 420, seeds, stations, sigma);
    simulated("1b. Robustness, corner noise in px, the PSVS's camera", testing::psvs_camera_cell(), 330, seeds, stations, sigma);
    noise_sweep(seeds, stations);
  }
  if (want("real")) {
    real_data(real, 0, 0);
    real_data(real, 5.0, 0.2);
    real_data(real, 1.0, 0.05);
    const double fits_mm = real_data(real, 1.0, 0.1, true);
    real_data(real, 5.0, 0.5, true);  // another start: the estimate must not depend on it
    if (fits_mm > 0) real_data(real, 1.0, 0.1, true, fits_mm);  // the board's size the scale warning gives
  }
  return 0;
}
