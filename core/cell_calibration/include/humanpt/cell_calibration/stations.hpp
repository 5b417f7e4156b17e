#pragma once
// Calibration stations: flange poses from which the camera looks at a target (the TOB or a board) from
// about a distance dz, with the viewing direction tilted about several non-parallel axes, every one
// reachable by the arm within its joint limits (checked with the robot's ArmKinematics before anything
// moves). Shared by the TOB-only cell calibration (calibrate-cell, check-cell) and the live hand-eye
// calibration (calibrate-handeye --config).
//
// Frames (PSVS_MODEL.md): W world (robot base), F flange, C camera, T the target's frame (for the TOB: G,
// whose w axis points away from the camera; the camera looks along +z_T from -dz z_T at the nominal station).
// Lengths mm, angles deg in the spec, rad in joint vectors.
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {
class ConfigNode;
}

namespace humanpt::cellcal {

/// How the stations spread around the target (the `cell_calibration.stations` config section).
struct StationSpec {
  int count = 15;                   ///< stations wanted (>= 3)
  double dz_mm = 600;               ///< nominal camera-to-target distance along the camera axis
  double depth_spread_mm = 80;      ///< dz varies over [dz - s, dz + s]
  double tilt_deg = 20;             ///< largest tilt of the viewing direction about the target (cone half-angle)
  double spin_deg = 25;             ///< largest rotation about the optical axis, either way
  double aim_spread_mm = 40;        ///< the aimed point wanders this far from the target's origin (in its plane):
                                    ///< the target is seen off the image centre too
  double min_joint_margin_deg = 10; ///< every joint this far inside its limits
  double min_manipulability = 0.02; ///< ArmKinematics::manipulability at least this (PUMA: m^3, at most 0.375)
  int max_candidates = 0;           ///< candidate poses tried before giving up (0: 8 x count)
  /// The operator's stations instead of generated ones (`flange_poses`: ^W T_F as [x, y, z, yaw, pitch,
  /// roll], mm and deg, e.g. read off the teach pendant): the first `count` are used in their order, each
  /// checked for reach and margins like a generated one, and a station that fails is refused, not skipped.
  std::vector<StateVector> flange_poses_w;

  /// Reads `cell_calibration.stations` (keys: count, dz_mm, depth_spread_mm, tilt_deg, spin_deg,
  /// aim_spread_mm, min_joint_margin_deg, min_manipulability, flange_poses; with flange_poses, count
  /// defaults to their number and may not exceed it). @throws ConfigError naming the key.
  static StationSpec from_config(const ConfigNode& section);
  /// @throws std::invalid_argument naming the field and the valid range.
  void validate() const;
};

/// One station: where the flange goes, where the camera then is, and the joint solution found for it.
struct Station {
  Pose wTf = Pose::Identity();  ///< ^W T_F, mm
  Pose wTc = Pose::Identity();  ///< ^W T_C = ^W T_F ^F T_C with the nominal ^F T_C
  ArmKinematics::JointVector q_rad;  ///< inverse kinematics solution (seeded from the previous station)
  double joint_margin_deg = 0;  ///< smallest joint distance to its limit
  double manipulability = 0;
};

struct StationSet {
  std::vector<Station> stations;
  int candidates_tried = 0;
  /// Why candidates were left out ("candidate 7: out of reach", "... joint 5 within 4.2 deg of its limit").
  std::vector<std::string> rejected;
};

/// Candidate k's camera pose in the target's frame, ^T T_C (mm), before any reach check: candidates
/// 0 .. spec.count - 1 are the designed set that generate_stations takes when every one is reachable (also
/// for simulations without an arm, e.g. the hand-eye benchmark's rendered stations).
Pose candidate_tTc(const StationSpec& spec, int k);

/// Generates spec.count well-spread stations around the target ^W T_T (deterministic: the same inputs give
/// the same stations). Tilt directions follow a golden-angle spiral, so consecutive relative motions turn
/// about different axes; the spin alternates sign. Candidates out of reach, too close to a joint limit or
/// to a singularity are skipped (and listed).
/// @param seed_rad joint angles to start the first inverse kinematics from (the arm's current ones).
/// With spec.flange_poses_w, those poses instead (the first spec.count of them).
/// @throws InputError when fewer than spec.count candidates are reachable (with the reasons), when one of
///         the operator's stations is out of reach or too near a limit or a singularity (naming it), or
///         when the spec is invalid (std::invalid_argument).
StationSet generate_stations(const StationSpec& spec, const Pose& wTt, const Pose& fTc, const ArmKinematics& arm,
                             const ArmKinematics::JointVector& seed_rad);

/// How much the flange orientations of a station set differ, for refusing degenerate sets.
struct SpreadCheck {
  double max_relative_rotation_deg = 0;  ///< largest rotation between two stations
  double axis_spread_deg = 0;            ///< largest angle between rotation axes of two significant motions
  int significant_pairs = 0;             ///< station pairs whose relative rotation is at least min_rotation_deg
};

/// Refusal of a degenerate station set: fewer than 3 stations, no pair rotated by at least min_rotation_deg,
/// or all significant relative rotations about (nearly) parallel axes (within min_axis_spread_deg): the
/// hand-eye rotation about that axis, and so ^F T_C, is then not determined.
/// @return the reason ("" when the set is usable) and the figures.
std::string check_spread(const std::vector<Pose>& wTf, SpreadCheck* figures = nullptr, double min_rotation_deg = 2,
                         double min_axis_spread_deg = 10);

}  // namespace humanpt::cellcal
