#pragma once
// The pose-based visual servo law (paper section 5), owned by one class. It drives the camera so that the
// desired frame D = (0, 0, dz), parallel to C, converges onto the TOB frame G. Two laws:
// - "pbvs": ViSP's vpServo eye-in-hand task with vpFeatureTranslation(cdMc) + vpFeatureThetaU(cdRc);
// - "ypr":  the paper's V_F = K E_F on yaw-pitch-roll state vectors in the flange frame.
// Every command it returns is saturated to the configured limits.
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>

#include <memory>
#include <string>

namespace humanpt {

class Config;

enum class ServoLaw { Pbvs, YawPitchRoll };
enum class LossBehaviour { StopOnCurrentLocation, ReturnToInitialLocation };

/// The `servo` config section.
struct ServoParams {
  ServoLaw law = ServoLaw::Pbvs;
  double dz_mm = 600;                 ///< distance of D in front of the camera
  double gain_per_s = 1.5;            ///< lambda of the task (exponential decrease of the error)
  double max_linear_mm_s = 100;       ///< never exceeded (paper: 100 mm/s)
  double max_angular_deg_s = 60;      ///< never exceeded (paper: 60 deg/s)
  LossBehaviour on_loss = LossBehaviour::StopOnCurrentLocation;
  double return_gain_per_s = 1.0;     ///< gain of the move back to the initial location
  static ServoParams from_config(const Config& config);
};

/// Scales the linear and the angular part each to its limit (direction kept).
FlangeTwist saturate(const FlangeTwist& fV, double max_linear_mm_s, double max_angular_rad_s);

class PoseServo {
 public:
  /// @param fTc camera on the flange (^F T_C, hand-eye calibration)
  PoseServo(const ServoParams& params, const Pose& fTc);
  ~PoseServo();
  PoseServo(const PoseServo&) = delete;
  PoseServo& operator=(const PoseServo&) = delete;

  /// Full 6-DOF tracking of ^C T_G. Returns the flange twist (frame F).
  FlangeTwist track(const Pose& cTg);
  /// Position-only tracking (one or two sources visible): D onto the point ^C p, no rotation.
  FlangeTwist track_position(const Vec3& c_point_mm);
  /// Towards a flange pose (the preset initial location), from the current one. Both ^W T_F.
  FlangeTwist move_to(const Pose& wTf_now, const Pose& wTf_goal) const;

  /// ^C T_D, the desired frame in the camera.
  Pose cTd() const;
  const ServoParams& params() const { return p_; }
  /// The desired distance at run time (the operator's window). @return false (nothing changed) unless
  /// 0 < dz_mm and finite.
  bool set_dz_mm(double dz_mm);
  /// Error of the last track(): translation |^D t_G| (mm) and rotation angle (deg).
  double last_error_mm() const { return err_mm_; }
  double last_error_deg() const { return err_deg_; }

 private:
  FlangeTwist camera_to_flange(const Vec3& v_c, const Vec3& w_c) const;
  FlangeTwist limited(const FlangeTwist& fV) const;

  ServoParams p_;
  Pose fTc_;
  struct Task;  // ViSP objects, kept out of this header
  std::unique_ptr<Task> task_;
  double err_mm_ = 0, err_deg_ = 0;
};

}  // namespace humanpt
