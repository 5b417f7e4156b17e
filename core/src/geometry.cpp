#include <humanpt/geometry.hpp>

#include <Eigen/SVD>
#include <stdexcept>

#include <algorithm>
#include <cmath>

namespace humanpt {

bool is_finite_rigid(const Pose& p, double tolerance) {
  if (!p.matrix().allFinite()) return false;
  return (p.linear() * p.linear().transpose() - Mat3::Identity()).norm() < tolerance;
}

Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

StateVector to_state(const Pose& pose) {
  const Mat3 R = pose.linear();
  StateVector s;
  s.x_mm = pose.translation().x();
  s.y_mm = pose.translation().y();
  s.z_mm = pose.translation().z();
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch).
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  double yaw, roll;
  if (std::abs(sp) < 1.0 - 1e-12) {
    yaw = std::atan2(R(1, 0), R(0, 0));
    roll = std::atan2(R(2, 1), R(2, 2));
  } else {  // gimbal lock: put everything into yaw
    roll = 0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  s.yaw_deg = rad2deg(yaw);
  s.pitch_deg = rad2deg(pitch);
  s.roll_deg = rad2deg(roll);
  return s;
}

Pose from_state(const StateVector& s) {
  Pose p = Pose::Identity();
  p.linear() = rot_z(deg2rad(s.yaw_deg)) * rot_y(deg2rad(s.pitch_deg)) * rot_x(deg2rad(s.roll_deg));
  p.translation() = Vec3(s.x_mm, s.y_mm, s.z_mm);
  return p;
}

Mat3 rotation_from_vector(const Vec3& r) {
  const double angle = r.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, r / angle).toRotationMatrix() : Mat3::Identity();
}

void PoseMean::add(const Pose& p) {
  t_sum_ += p.translation();
  r_sum_ += p.linear();
  ++n_;
}

Pose PoseMean::mean() const {
  if (n_ == 0) throw std::logic_error("PoseMean::mean() of no pose");
  Pose m = Pose::Identity();
  m.translation() = t_sum_ / n_;
  const Eigen::JacobiSVD<Mat3> svd(r_sum_, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1 : -1;  // a rotation, not a reflection
  m.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  return m;
}

double rotation_angle_deg(const Mat3& a, const Mat3& b) {
  return rad2deg(Eigen::AngleAxisd(a.transpose() * b).angle());
}

}  // namespace humanpt
