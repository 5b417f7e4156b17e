#include <humanpt/session/path_follower.hpp>

#include <stdexcept>

namespace humanpt {
namespace {
/// Rotation vector taking a to b, in the frame of their parent (W).
Vec3 rotation_vector(const Mat3& a, const Mat3& b) {
  const Eigen::AngleAxisd aa(b * a.transpose());
  return aa.angle() * aa.axis();
}
}  // namespace

PathFollower::PathFollower(calibration::PathGeometry path, calibration::StopProfile profile, const Pose& fTt,
                           double gain_per_s)
    : path_(std::move(path)), profile_(std::move(profile)), fTt_(fTt), tTf_(fTt.inverse()), gain_per_s_(gain_per_s) {
  if (!(gain_per_s >= 0)) throw std::invalid_argument("PathFollower: gain must be >= 0 1/s");
}

FlangeTwist PathFollower::command(double t, double dt, const Pose& wTf) const {
  const Pose wTf_now = tip_target(t) * tTf_, wTf_next = tip_target(t + dt) * tTf_;
  const Vec3 v_W = (wTf_next.translation() - wTf_now.translation()) / dt +
                   gain_per_s_ * (wTf_now.translation() - wTf.translation());
  const Vec3 w_W = rotation_vector(wTf_now.linear(), wTf_next.linear()) / dt +
                   gain_per_s_ * rotation_vector(wTf.linear(), wTf_now.linear());
  FlangeTwist fV;
  fV.v_mm_s = wTf.linear().transpose() * v_W;
  fV.w_rad_s = wTf.linear().transpose() * w_W;
  return fV;
}

}  // namespace humanpt
