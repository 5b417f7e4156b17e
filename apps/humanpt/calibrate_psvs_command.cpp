// humanpt calibrate-psvs: the PSVS's two virtual cameras from board views taken with one light path covered,
// then the other (the complex image of a board is unusable), and humanpt check-mirrors: the paper's mirror
// alignment check from such a calibration.
//   humanpt calibrate-psvs --board ... --right IMAGES... --left IMAGES... --out DIR
//   humanpt check-mirrors --from DIR [--distance-mm 600] [--row-tolerance-px 2.5]
//   humanpt check-mirrors --config F [--frames N] [IMAGES...]   (live, from the TOB: check_mirrors_live.cpp)
// calibrate-psvs exits 0 / 3 (too few usable views or pairs) / 2 (bad arguments); check-mirrors exits 0 when
// the parallel model holds, 1 when it does not, 2 for bad arguments or unreadable files (3: live, no TOB seen).
#include "board_options.hpp"
#include "check_mirrors_live.hpp"
#include "commands.hpp"

#include <humanpt/log.hpp>
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/plots.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/camera_calibration/psvs_uncertainty.hpp>
#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/camera_calibration/through_lens.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace humanpt::cli {
namespace {

struct PsvsArgs {
  BoardWords board;
  std::string out_dir;
  std::vector<std::string> right, left;
  double thickness_mm = 1.0, refraction_index = 1.5, omega1_deg = 45.0;
  double distance_mm = 600, row_tolerance_px = 2.5;
  // Off by default: on rendered PSVS pairs the pass made the TOB triangulation worse (docs/calibration.md,
  // "Not done (issue 12)"): each view's own lens estimate, extrapolated from boards in the image's middle,
  // bends the remapped edges instead of straightening them.
  int lens_passes = 0;
};

void print_check(const calib::MirrorCheck& m) {
  std::printf("mirrors: rotation between the virtual cameras %.4f %.4f %.4f deg (about x y z)\n", m.rx_deg, m.ry_deg,
              m.rz_deg);
  std::printf("  vertical disparity at %.0f mm: %.3f px (tolerance %.2f px): parallel-camera model (eq. 2-6) %s\n",
              m.working_distance_mm, m.vertical_disparity_px, m.tolerance_px,
              m.parallel_model_holds ? "holds" : "does NOT hold: align the mirrors");
  if (!m.parallel_model_holds &&
      std::sqrt(m.rx_deg * m.rx_deg + m.ry_deg * m.ry_deg + m.rz_deg * m.rz_deg) > PsvsParams::kMaxLeftRotationDeg)
    std::printf("  the turn is more than psvs.left_rotation_deg's %g deg: run and detect refuse such a psvs.yaml; align the\n"
                "  mirrors and calibrate again\n", PsvsParams::kMaxLeftRotationDeg);
  else if (!m.parallel_model_holds)
    std::printf("  until then: psvs.left_rotation_deg: [%.4f, %.4f, %.4f] (calibrate-psvs writes it into psvs.yaml) makes\n"
                "  the detector and the pose use the measured rotation (a general two-view model)\n", -m.rx_deg, -m.ry_deg,
                -m.rz_deg);
}

void check_positive(const char* option, double v) {
  if (!(std::isfinite(v) && v > 0)) throw InputError(std::string(option) + ": expected a positive number");
}

int run_calibrate_psvs(const PsvsArgs& a) {
  const calib::BoardSpec board = board_spec(a.board, "calibrate-psvs");
  if (a.out_dir.empty()) throw InputError("calibrate-psvs: --out DIR is required");
  if (a.right.empty() || a.left.empty()) throw InputError("calibrate-psvs: --right IMAGES... and --left IMAGES... are required");
  if (a.right.size() != a.left.size())
    throw InputError("calibrate-psvs: " + std::to_string(a.right.size()) + " --right images but " +
                     std::to_string(a.left.size()) + " --left images (the n-th of each shows the same board pose)");
  check_positive("--thickness-mm", a.thickness_mm);
  check_positive("--distance-mm", a.distance_mm);
  check_positive("--row-tolerance-px", a.row_tolerance_px);
  if (!(a.refraction_index >= 1.0)) throw InputError("--refraction-index: expected >= 1");
  if (!(a.omega1_deg > 0 && a.omega1_deg < 90)) throw InputError("--omega1-deg: expected 0 to 90 deg");

  if (a.lens_passes < 0 || a.lens_passes > 10) throw InputError("calibrate-psvs: --lens-passes: expected 0 to 10");
  cv::Size size_r, size_l;
  auto right = calib::detect_in_images(a.right, board, size_r);
  auto left = calib::detect_in_images(a.left, board, size_l);
  for (const auto* set : {&right, &left})
    for (const auto& v : *set)
      if (!v.problem.empty()) logging::writef(logging::Level::Warn, "calibrate-psvs: %s: %s (skipped)", v.name.c_str(), v.problem.c_str());
  if (size_r.area() && size_l.area() && size_r != size_l)
    throw InputError("calibrate-psvs: the right and left images differ in size (one camera takes both)");
  calib::StereoResult s;
  calib::LensPassSummary passes;
  try {
    // With --lens-passes: each view detected again through its virtual camera's lens as calibrated (through_lens.hpp).
    calib::LensPassOptions lp;
    lp.max_passes = a.lens_passes;
    s = calib::calibrate_stereo_through_lens(right, left, calib::image_files(right), calib::image_files(left), board,
                                             size_r.area() ? size_r : cv::Size(1, 1), {}, lp, &passes);
  } catch (const calib::TooFewViews& e) {
    logging::writef(logging::Level::Error, "calibrate-psvs: too few usable views: %s", e.what());
    return 3;
  }
  const calib::MirrorCheck check =
      calib::check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, a.distance_mm, a.row_tolerance_px);
  calib::SplitterSpec sp;
  sp.thickness_mm = a.thickness_mm, sp.refraction_index = a.refraction_index, sp.omega1_deg = a.omega1_deg;

  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) throw std::runtime_error(a.out_dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::string dir = a.out_dir + "/";
  auto wrote = [](const std::string& f) { std::printf("wrote %s\n", f.c_str()); };
  const std::string psvs_text = calib::psvs_yaml(s, sp, check);
  calib::write_file_atomic(dir + "psvs.yaml", psvs_text), wrote(dir + "psvs.yaml");
  calib::write_opencv_stereo(dir + "intrinsics.yml", dir + "extrinsics.yml", s);
  wrote(dir + "intrinsics.yml"), wrote(dir + "extrinsics.yml");
  const calib::CrossValidation none{false, "not run for the PSVS views"};
  std::string report = "RIGHT virtual camera (virtual camera 1)\n\n" +
                       calib::calibration_report(s.right, none, calib::fit_visp_models(s.right.camera), board, {},
                                                 "right_uncertainty.png") +
                       "\n\nLEFT virtual camera (virtual camera 2)\n\n" +
                       calib::calibration_report(s.left, none, calib::fit_visp_models(s.left.camera), board, {},
                                                 "left_uncertainty.png");
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "\n\nRelative pose (X_left = R X_right + T) from %d pairs, RMS %.4f px\n  T = (%.4f, %.4f, %.4f) mm, SD "
                "(%.4f, %.4f, %.4f)\n  rotation %.4f %.4f %.4f deg about x y z, SD (%.4f, %.4f, %.4f)\n",
                s.pairs, s.rms_px, s.T_mm[0], s.T_mm[1], s.T_mm[2], s.sd[3], s.sd[4], s.sd[5], check.rx_deg,
                check.ry_deg, check.rz_deg, s.sd[0], s.sd[1], s.sd[2]);
  report += buf;
  // What the fit's uncertainty costs a TOB point at the working distance, in the model psvs.yaml holds.
  calib::TriangulationUncertainty tu;
  try {
    tu = calib::psvs_triangulation_uncertainty(
        PsvsParams::from_config(Config::from_string(psvs_text, dir + "psvs.yaml").section("psvs")), s.psvs.covariance,
        a.distance_mm);
  } catch (const std::exception& e) {  // a rig the model refuses (mirrors far out): the rest of the report still
    tu.reason = e.what();
  }
  std::string tob_line;
  if (tu.computed) {
    std::string centre = "the right view's centre not seen by both views";
    if (tu.centre_ok) {
      std::snprintf(buf, sizeof buf, "%.4f mm at the right view's centre (sideways %.4f, along the axis %.4f)", tu.centre_mm,
                    tu.centre_lateral_mm, tu.centre_depth_mm);
      centre = buf;
    }
    std::snprintf(buf, sizeof buf,
                  "\nTOB triangulation at z = %.0f mm in C (--distance-mm; PSVS_MODEL.md's frame, the right camera b/2 behind"
                  " it): the calibration's uncertainty moves a point triangulated from exact blob centres by\n  %.4f mm RMS "
                  "(median over %d points of the field both views see), %.4f mm largest; %s;\n"
                  "  after the best rigid motion of the camera frame (what a hand-eye calibration through this model "
                  "absorbs) %.4f mm median, %.4f mm largest\n"
                  "  blob-centre noise alone (a perfect calibration) and the expected RMS error with this calibration over "
                  "that, as it is and after the rigid motion:\n",
                  tu.depth_mm, tu.median_mm, tu.points, tu.largest_mm, centre.c_str(), tu.rigid_median_mm, tu.rigid_largest_mm);
    report += buf;
    for (const auto& r : tu.ratios) {
      std::snprintf(buf, sizeof buf, "    %.2f px: %.4f mm, x %.2f, x %.2f\n", r.blob_sigma_px, r.noise_median_mm, r.ratio,
                    r.ratio_rigid);
      report += buf;
    }
    report += "  The two add: where the ratio is well above 1 at the detector's blob noise, more board pairs (tilted, over "
              "the whole field) pay; the hand-eye calibration absorbs the sideways part (a turn of the camera frame).\n";
    std::snprintf(buf, sizeof buf, "  TOB point at %.0f mm: %.4f mm RMS from the calibration (median over the field); expected error",
                  tu.depth_mm, tu.median_mm);
    tob_line = buf;
    for (size_t k = 0; k < tu.ratios.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s x %.2f at %.2f px", k ? "," : "", tu.ratios[k].ratio, tu.ratios[k].blob_sigma_px);
      tob_line += buf;
    }
    tob_line += " of blob noise against a perfect calibration\n";
  } else {
    report += "\nTOB triangulation: not computed (" + tu.reason + ")\n";
  }
  if (passes.passes) {
    std::snprintf(buf, sizeof buf, "\nDetection through the lens: %d pass(es) after the first calibration, the last moved either "
                  "camera by at most %.4f px over the image\n", passes.passes, passes.change_px.back());
    report += buf;
  }
  calib::write_file_atomic(dir + "report.txt", report), wrote(dir + "report.txt");
  // Each virtual camera's residuals and projection uncertainty (report.txt's sections), as calibrate-camera's.
  for (const auto& [side, r] : {std::pair<const char*, const calib::CalibrationResult*>{"right", &s.right}, {"left", &s.left}}) {
    const std::string res = dir + side + "_residuals.png", unc = dir + side + "_uncertainty.png";
    calib::plot_residuals(res, *r), wrote(res);
    calib::plot_projection_uncertainty(unc, *r), wrote(unc);
  }
  std::printf("PSVS from %d pairs: au %.3f av %.3f (left %.3f %.3f), u0R %.3f v0R %.3f u0L %.3f v0L %.3f px\n", s.pairs,
              s.right.camera.fx, s.right.camera.fy, s.left.camera.fx, s.left.camera.fy, s.right.camera.cx,
              s.right.camera.cy, s.left.camera.cx, s.left.camera.cy);
  std::printf("  T = (%.4f, %.4f, %.4f) mm: b + m = %.4f mm, l = %.4f mm\n", s.T_mm[0], s.T_mm[1], s.T_mm[2], s.T_mm[0],
              -s.T_mm[2]);
  std::fputs(tob_line.c_str(), stdout);
  print_check(check);
  return 0;
}

