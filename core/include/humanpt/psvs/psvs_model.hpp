#pragma once
// The pseudo stereovision system: one real camera, four mirrors, two virtual parallel cameras.
// Every equation here is written out in ../shared PSVS_MODEL.md (paper eq. 2-6).
#include <humanpt/geometry.hpp>

#include <optional>
#include <vector>

namespace humanpt {

class ConfigNode;

/// The `psvs` config section. Scale factors and image centres in px, lengths in mm.
struct PsvsParams {
  int image_width = 1280;
  int image_height = 1024;
  double au = 1400.0, av = 1400.0;   ///< right virtual camera (and left, unless au_left/av_left given)
  double u0R = 636.2, v0R = 509.1;   ///< right virtual camera ("virtual camera 1") image centre
  double u0L = 645.8, v0L = 511.4;   ///< left virtual camera ("virtual camera 2") image centre
  double b_mm = 100.0;               ///< baseline
  double mirror_thickness_mm = 1.0;  ///< d, beam splitter thickness
  double refraction_index = 1.5;     ///< n of the beam splitter glass
  double omega1_deg = 45.0;          ///< angle of the optical axis with the mirror plane
  // Optional (paper eq. 2): unequal intrinsics of the left virtual camera.
  std::optional<double> au_left, av_left;
  // Optional lens distortion of the real camera (OpenCV order k1 k2 p1 p2 [k3]) about its own centre.
  std::vector<double> distortion;
  std::optional<double> u0, v0;  ///< real camera image centre; default: midpoint of the two views
  // Optional: a misaligned mirror. The rotation vector, deg, of the left virtual camera's axes in C (its
  // optical centre stays where eq. 5-6 put it). calibrate-psvs writes it: -(rotation of X_left = R X_right + T).
  // Absent: the paper's parallel cameras.
  std::optional<Vec3> left_rotation_deg;
  /// The largest turn left_rotation_deg may give (deg, its norm): beyond it the mirrors are broken, not misaligned.
  static constexpr double kMaxLeftRotationDeg = 5.0;

  /// Reads and validates the `psvs` section. @throws ConfigError naming the key.
  static PsvsParams from_config(const ConfigNode& section);
  /// @throws std::invalid_argument naming the parameter and the valid range.
  void validate() const;
};

/// Refraction shift of the left virtual camera by the beam splitter (eq. 5-6), mm.
struct RefractionShift {
  double m_mm = 0;  ///< parallel displacement of the optical axis along x
  double l_mm = 0;  ///< shift of the optical centre O2 along the optical axis
};
RefractionShift refraction_shift(double d_mm, double n, double omega1_deg);

/// A matched pair of image points of one 3D point: right view, left view (undistorted px).
struct StereoPoint {
  Vec2 right{0, 0};
  Vec2 left{0, 0};
};

class PsvsModel {
 public:
  explicit PsvsModel(const PsvsParams& params);

  const PsvsParams& params() const { return p_; }
  const RefractionShift& shift() const { return shift_; }
  /// Optical centres of the virtual cameras in C: O1 (right) and O2 (left).
  Vec3 right_centre() const;
  Vec3 left_centre() const;
  double au_left() const { return auL_; }
  double av_left() const { return avL_; }
  /// The left virtual camera's axes in C (columns): identity for the paper's parallel cameras.
  const Mat3& left_axes() const { return left_axes_; }
  bool left_rotated() const { return p_.left_rotation_deg.has_value(); }

  /// A misaligned left camera turned about its own optical centre sees the parallel camera's image through a
  /// homography, K R K^-1: `rectify_left` maps a left-view pixel (undistorted) to where the parallel left
  /// camera would see the same ray, `unrectify_left` back. Identity without a rotation. This is how a measured
  /// rotation (a general two-view model) is used instead of refusing to work: every pixel test of the parallel
  /// model (rows, disparity) holds on rectified pixels.
  Vec2 rectify_left(const Vec2& left_px) const;
  Vec2 unrectify_left(const Vec2& parallel_left_px) const;

  /// Forward projection into both views (undistorted). nullopt when the point is not in front of both.
  std::optional<StereoPoint> project(const Vec3& p_c) const;
  Vec2 project_right(const Vec3& p_c) const;
  Vec2 project_left(const Vec3& p_c) const;

  /// The paper's closed form (eq. 4, or eq. 2 when the intrinsics differ), on the rectified left pixel.
  /// nullopt for disparity <= 0.
  std::optional<Vec3> triangulate_eq4(const StereoPoint& s) const;
  /// Maximum-likelihood triangulation: minimises the reprojection error in both views (eq. 4 start,
  /// then Gauss-Newton). nullopt for disparity <= 0.
  std::optional<Vec3> triangulate_ml(const StereoPoint& s) const;

  /// First-order covariance (mm^2) of triangulate_ml's point at p_c for independent noise of sigma_px in each
  /// of the four image coordinates: sigma_px^2 (J'J)^-1, J the two views' projection Jacobian. Its long axis
  /// lies along the line of sight (depth is about z / b times less precise than the lateral position).
  /// nullopt when p_c is not in front of both virtual cameras.
  std::optional<Mat3> triangulation_covariance(const Vec3& p_c, double sigma_px) const;

  /// Reprojection error of p_c against s, px (root of the summed squares over the four coordinates).
  double reprojection_error_px(const Vec3& p_c, const StereoPoint& s) const;

  /// Disparity (uL - u0L) - (uR - u0R) of a point at depth z_mm on the axis, px (for search ranges).
  double disparity_at_depth_px(double z_mm) const;

  bool has_distortion() const { return !p_.distortion.empty(); }
  /// Lens distortion of the complex image: ideal (undistorted) px <-> measured px. Identity without it.
  Vec2 distort(const Vec2& ideal_px) const;
  Vec2 undistort(const Vec2& measured_px) const;

 private:
  /// d(uR vR uL vL)/d(p) at p, the left view in the parallel (rectified) frame; false behind either camera.
  bool projection_jacobian(const Vec3& p, Eigen::Matrix<double, 4, 3>& J) const;
  PsvsParams p_;
  RefractionShift shift_;
  double auL_, avL_;
  double u0_, v0_;
  Mat3 left_axes_ = Mat3::Identity();
  Mat3 rectify_ = Mat3::Identity(), unrectify_ = Mat3::Identity();  // K R K^-1 and its inverse
};

}  // namespace humanpt
