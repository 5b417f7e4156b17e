#pragma once
// Value types for poses and points. Frames follow ../shared PSVS_MODEL.md: ^A T_B maps B coordinates to A.
#include <Eigen/Geometry>
#include <array>

namespace humanpt {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;  ///< rigid transform, translation in mm

/// State vector of a frame: position in mm, R = Rz(yaw) * Ry(pitch) * Rx(roll), angles in degrees.
struct StateVector {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
  std::array<double, 6> as_array() const { return {x_mm, y_mm, z_mm, yaw_deg, pitch_deg, roll_deg}; }
};

/// Yaw-pitch-roll state of a pose (pitch in [-90, 90] deg).
StateVector to_state(const Pose& pose);
/// Pose from a yaw-pitch-roll state.
Pose from_state(const StateVector& state);

/// Rotation about one axis, angle in radians.
Mat3 rot_x(double rad);
Mat3 rot_y(double rad);
Mat3 rot_z(double rad);

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

/// Rotation from a rotation vector (axis times angle, radians); the identity for the zero vector.
Mat3 rotation_from_vector(const Vec3& axis_angle_rad);

/// A finite rigid transform: every entry finite and the rotation orthonormal within `tolerance`
/// (Frobenius norm of R R^T - I). What a plugin returns is checked with it before the loop uses it.
bool is_finite_rigid(const Pose& p, double tolerance = 1e-6);

/// Angle of the rotation between two orientations, degrees.
double rotation_angle_deg(const Mat3& a, const Mat3& b);

/// Running mean of rigid poses (the one pose mean of the project): translations averaged, rotations by
/// the chordal L2 mean, the projection of the summed rotation matrices onto SO(3) (SVD). For the spreads
/// of a recording window or a calibration pause (hundredths of a degree) it equals the geodesic mean to
/// 1e-8 deg; for a 2 deg spread to 3e-4 deg (tested).
class PoseMean {
 public:
  void add(const Pose& pose);
  /// @throws std::logic_error when nothing was added.
  Pose mean() const;
  int count() const { return n_; }
  void clear() { *this = PoseMean{}; }

 private:
  Vec3 t_sum_ = Vec3::Zero();
  Mat3 r_sum_ = Mat3::Zero();
  int n_ = 0;
};

}  // namespace humanpt