int run_check_mirrors(const std::string& from, double distance_mm, double tol_px) {
  if (from.empty())
    throw InputError("check-mirrors: --from DIR (a calibrate-psvs output folder) or --config F (live) is required");
  check_positive("--distance-mm", distance_mm);
  check_positive("--row-tolerance-px", tol_px);
  calib::StereoResult s;
  try {
    s = calib::read_opencv_stereo(from + "/intrinsics.yml", from + "/extrinsics.yml");
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("check-mirrors: ") + e.what());
  }
  const calib::MirrorCheck m = calib::check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, distance_mm, tol_px);
  print_check(m);
  return m.parallel_model_holds ? 0 : 1;
}

}  // namespace

void add_calibrate_psvs_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<PsvsArgs>();
  CLI::App* sub = app.add_subcommand("calibrate-psvs", "Calibrate the PSVS's two virtual cameras from board images");
  add_board_options(*sub, a->board);
  sub->add_option("--right", a->right, "images through the right path (left path covered)");
  sub->add_option("--left", a->left, "images through the left path, the n-th with the board where the n-th right had it");
  sub->add_option("--thickness-mm", a->thickness_mm, "beam splitter thickness d (eq. 5-6), mm");
  sub->add_option("--refraction-index", a->refraction_index, "beam splitter glass n");
  sub->add_option("--omega1-deg", a->omega1_deg, "angle of the optical axis with the mirror plane, deg");
  sub->add_option("--distance-mm", a->distance_mm, "working distance of the mirror check, mm");
  sub->add_option("--row-tolerance-px", a->row_tolerance_px, "detector.row_tolerance_px for the mirror check");
  sub->add_option("--out", a->out_dir, "output folder: psvs.yaml, intrinsics.yml, extrinsics.yml, report.txt");
  sub->add_option("--lens-passes", a->lens_passes,
                  "detection passes on the images remapped through each calibrated view's lens, then calibrated again "
                  "(default 0: measured worse on rendered PSVS pairs)");
  sub->allow_extras();
  sub->callback([a, sub, &exit_code] {
    if (!sub->remaining().empty()) throw InputError("calibrate-psvs: unknown argument '" + sub->remaining().front() + "'");
    exit_code = run_calibrate_psvs(*a);
  });
}

