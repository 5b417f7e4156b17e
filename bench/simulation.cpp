// Speed of the simulated cell: simulated seconds per wall second and the per-cycle split (image, detect,
// pose, servo, robot physics, recording), for each shipped experiment. Prints a markdown table.
//
// With --noise-sweep: the static experiment at several image noise levels (render.noise_sigma), its
// MAE per axis against the paper's Table 1, an analytic estimate of the noise floor that centroiding
// the discs puts on the pose (see noise_floor() below), and the Cramer-Rao bound that no estimator
// reading the same frames can beat (see pose_bound() below and docs/experiments.md). Writes a CSV and
// a PNG.
#include <humanpt/session/params.hpp>
#include <humanpt/session/session.hpp>

#include <humanpt/atomic_file.hpp>
#include <humanpt/config.hpp>
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/pose_bound.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/report/csv_sidecar.hpp>
#include <humanpt/report/paper_tables.hpp>
#include <humanpt/report/plot.hpp>
#include <humanpt/tob_layout.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace humanpt;
namespace fs = std::filesystem;

// A teach session as `humanpt run --quiet --out DIR` runs it.
SessionSummary run_quiet(const std::string& config, const std::string& out_dir) {
  SessionOptions o;
  o.out_dir = out_dir;
  return run_config(config, o);
}

