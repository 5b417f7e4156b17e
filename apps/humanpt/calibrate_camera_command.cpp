// humanpt calibrate-camera: Zhang's calibration of the real camera from board images (chessboard, circle
// grid, or the paper's square grid), with the report, the OpenCV and ViSP camera files and the plots.
//   humanpt calibrate-camera --board chessboard --cols 9 --rows 6 --square-mm 25 --out DIR IMAGES...
// Exit 0 calibrated, 3 too few usable views, 2 bad arguments (InputError, caught in main).
#include "board_options.hpp"
#include "commands.hpp"

#include <humanpt/log.hpp>
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/plots.hpp>
#include <humanpt/camera_calibration/through_lens.hpp>
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/errors.hpp>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace humanpt::cli {
namespace {

struct CameraCalibrationArgs {
  BoardWords board;
  std::string out_dir;
  std::vector<std::string> images;
  int lens_passes = 2;
};

// The report's last paragraph: what the detection passes through the lens changed.
std::string lens_pass_text(const calib::LensPassSummary& s) {
  std::string t = "\nDetection through the lens: " + std::to_string(s.passes) + " pass(es) after the first calibration";
  char buf[160];
  for (std::size_t i = 0; i < s.change_px.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s pass %zu moved the model by at most %.4f px over the image", i ? ";" : ":", i + 1, s.change_px[i]);
    t += buf;
  }
  if (s.passes) {
    std::snprintf(buf, sizeof buf, ". First calibration: RMS %.4f px, fx %.3f fy %.3f cx %.3f cy %.3f px", s.first.rms_px,
                  s.first.camera.fx, s.first.camera.fy, s.first.camera.cx, s.first.camera.cy);
    t += buf;
    if (s.kept_first) t += "; " + std::to_string(s.kept_first) + " view(s) not found through the lens kept their first corners";
    if (s.found_again) t += "; " + std::to_string(s.found_again) + " view(s) found only through the lens";
  }
  return t + ".\n";
}

int run_calibrate_camera(const CameraCalibrationArgs& a) {
  const calib::BoardSpec board = board_spec(a.board, "calibrate-camera");
  if (a.out_dir.empty()) throw InputError("calibrate-camera: --out DIR is required");
  if (a.images.empty()) throw InputError("calibrate-camera: no IMAGES given");

  cv::Size size;
  if (a.lens_passes < 0 || a.lens_passes > 10) throw InputError("calibrate-camera: --lens-passes: expected 0 to 10");
  std::vector<calib::ViewObservation> views = calib::detect_in_images(a.images, board, size);
  int found = 0;
  for (const auto& v : views) {
    if (!v.problem.empty()) logging::writef(logging::Level::Warn, "calibrate-camera: %s: %s (skipped)", v.name.c_str(), v.problem.c_str());
    else ++found;
  }
  std::printf("calibrate-camera: board found in %d of %zu images\n", found, views.size());

  calib::CalibrationResult r;
  calib::LensPassSummary passes;
  try {
    // Detect again on the images remapped through the first calibration's lens (through_lens.hpp): the
    // straight-edge fits are biased outward on edges the lens bends.
    calib::LensPassOptions lp;
    lp.max_passes = a.lens_passes;
    r = calib::calibrate_camera_through_lens(views, calib::image_files(views), board, size.area() ? size : cv::Size(1, 1),
                                             {}, lp, &passes);
  } catch (const calib::TooFewViews& e) {
    logging::writef(logging::Level::Error, "calibrate-camera: too few usable views: %s", e.what());
    return 3;
  }
  const calib::CrossValidation xv = calib::cross_validate(views, r, size);
  const calib::VispModels visp = calib::fit_visp_models(r.camera);
  const std::string report = calib::calibration_report(r, xv, visp, board, {}) + lens_pass_text(passes);

  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) throw std::runtime_error(a.out_dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::string dir = a.out_dir + "/";
  auto wrote = [](const std::string& f) { std::printf("wrote %s\n", f.c_str()); };
  calib::write_opencv_camera(dir + "camera.yaml", r, board), wrote(dir + "camera.yaml");
  calib::write_visp_camera(dir + "camera.xml", r.camera, visp), wrote(dir + "camera.xml");
  calib::write_file_atomic(dir + "report.txt", report), wrote(dir + "report.txt");
  calib::plot_view_rms(dir + "view_rms.png", r), wrote(dir + "view_rms.png");
  calib::plot_residuals(dir + "residuals.png", r), wrote(dir + "residuals.png");
  calib::plot_distortion(dir + "distortion.png", r.camera), wrote(dir + "distortion.png");
  calib::plot_projection_uncertainty(dir + "uncertainty.png", r), wrote(dir + "uncertainty.png");

  std::printf("calibrated from %d views: fx %.3f +- %.3f  fy %.3f +- %.3f  cx %.3f +- %.3f  cy %.3f +- %.3f px\n",
              r.used_views(), r.camera.fx, r.sd[0], r.camera.fy, r.sd[1], r.camera.cx, r.sd[2], r.camera.cy, r.sd[3]);
  std::printf("  distortion k1 k2 p1 p2 k3: %.6f %.6f %.6f %.6f %.6f\n", r.camera.dist[0], r.camera.dist[1],
              r.camera.dist[2], r.camera.dist[3], r.camera.dist[4]);
  if (passes.passes)
    std::printf("  %d detection pass(es) through the lens: RMS %.4f px before, the model moved by at most %.4f px\n",
                passes.passes, passes.first.rms_px, passes.change_px.front());
  const calib::ProjectionUncertainty pu = calib::projection_uncertainty(r.camera, r.covariance);
  std::printf("  projection uncertainty over the image: median %.3f px, largest %.3f px at (%.0f, %.0f)\n", pu.median_px,
              pu.max_px, pu.worst_px.x, pu.worst_px.y);
  std::printf("  RMS %.4f px", r.rms_px);
  if (xv.done)
    std::printf("; cross-validation: halves differ by at most %.3f px over the image (%.3f px after the best rotation)",
                xv.max_difference_px, xv.max_difference_rotated_px);
  else std::printf("; cross-validation not done: %s", xv.reason.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace

void add_calibrate_camera_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CameraCalibrationArgs>();
  CLI::App* sub = app.add_subcommand("calibrate-camera", "Calibrate the camera (Zhang) from board images");
  add_board_options(*sub, args->board);
  sub->add_option("--out", args->out_dir, "output folder: camera.yaml, camera.xml, report.txt, PNG plots");
  sub->add_option("--lens-passes", args->lens_passes,
                  "detection passes on the images remapped through the calibrated lens, then calibrated again (0: none)");
  sub->add_option("images", args->images, "board images (any format OpenCV reads)");
  sub->allow_extras();  // unknown options become exit 2 with their name, below
  sub->callback([args, sub, &exit_code] {
    const auto extra = sub->remaining();
    if (!extra.empty()) throw InputError("calibrate-camera: unknown argument '" + extra.front() + "'");
    exit_code = run_calibrate_camera(*args);
  });
}

}  // namespace humanpt::cli