void add_check_mirrors_command(CLI::App& app, int& exit_code) {
  auto from = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto frames = std::make_shared<int>(1000000);
  auto distance = std::make_shared<double>(600.0);
  auto tol = std::make_shared<double>(2.5);
  CLI::App* sub = app.add_subcommand("check-mirrors", "The mirror alignment check, from a calibrate-psvs folder or "
                                                      "live from the TOB in the camera's images");
  sub->add_option("--from", *from, "calibrate-psvs output folder (intrinsics.yml, extrinsics.yml)");
  sub->add_option("--config", *config, "live: a run config (psvs, tob, image_source, feature_detector)");
  sub->add_option("--frames", *frames, "live: stop after this many frames (default: until Ctrl-C or the end)");
  auto images = std::make_shared<std::vector<std::string>>();
  sub->add_option("images", *images, "live: complex image files or folders instead of the config's image source");
  sub->add_option("--distance-mm", *distance, "working distance, mm");
  sub->add_option("--row-tolerance-px", *tol, "detector.row_tolerance_px");
  sub->allow_extras();
  sub->callback([from, config, frames, images, distance, tol, sub, &exit_code] {
    if (!sub->remaining().empty()) throw InputError("check-mirrors: unknown argument '" + sub->remaining().front() + "'");
    if (!from->empty() && !config->empty()) throw InputError("check-mirrors: give --from DIR or --config F, not both");
    if (config->empty() && !images->empty()) throw InputError("check-mirrors: images need --config F (the live check)");
    if (!config->empty()) {
      check_positive("--distance-mm", *distance);
      check_positive("--row-tolerance-px", *tol);
      exit_code = run_check_mirrors_live(*config, *images, *frames, *distance, *tol, &print_check);
      return;
    }
    exit_code = run_check_mirrors(*from, *distance, *tol);
  });
}

}  // namespace humanpt::cli