int speed_table(const std::string& configs) {
  // Wall time is what a user waits; CPU time is what the run costs, and stays put when other jobs share
  // the cores (a shared 2-core machine running a build halves the wall figure, not the CPU one).
  std::printf("| experiment | cycles | simulated s | wall s | x real time | CPU s | x real time per CPU s | image us | detect us | pose us | servo us | robot us | record us |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* e : {"static", "circle", "trapezium"}) {
    const std::string config = configs + "/sim_" + e + ".yaml";
    std::fprintf(stderr, "running %s ...\n", config.c_str());
    const auto s = run_quiet(config, (fs::temp_directory_path() / ("humanpt_bench_sim_" + std::string(e))).string());
    const double n = s.cycles ? double(s.cycles) : 1.0;
    std::printf("| %s | %llu | %.1f | %.2f | %.0f | %.2f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", e,
                static_cast<unsigned long long>(s.cycles), s.simulated_s, s.wall_s, s.simulated_s / s.wall_s, s.cpu_s,
                s.cpu_s > 0 ? s.simulated_s / s.cpu_s : 0.0,
                1e6 * s.time_image_s / n, 1e6 * s.time_detect_s / n, 1e6 * s.time_pose_s / n, 1e6 * s.time_servo_s / n,
                1e6 * s.time_robot_s / n, 1e6 * s.time_record_s / n);
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// The analytic noise floor of the static experiment.
//
// 1. Centroid of one blob (the detector's grey-weighted mean over a disc of radius rho = blob radius +
//    margin, background from a plane fitted to the ring rho + 0.5 .. rho + 3): a disc of radius r px
//    and contrast A grey has mass M = A pi r^2; the window's second moment along one axis is
//    S = pi rho^4 / 4. Noise sigma in every pixel moves the centroid by sigma sqrt(S) / M, and the
//    plane's fitted slope (noise sigma / sqrt(S_ring)) moves it by that slope times S / M.
// 2. Disparity noise sqrt(2) sigma_c (two independent blobs); depth noise z^2 sigma_d / (f b);
//    across the line of sight z sigma_c / (f sqrt 2) (mean of the two views).
// 3. The three sources fitted as a rigid triangle: a tilt about an in-plane axis through the centroid
//    has noise sigma_z / sqrt(sum of the sources' squared distances from that axis) (the lever arms),
//    the in-plane turn sigma_lat / sqrt(sum of squared radii); G's position is the mean of the three.
// 4. Into yaw, pitch, roll of ^W T_G at the static pose (numerical Jacobian), divided by sqrt(n) for
//    the mean of the n = record_every cycles of a state vector; MAE = sqrt(2 / pi) SD of a Gaussian.
struct NoiseFloor {
  double centroid_px = 0, disparity_px = 0, depth_mm = 0, lateral_mm = 0;  // per cycle
  report::AxisValues sd_per_cycle{}, mae_recorded{};
};

struct StaticGeometry {
  PsvsParams psvs;
  RenderOptions render;
  TobLayout layout;
  Pose wTg = Pose::Identity();
  double z_mm = 600, source_grey = 200;
  int centroid_margin_px = DetectorParams{}.centroid_margin_px;  // the detector's own default
  int record_every = 0;
};

StaticGeometry read_geometry(const std::string& config_file) {
  const Config c = Config::load(config_file);
  StaticGeometry g;
  g.psvs = PsvsParams::from_config(c.section("psvs"));
  g.render = RenderOptions::from_config(c.section("render"));
  g.layout = TobLayout::from_config(c.section("tob"));
  g.wTg = from_state(c.section("world").require<StateVector>("state"));
  g.z_mm = ServoParams::from_config(c).dz_mm;
  g.source_grey = c.section("render").get<double>("source_grey", g.source_grey);
  g.centroid_margin_px = c.section("detector").get<int>("centroid_margin_px", g.centroid_margin_px);
  g.record_every = RunParams::from_config(c).record_every;
  return g;
}

/// d X_WG / d (G moved along and turned about its own axes, moved_in_g()), mm and deg per mm and rad,
/// by central differences.
Mat6 state_jacobian_in_g(const Pose& wTg) {
  Mat6 J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> p = Eigen::Matrix<double, 6, 1>::Zero();
    p[k] = h;
    const StateVector plus = to_state(moved_in_g(wTg, p)), minus = to_state(moved_in_g(wTg, -p));
    J(0, k) = (plus.x_mm - minus.x_mm) / (2 * h);
    J(1, k) = (plus.y_mm - minus.y_mm) / (2 * h);
    J(2, k) = (plus.z_mm - minus.z_mm) / (2 * h);
    J(3, k) = report::wrap_angle_deg(plus.yaw_deg - minus.yaw_deg) / (2 * h);
    J(4, k) = report::wrap_angle_deg(plus.pitch_deg - minus.pitch_deg) / (2 * h);
    J(5, k) = report::wrap_angle_deg(plus.roll_deg - minus.roll_deg) / (2 * h);
  }
  return J;
}

NoiseFloor noise_floor(const StaticGeometry& g, double sigma) {
  NoiseFloor nf;
  const double f = g.psvs.au, b = g.psvs.b_mm, z = g.z_mm;
  const double r = f * 0.5 * g.layout.source_diameter_mm / z;  // disc radius, px
  const double rho = r + 0.5 + g.centroid_margin_px;            // centroid window radius
  const double mass = g.source_grey * kPi * r * r;
  const double s_window = kPi * std::pow(rho, 4) / 4;
  const double s_ring = kPi * (std::pow(rho + 3, 4) - std::pow(rho + 0.5, 4)) / 4;
  const double var_pixels = sigma * sigma * s_window / (mass * mass);
  const double var_plane = sigma * sigma / s_ring * (s_window / mass) * (s_window / mass);
  nf.centroid_px = std::sqrt(var_pixels + var_plane);
  nf.disparity_px = std::sqrt(2.0) * nf.centroid_px;
  nf.depth_mm = z * z * nf.disparity_px / (f * b);
  nf.lateral_mm = z * nf.centroid_px / (f * std::sqrt(2.0));

  // Rotation noise about G's axes u, v (tilts, from depth) and w (in-plane, from the image positions).
  const auto src = g.layout.sources_in_g();  // centroid at the origin, z = 0
  double su = 0, sv = 0, sw = 0;
  for (const Vec3& s : src) su += s.y() * s.y(), sv += s.x() * s.x(), sw += s.head<2>().squaredNorm();
  const Vec3 sd_rot_rad(nf.depth_mm / std::sqrt(su), nf.depth_mm / std::sqrt(sv), nf.lateral_mm / std::sqrt(sw));
  // Position of G: the mean of three points, noise along u, v (lateral) and w (depth), into W.
  const Mat3 cov_g = Vec3(nf.lateral_mm * nf.lateral_mm, nf.lateral_mm * nf.lateral_mm, nf.depth_mm * nf.depth_mm)
                         .asDiagonal() * (1.0 / 3);
  const Mat3 rwg = g.wTg.linear();
  const Mat3 cov_w = rwg * cov_g * rwg.transpose();
  // d(yaw, pitch, roll) / d(rotation about G's axis k), deg per rad.
  const Mat3 J = state_jacobian_in_g(g.wTg).bottomRightCorner<3, 3>();
  const Vec3 sd_angles_deg = (J.cwiseAbs2() * sd_rot_rad.cwiseAbs2()).cwiseSqrt();
  const double mean_of_n = std::sqrt(static_cast<double>(g.record_every));
  const double mae_per_sd = std::sqrt(2 / kPi);
  for (int i = 0; i < 3; ++i) {
    nf.sd_per_cycle[i] = std::sqrt(cov_w(i, i));
    nf.sd_per_cycle[3 + i] = sd_angles_deg[i];
  }
  for (int i = 0; i < 6; ++i) nf.mae_recorded[i] = mae_per_sd * nf.sd_per_cycle[i] / mean_of_n;
  return nf;
}

// ---------------------------------------------------------------------------------------------
// The Cramer-Rao bound of the static experiment: the Fisher information of the expected image about
// the TOB's six pose parameters (pose_bound.hpp, by differentiating the renderer) at the converged
// pose, ^C T_G = (0, 0, dz) with the frames aligned, into X_WG's axes. Each pixel's noise is the
// image noise plus the 8-bit rounding (variance sigma^2 + 1/12; at sigma = 0 the rounding of a still
// image is not random, so that row is only indicative). A state vector is the mean of n frames, so
// its covariance is at least the bound / n; for Gaussian errors no estimator's expected absolute
// error over a range of true poses is below sqrt(2 / pi) of the standard deviation that gives.
struct PoseBoundUnitNoise {
  Mat6 param_cov;  // of (t_u, t_v, t_w mm, r_u, r_v, r_w rad), G moved in its own frame; per frame and unit variance
  Mat6 state_cov;  // of (x, y, z mm, yaw, pitch, roll deg) of X_WG, the same
};

PoseBoundUnitNoise pose_bound(const StaticGeometry& g) {
  RenderOptions o = g.render;
  o.noise_sigma = 0;
  const PsvsRenderer renderer{PsvsModel(g.psvs), o};
  const Pose cTg(Eigen::Translation3d(0, 0, g.z_mm));
  const Mat6 crb = tob_pose_information(renderer, g.layout, cTg).inverse();
  // Into X_WG's axes; ^W T_C is exact in the simulator.
  const Mat6 J = state_jacobian_in_g(g.wTg);
  return {crb, J * crb * J.transpose()};
}

/// The estimator alone at a still camera: the converged static pose rendered with fresh noise each
/// frame, through the detector (tracking, as in the loop) and the rigid fit. Per frame, the spread of
/// each of the six pose parameters (about their mean: the bias is not noise) over the bound's. What
/// this leaves out of the loop's figures is the loop's own share: the camera moving, the mean of 10.
struct StillCamera {
  std::array<double, 6> sd{}, bound_sd{}, bias{};  // bias: the mean error (mm, rad)
  int frames = 0, failed = 0;
};

StillCamera still_camera(const std::string& config_file, const StaticGeometry& g, const PoseBoundUnitNoise& bound,
                         double sigma, int frames) {
  const Config c = Config::load(config_file);
  RenderOptions o = g.render;
  o.noise_sigma = sigma;
  const PsvsRenderer renderer{PsvsModel(g.psvs), o};
  TobDetector detector(c);
  RigidFitEstimator estimator(c);
  const Pose cTg(Eigen::Translation3d(0, 0, g.z_mm));
  const auto discs = tob_discs(g.layout, cTg);
  std::vector<Eigen::Matrix<double, 6, 1>> errors;
  cv::Mat image;
  StillCamera r;
  for (int f = 0; f < frames; ++f) {
    renderer.render(discs, image, static_cast<std::uint64_t>(f) + 1);
    const PoseResult p = estimator.estimate(detector.detect(image));
    if (!p.ok) { ++r.failed; continue; }
    const Pose delta = cTg.inverse() * p.cTg;  // the error in G's own frame, as moved_in_g() moves it
    const Eigen::AngleAxisd aa(delta.linear());
    Eigen::Matrix<double, 6, 1> e;
    e << delta.translation(), aa.angle() * aa.axis();
    errors.push_back(e);
  }
  r.frames = static_cast<int>(errors.size());
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& e : errors) mean += e / double(errors.size());
  for (int k = 0; k < 6; ++k) {
    r.bias[k] = mean[k];
    double ss = 0;
    for (const auto& e : errors) ss += (e[k] - mean[k]) * (e[k] - mean[k]);
    r.sd[k] = errors.size() > 1 ? std::sqrt(ss / double(errors.size() - 1)) : NAN;
    r.bound_sd[k] = std::sqrt(bound.param_cov(k, k) * (sigma * sigma + 1.0 / 12));
  }
  return r;
}

