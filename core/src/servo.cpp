#include <humanpt/servo.hpp>

#include <humanpt/config.hpp>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include <cmath>

namespace humanpt {

ServoParams ServoParams::from_config(const Config& config) {
  ServoParams p;
  const ConfigNode s = config.section("servo");
  if (!s.defined()) return p;
  s.check_keys({"law", "dz_mm", "gain_per_s", "max_linear_mm_s", "max_angular_deg_s", "on_loss", "return_gain_per_s"});
  if (s.has("law")) {
    const auto law = s.require<std::string>("law");
    if (law == "pbvs") p.law = ServoLaw::Pbvs;
    else if (law == "ypr") p.law = ServoLaw::YawPitchRoll;
    else s.child("law").fail("expected pbvs (ViSP vpServo) or ypr (the paper's V_F = K E_F), got \"" + law + "\"");
  }
  p.dz_mm = s.get<double>("dz_mm", p.dz_mm);
  if (!(p.dz_mm > 0)) s.child("dz_mm").fail("expected > 0 mm");
  p.gain_per_s = s.get<double>("gain_per_s", p.gain_per_s);
  if (!(p.gain_per_s > 0 && p.gain_per_s <= 30)) s.child("gain_per_s").fail("expected (0, 30] 1/s");
  p.max_linear_mm_s = s.get<double>("max_linear_mm_s", p.max_linear_mm_s);
  if (!(p.max_linear_mm_s > 0)) s.child("max_linear_mm_s").fail("expected > 0 mm/s");
  p.max_angular_deg_s = s.get<double>("max_angular_deg_s", p.max_angular_deg_s);
  if (!(p.max_angular_deg_s > 0)) s.child("max_angular_deg_s").fail("expected > 0 deg/s");
  if (s.has("on_loss")) {
    const auto l = s.require<std::string>("on_loss");
    if (l == "stop") p.on_loss = LossBehaviour::StopOnCurrentLocation;
    else if (l == "return") p.on_loss = LossBehaviour::ReturnToInitialLocation;
    else s.child("on_loss").fail("expected stop (stop on current location) or return (to the initial location)");
  }
  p.return_gain_per_s = s.get<double>("return_gain_per_s", p.return_gain_per_s);
  if (!(p.return_gain_per_s > 0 && p.return_gain_per_s <= 30)) s.child("return_gain_per_s").fail("expected (0, 30] 1/s");
  return p;
}

FlangeTwist saturate(const FlangeTwist& fV, double max_linear_mm_s, double max_angular_rad_s) {
  FlangeTwist out = fV;
  if (!out.v_mm_s.allFinite() || !out.w_rad_s.allFinite()) return FlangeTwist{};
  const double v = out.v_mm_s.norm(), w = out.w_rad_s.norm();
  if (v > max_linear_mm_s) out.v_mm_s *= max_linear_mm_s / v;
  if (w > max_angular_rad_s) out.w_rad_s *= max_angular_rad_s / w;
  return out;
}

namespace {

vpHomogeneousMatrix to_visp(const Pose& p) {
  vpHomogeneousMatrix m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = p.matrix()(r, c);
  return m;
}

}  // namespace

struct PoseServo::Task {
  vpServo task;
  vpFeatureTranslation t{vpFeatureTranslation::cdMc};
  vpFeatureThetaU tu{vpFeatureThetaU::cdRc};
};

PoseServo::PoseServo(const ServoParams& params, const Pose& fTc) : p_(params), fTc_(fTc), task_(new Task) {
  task_->task.setServo(vpServo::EYEINHAND_CAMERA);
  task_->task.setInteractionMatrixType(vpServo::CURRENT);
  task_->task.setLambda(p_.gain_per_s);
  task_->t.buildFrom(vpHomogeneousMatrix());
  task_->tu.buildFrom(vpHomogeneousMatrix());
  task_->task.addFeature(task_->t);
  task_->task.addFeature(task_->tu);
}

PoseServo::~PoseServo() = default;

bool PoseServo::set_dz_mm(double dz_mm) {
  if (!(dz_mm > 0) || !std::isfinite(dz_mm)) return false;
  p_.dz_mm = dz_mm;
  return true;
}

Pose PoseServo::cTd() const {
  Pose d = Pose::Identity();
  d.translation() = Vec3(0, 0, p_.dz_mm);
  return d;
}

FlangeTwist PoseServo::camera_to_flange(const Vec3& v_c, const Vec3& w_c) const {
  // A twist moved from C to F: the flange origin's velocity is the camera's plus w x (O_F - O_C).
  const Mat3 R = fTc_.linear();
  FlangeTwist f;
  f.w_rad_s = R * w_c;
  f.v_mm_s = R * v_c + fTc_.translation().cross(f.w_rad_s);
  return f;
}

FlangeTwist PoseServo::limited(const FlangeTwist& fV) const {
  return saturate(fV, p_.max_linear_mm_s, deg2rad(p_.max_angular_deg_s));
}

FlangeTwist PoseServo::track(const Pose& cTg) {
  // Desired camera pose: G seen at D, i.e. ^Cd T_G = ^C T_D. Hence ^Cd T_C = ^C T_D (^C T_G)^-1.
  const Pose cdTc = cTd() * cTg.inverse();
  err_mm_ = (cTg.translation() - cTd().translation()).norm();  // D onto G
  err_deg_ = rad2deg(Eigen::AngleAxisd(cdTc.linear()).angle());
  if (p_.law == ServoLaw::Pbvs) {
    const vpHomogeneousMatrix cdMc = to_visp(cdTc);
    task_->t.buildFrom(cdMc);
    task_->tu.buildFrom(cdMc);
    const vpColVector v = task_->task.computeControlLaw();
    return limited(camera_to_flange(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])));
  }
  // The paper's law on state vectors in F: E_F = X_FG - X_FD. Moving the flange by +E_F (translation)
  // and rotating it by the small angles of E_F brings D onto G; the paper writes V_F = -K E_F with
  // the error taken the other way round.
  const Pose fTg = fTc_ * cTg, fTd = fTc_ * cTd();
  const StateVector g = to_state(fTg), d = to_state(fTd);
  FlangeTwist f;
  const double k = p_.gain_per_s;
  f.v_mm_s = k * Vec3(g.x_mm - d.x_mm, g.y_mm - d.y_mm, g.z_mm - d.z_mm);
  auto wrap = [](double a) { return std::remainder(a, 360.0); };
  f.w_rad_s = k * Vec3(deg2rad(wrap(g.roll_deg - d.roll_deg)), deg2rad(wrap(g.pitch_deg - d.pitch_deg)),
                       deg2rad(wrap(g.yaw_deg - d.yaw_deg)));
  return limited(f);
}

FlangeTwist PoseServo::track_position(const Vec3& c_point_mm) {
  // Position only: translate the camera so that D moves onto the point; no rotation.
  const Vec3 err_c = c_point_mm - cTd().translation();
  err_mm_ = err_c.norm();
  err_deg_ = 0;
  return limited(camera_to_flange(p_.gain_per_s * err_c, Vec3::Zero()));
}

FlangeTwist PoseServo::move_to(const Pose& wTf_now, const Pose& wTf_goal) const {
  const Pose fTgoal = wTf_now.inverse() * wTf_goal;  // goal in the current flange frame
  const Eigen::AngleAxisd aa(fTgoal.linear());
  FlangeTwist f;
  f.v_mm_s = p_.return_gain_per_s * fTgoal.translation();
  f.w_rad_s = p_.return_gain_per_s * aa.angle() * aa.axis();
  return limited(f);
}

}  // namespace humanpt
