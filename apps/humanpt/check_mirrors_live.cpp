// humanpt check-mirrors --config F: the mirror alignment check live, from the TOB in the complex image (no
// board, no covered light path). Every frame: the left virtual camera's turn measured from the six blobs
// (calib::estimate_mirror_rotation), the vertical disparity it causes at the working distance and whether the
// parallel model holds; at the end the mean over the frames. A technician turns a mirror screw and watches
// the figures fall. Ctrl-C ends it like the last frame.
#include "check_mirrors_live.hpp"
#include "image_args.hpp"

#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/camera_calibration/tob_mirror_check.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/session/safety.hpp>

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace humanpt::cli {
namespace {

// The figures of the --from check for a left camera turned by `deg` (psvs.left_rotation_deg's convention).
calib::MirrorCheck check_of(const PsvsModel& model, const Vec3& deg, double distance_mm, double tol_px) {
  const PsvsParams& p = model.params();
  calib::CameraModel right, left;
  right.width = left.width = p.image_width, right.height = left.height = p.image_height;
  right.fx = p.au, right.fy = p.av, right.cx = p.u0R, right.cy = p.v0R;
  left.fx = model.au_left(), left.fy = model.av_left(), left.cx = p.u0L, left.cy = p.v0L;
  // X_left = R X_right + T with the right camera's axes those of C: R = A^T, T = A^T (O1 - O2).
  const Mat3 At = rotation_from_vector(deg2rad(1.0) * deg).transpose();
  const Vec3 T = At * (model.right_centre() - model.left_centre());
  cv::Matx33d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = At(i, j);
  return calib::check_mirrors(right, left, R, cv::Vec3d(T.x(), T.y(), T.z()), distance_mm, tol_px);
}

}  // namespace

int run_check_mirrors_live(const std::string& config_path, const std::vector<std::string>& images, int frames,
                           double distance_mm, double tol_px, void (*print_check)(const calib::MirrorCheck&)) {
  if (frames < 1) throw InputError("check-mirrors: --frames: expected a positive count, got " + std::to_string(frames));
  const Config config = Config::load(config_path);
  check_sections(config);
  const PsvsModel model(PsvsParams::from_config(config.section("psvs")));
  const TobLayout layout = TobLayout::from_config(config.section("tob"));
  const PluginSet plugins(config);
  auto source = images.empty() ? plugins.image_source() : plugins.image_source(files_config(config, expand_images(images)));
  auto detector = plugins.feature_detector();
  const SignalScope signals;

  std::printf("check-mirrors: the TOB in %s's images, %d frames at most (Ctrl-C ends); the left virtual camera's "
              "turn about x y z (deg), as psvs.left_rotation_deg\n", config_path.c_str(), frames);
  std::vector<Vec3> got;
  Vec3 last = Vec3::Zero();
  int frame_no = 0;
  Frame frame;
  while (frame_no < frames && SignalScope::received() == 0) {
    const GrabStatus st = source->grab(frame);
    if (st == GrabStatus::EndOfStream) break;
    if (st == GrabStatus::Error) throw InputError("check-mirrors: " + source->last_error());
    ++frame_no;
    const Detection det = detector->detect(frame.image);
    detector->reset_tracking();  // the pairs may be refused by a misaligned rig: every frame is a full search
    std::vector<const Blob*> order;
    for (const Blob& b : det.blobs) order.push_back(&b);
    std::sort(order.begin(), order.end(), [](const Blob* a, const Blob* b) { return a->mass > b->mass; });
    std::vector<Vec2> px;
    for (const Blob* b : order) px.push_back(model.undistort(b->centre_px));
    const calib::TobMirrorEstimate e = calib::estimate_mirror_rotation(model, layout, px, last);
    if (!e.found) {
      std::printf("frame %4d: no TOB: %s\n", frame_no, e.reason.c_str());
      continue;
    }
    last = e.left_rotation_deg;
    got.push_back(e.left_rotation_deg);
    const calib::MirrorCheck m = check_of(model, e.left_rotation_deg, distance_mm, tol_px);
    std::printf("frame %4d: %+8.4f %+8.4f %+8.4f deg (TOB at %.0f mm, rows %.3f px, sides %.3f mm); vertical "
                "disparity at %.0f mm %.2f px: %s\n", frame_no, e.left_rotation_deg.x(), e.left_rotation_deg.y(),
                e.left_rotation_deg.z(), e.distance_mm, e.rms_row_px, e.rms_side_mm, distance_mm,
                m.vertical_disparity_px, m.parallel_model_holds ? "holds" : "does NOT hold");
    std::fflush(stdout);
  }
  if (got.empty()) {
    std::printf("check-mirrors: the TOB was not found in any of %d frames\n", frame_no);
    return 3;
  }
  Vec3 mean = Vec3::Zero(), sd = Vec3::Zero();
  for (const Vec3& g : got) mean += g / double(got.size());
  for (const Vec3& g : got) sd += (g - mean).cwiseAbs2() / std::max<double>(1, double(got.size()) - 1);
  sd = sd.cwiseSqrt();
  std::printf("mean of %zu frames: %+.4f %+.4f %+.4f deg (SD of one frame %.4f %.4f %.4f)\n", got.size(), mean.x(),
              mean.y(), mean.z(), sd.x(), sd.y(), sd.z());
  if (model.left_rotated()) {
    const Vec3 cfg = *model.params().left_rotation_deg;
    std::printf("  the config's psvs.left_rotation_deg: %+.4f %+.4f %+.4f deg\n", cfg.x(), cfg.y(), cfg.z());
  }
  const calib::MirrorCheck m = check_of(model, mean, distance_mm, tol_px);
  print_check(m);
  return m.parallel_model_holds ? 0 : 1;
}

}  // namespace humanpt::cli