/// The bound's MAE per axis of a state vector (the mean of n frames) at image noise sigma.
report::AxisValues bound_mae(const PoseBoundUnitNoise& b, double sigma, int n) {
  report::AxisValues mae{};
  const double variance = sigma * sigma + 1.0 / 12;
  for (int a = 0; a < 6; ++a) mae[a] = std::sqrt(2 / kPi) * std::sqrt(b.state_cov(a, a) * variance / n);
  return mae;
}

/// The config text with the render section's noise_sigma replaced (exactly one such line must exist).
std::string with_noise_sigma(const std::string& text, double sigma, const std::string& file) {
  const std::regex key(R"((\n[ \t]+noise_sigma:[ \t]*)[-+0-9.eE]+)");
  auto matches = std::distance(std::sregex_iterator(text.begin(), text.end(), key), std::sregex_iterator());
  if (matches != 1)
    throw std::runtime_error(file + ": expected exactly one 'noise_sigma:' line (in render:), found " +
                             std::to_string(matches));
  std::smatch m;
  std::regex_search(text, m, key);
  std::ostringstream out;
  out << m.prefix() << m[1] << sigma << m.suffix();
  return out.str();
}

std::string fixed(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

constexpr int kStillFrames = 400;

int noise_sweep(const std::string& base_config, const std::string& out_dir, const std::vector<double>& sigmas) {
  std::ifstream in(base_config);
  if (!in) throw std::runtime_error("cannot read " + base_config);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::create_directories(out_dir);
  const StaticGeometry geometry = read_geometry(base_config);
  const report::PaperTable& paper = report::paper_table("static");

  struct Row {
    double sigma;
    report::AxisValues mae, me, sd;
    NoiseFloor floor;
    report::AxisValues bound;  // Cramer-Rao MAE of a state vector
    std::uint64_t samples, lost_cycles;
  };
  std::fprintf(stderr, "Cramer-Rao bound: differentiating the rendered image at the static pose ...\n");
  const PoseBoundUnitNoise bound = pose_bound(geometry);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    const double sigma = sigmas[i];
    const std::string dir = out_dir + "/sigma_" + fixed(sigma, 2);
    fs::create_directories(dir);
    // The derived config goes next to the base one's outputs; sim_static.yaml has no relative paths.
    const std::string config = dir + "/config.yaml";
    std::ofstream(config) << "# " << base_config << " with render.noise_sigma = " << sigma
                          << " (written by bench_simulation --noise-sweep)\n"
                          << with_noise_sigma(text, sigma, base_config);
    std::fprintf(stderr, "[%zu/%zu] sigma %.2f: humanpt run --config %s --out %s ...", i + 1, sigmas.size(), sigma,
                 config.c_str(), dir.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = run_quiet(config, dir);
    if (!s.score.table.has_value()) throw std::runtime_error("sigma " + fixed(sigma, 2) + ": the run recorded no scored sample");
    std::fprintf(stderr, " %llu samples, %llu lost cycles, %.1f s\n", static_cast<unsigned long long>(s.samples),
                 static_cast<unsigned long long>(s.tracking.lost_cycles),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    rows.push_back({sigma, s.score.table->mae, s.score.table->me, s.score.table->sd, noise_floor(geometry, sigma),
                    bound_mae(bound, sigma, geometry.record_every), s.samples, s.tracking.lost_cycles});
  }

  // Table: measured MAE per axis, the analytic MAE for the angles, and which columns beat the paper.
  std::printf("static experiment, MAE of X_WG (mm, deg) vs render.noise_sigma; paper: Table 1; "
              "'<' = better than the paper\n\n");
  std::printf("| sigma | x | y | z | yaw | pitch | roll | analytic (mean) yaw | pitch | roll | beaten |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %.2f |", r.sigma);
    int beaten = 0;
    for (int a = 0; a < 6; ++a) {
      const bool better = r.mae[a] < paper.mae[a];
      beaten += better;
      std::printf(" %s%s |", fixed(r.mae[a]).c_str(), better ? " <" : "");
    }
    for (int a = 3; a < 6; ++a) std::printf(" %s |", fixed(r.floor.mae_recorded[a]).c_str());
    std::printf(" %d/6 |\n", beaten);
  }
  std::printf("| paper |");
  for (int a = 0; a < 6; ++a) std::printf(" %s |", fixed(paper.mae[a]).c_str());
  std::printf(" | | | |\n\n");

  // Per column: the largest swept sigma from which down every swept sigma beats the paper.
  std::printf("beaten up to sigma:");
  double all_up_to = -1;
  bool all_so_far = true;
  for (int a = 0; a < 6; ++a) {
    double up_to = -1;
    for (const Row& r : rows) {  // sigmas in increasing order
      if (r.mae[a] < paper.mae[a]) up_to = r.sigma;
      else break;
    }
    std::printf("  %s %s", report::kAxisNames[a], up_to >= 0 ? fixed(up_to, 2).c_str() : "none");
  }
  for (const Row& r : rows) {
    bool all = true;
    for (int a = 0; a < 6; ++a) all = all && r.mae[a] < paper.mae[a];
    if (all && all_so_far) all_up_to = r.sigma;
    all_so_far = all_so_far && all;
  }
  if (all_up_to >= 0)
    std::printf("\nevery column of Table 1 beaten at every swept sigma up to %s\n\n", fixed(all_up_to, 2).c_str());
  else
    std::printf("\nno swept sigma beats every column of Table 1 (the smallest, %s, does not; see the table)\n\n",
                fixed(rows.front().sigma, 2).c_str());

  // The angles split into bias (ME) and spread (SD): the analytic floor predicts the SD only.
  const double mean_of_n = std::sqrt(static_cast<double>(geometry.record_every));
  std::printf("angles, deg: measured ME and SD of the recorded vectors vs the analytic SD of the grey-weighted mean (noise only)\n\n");
  std::printf("| sigma | ME yaw | ME pitch | ME roll | SD yaw | SD pitch | SD roll | analytic SD yaw | analytic SD pitch | analytic SD roll |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %.2f |", r.sigma);
    for (int a = 3; a < 6; ++a) std::printf(" %s |", fixed(r.me[a]).c_str());
    for (int a = 3; a < 6; ++a) std::printf(" %s |", fixed(r.sd[a]).c_str());
    for (int a = 3; a < 6; ++a) std::printf(" %s |", fixed(r.floor.sd_per_cycle[a] / mean_of_n).c_str());
    std::printf("\n");
  }
  std::printf("\n");

  std::printf("analytic noise floor per cycle (disc %.1f px across, contrast %.0f grey, z %.0f mm, f %.0f px, "
              "b %.0f mm; mean of %d cycles per state vector):\n",
              2 * geometry.psvs.au * 0.5 * geometry.layout.source_diameter_mm / geometry.z_mm, geometry.source_grey,
              geometry.z_mm, geometry.psvs.au, geometry.psvs.b_mm, geometry.record_every);
  std::printf("| sigma | centroid px | disparity px | depth mm | lateral mm | yaw deg | pitch deg | roll deg |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %.2f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", r.sigma, r.floor.centroid_px,
                r.floor.disparity_px, r.floor.depth_mm, r.floor.lateral_mm, r.floor.sd_per_cycle[3],
                r.floor.sd_per_cycle[4], r.floor.sd_per_cycle[5]);
  std::printf("(SD per cycle; the analytic MAE columns above are sqrt(2/pi) SD / sqrt(%d))\n", geometry.record_every);

  // The bound: what no estimator reading the same n frames per vector can beat.
  std::printf("\nCramer-Rao bound: the lowest MAE (mm, deg) any estimator could reach from the same %d frames per "
              "state vector (pixel noise sigma^2 + 1/12 of the rounding; Gaussian, minimax), measured / bound, and "
              "the frames per vector the bound needs to reach the paper's MAE\n\n",
              geometry.record_every);
  std::printf("| sigma | x | y | z | yaw | pitch | roll | ours / bound: yaw | pitch | roll | frames for paper: yaw | pitch | roll |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %.2f |", r.sigma);
    for (int a = 0; a < 6; ++a) std::printf(" %s |", fixed(r.bound[a], 5).c_str());
    for (int a = 3; a < 6; ++a) std::printf(" %.1f |", r.mae[a] / r.bound[a]);
    for (int a = 3; a < 6; ++a) {
      const double ratio = r.bound[a] / paper.mae[a];
      std::printf(" %.0f |", std::max(1.0, std::ceil(geometry.record_every * ratio * ratio)));
    }
    std::printf("\n");
  }

  // The estimator's own efficiency, without the loop.
  std::printf("\nthe detector and the rigid fit at a still camera (the static pose, %d frames per sigma, fresh noise "
              "each): per-frame SD of the pose in G's own axes over the Cramer-Rao bound's SD (1.0 = efficient)\n\n",
              kStillFrames);
  std::printf("| sigma | t_u | t_v | t_w (depth) | r_u (tilt) | r_v (tilt) | r_w (turn) | frames | bias t_u t_v t_w (um) | bias r_u r_v r_w (mdeg) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::fprintf(stderr, "still camera, sigma %.2f ...\n", r.sigma);
    const StillCamera sc = still_camera(base_config, geometry, bound, r.sigma, kStillFrames);
    std::printf("| %.2f |", r.sigma);
    for (int k = 0; k < 6; ++k) std::printf(" %.2f |", sc.sd[k] / sc.bound_sd[k]);
    std::printf(" %d (%d failed) | %.2f %.2f %.2f | %.2f %.2f %.2f |\n", sc.frames, sc.failed, 1e3 * sc.bias[0],
                1e3 * sc.bias[1], 1e3 * sc.bias[2], 1e3 * rad2deg(sc.bias[3]), 1e3 * rad2deg(sc.bias[4]),
                1e3 * rad2deg(sc.bias[5]));
  }

  // CSV and plot.
  // CSV: units in every column name (pandas and numpy read it with default arguments), written
  // atomically; the columns are described in its sidecar.
  const std::string csv = out_dir + "/noise_sweep.csv";
  static const char* kUnit[6] = {"mm", "mm", "mm", "deg", "deg", "deg"};
  report::CsvDescription d;
  d.what = "the static experiment at each image noise sigma: recorded state vectors against the simulator's truth";
  d.frame = "W (the cell's world frame); errors of the TOB frame G";
  std::vector<std::string> names{"sigma_grey"};
  d.columns.emplace_back("sigma_grey", "render.noise_sigma, standard deviation of the pixel noise, grey levels");
  const std::pair<const char*, const char*> groups[] = {
      {"mae_", "measured mean absolute error"}, {"me_", "measured mean error (bias)"},
      {"sd_", "measured standard deviation"}, {"analytic_mae_", "analytic MAE of the grey-weighted mean (noise only)"},
      {"bound_mae_", "Cramer-Rao bound of the MAE"}, {"paper_mae_", "the paper's Table 1 MAE"}};
  for (const auto& [prefix, what] : groups)
    for (int a = 0; a < 6; ++a) {
      const std::string n = std::string(prefix) + report::kAxisNames[a] + "_" + kUnit[a];
      names.push_back(n);
      d.columns.emplace_back(n, std::string(what) + " of " + report::kAxisNames[a] + ", " + kUnit[a]);
    }
  for (const auto& [n, what] : std::vector<std::pair<std::string, std::string>>{
           {"centroid_px", "analytic SD of a blob centre per cycle, px"},
           {"depth_mm", "analytic SD of the depth per cycle, mm"},
           {"samples", "recorded state vectors"},
           {"lost_cycles", "cycles without a TOB pose"}}) {
    names.push_back(n);
    d.columns.emplace_back(n, what);
  }
  std::ostringstream c;
  c.precision(9);
  for (std::size_t i = 0; i < names.size(); ++i) c << (i ? "," : "") << names[i];
  c << '\n';
  for (const Row& r : rows) {
    c << r.sigma;
    for (double v : r.mae) c << ',' << v;
    for (double v : r.me) c << ',' << v;
    for (double v : r.sd) c << ',' << v;
    for (double v : r.floor.mae_recorded) c << ',' << v;
    for (double v : r.bound) c << ',' << v;
    for (double v : paper.mae) c << ',' << v;
    c << ',' << r.floor.centroid_px << ',' << r.floor.depth_mm << ',' << r.samples << ',' << r.lost_cycles << '\n';
  }
  report::write_csv_sidecar(csv, d);
  write_file_atomic(csv, c.str());
  std::vector<report::LinePlot> panels;
  std::vector<double> x;
  for (const Row& r : rows) x.push_back(r.sigma);
  for (int a = 3; a < 6; ++a) {
    std::vector<double> measured, analytic, lowest;
    for (const Row& r : rows)
      measured.push_back(r.mae[a]), analytic.push_back(r.floor.mae_recorded[a]), lowest.push_back(r.bound[a]);
    report::LinePlot p(std::string(report::kAxisNames[a]) + " MAE", "image noise sigma (grey)", "MAE (deg)");
    report::Series m{x, measured, report::palette::kBlue, "measured", report::SeriesStyle::kLineAndMarkers};
    p.add(m);
    p.add_line(x, analytic, report::palette::kOrange, "analytic, grey-weighted mean");
    p.add_line(x, lowest, report::palette::kGreen, "Cramer-Rao bound");
    p.add_line({x.front(), x.back()}, {paper.mae[a], paper.mae[a]}, report::palette::kGrey, "paper Table 1");
    panels.push_back(p);
  }
  const std::string png = out_dir + "/noise_sweep_angles.png";
  report::save_panels(panels, 3, png, 1500, 520, "static experiment: angle MAE vs image noise (noise_sweep.csv)");
  std::printf("\nwrote %s, %s\n", csv.c_str(), png.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Speed of the simulated cell (default), or the static experiment's noise sweep (--noise-sweep)"};
  std::string configs = "configs";
  bool sweep = false;
  std::string out = "results/noise_sweep";
  std::vector<double> sigmas{0, 0.25, 0.5, 1, 2};  // 0: what is left without noise
  app.add_option("configs", configs, "folder with sim_static.yaml, sim_circle.yaml, sim_trapezium.yaml");
  app.add_flag("--noise-sweep", sweep, "run the static experiment at each --sigmas and compare with Table 1");
  app.add_option("--out", out, "noise sweep: output folder (runs, noise_sweep.csv, noise_sweep_angles.png)");
  app.add_option("--sigmas", sigmas, "noise sweep: render.noise_sigma values, increasing")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors are 2 (docs/cli.md), not CLI11's codes
  }
  try {
    if (!sweep) return speed_table(configs);
    for (std::size_t i = 1; i < sigmas.size(); ++i)
      if (!(sigmas[i] > sigmas[i - 1])) throw std::invalid_argument("--sigmas must be increasing");
    if (sigmas.empty()) throw std::invalid_argument("--sigmas is empty");
    return noise_sweep(configs + "/sim_static.yaml", out, sigmas);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_simulation: %s\n", e.what());
    return 1;
  }
}
