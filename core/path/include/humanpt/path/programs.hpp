#pragma once
// Robot programs from a cleaned path: VAL II (.PG text) and URScript, and parsers for exactly what
// these writers emit (for round-trip tests). Conventions are derived in docs/path.md.
#include <humanpt/path/path.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::path {

/// VAL II orientation: R = Rz(O) * Ry(A) * Rz(T) (Z-Y-Z Euler angles of the tool frame), degrees.
struct Oat {
  double o_deg = 0, a_deg = 0, t_deg = 0;
};
/// O, A, T of R; A in [0, 180]. At A = 0 or 180 (gimbal lock) O = 0 and T carries the rotation.
Oat to_oat(const Mat3& R);
Mat3 from_oat(const Oat& oat);

struct ProgramOptions {
  std::string name = "humanpt_path";  ///< program name (letters, digits, '_')
  double speed_mm_s = 20;
  double accel_mm_s2 = 200;           ///< URScript a=
  double max_arc_piece_deg = 90;      ///< URScript: arcs are split into movec pieces of at most this
  /// URScript: ^B T_W, the cell frame W expressed in the UR's base frame B [x, y, z mm, yaw, pitch, roll
  /// deg, R = Rz Ry Rx]: every target is written as ^B T_W ^W T_P. Zero: B is W.
  StateVector ur_base{};
  /// URScript: ^F T_T, the tool centre point in the UR's tool flange frame [mm, deg]; written as
  /// set_tcp(p[...]) before the first move. Absent: no set_tcp (the controller's TCP is used).
  std::optional<StateVector> tcp;
};

/// Allowed ranges of the program options and of every number written into a program (the writers'
/// last guard: a robot program never holds a non-finite or absurd value).
struct ProgramLimits {
  static NumberRange speed_mm_s() { return NumberRange::closed(0.1, 2000); }  // VAL II prints 0.1 mm/s steps
  static NumberRange accel_mm_s2() { return NumberRange::positive(1e5); }
  static NumberRange max_arc_piece_deg() { return {0, 180, true}; }
  static NumberRange position_mm() { return NumberRange::closed(-kMaxCoordinate_mm, kMaxCoordinate_mm); }
  static NumberRange angle_deg() { return NumberRange::closed(-360, 360); }
  static NumberRange ur_base_mm() { return NumberRange::closed(-10000, 10000); }  // a cell is a few metres
  static NumberRange tcp_mm() { return NumberRange::closed(-1000, 1000); }       // a tool, not a second arm
};

/// One motion of a program: straight to `target`, or circular through `via` to `target`
/// (indices into the path).
struct Move {
  bool circular = false;
  int via = -1;
  int target = 0;
};
/// The moves of the URScript program: a move to sample 0, then per line segment one straight move to
/// its end, per arc movec pieces. With `arcs_as_points` (VAL II, which has no circular move), an arc
/// becomes straight moves through each of its samples.
std::vector<Move> plan_moves(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                             bool arcs_as_points, double max_arc_piece_deg = 90);

struct ProgramPose {
  Vec3 p_mm = Vec3::Zero();
  Mat3 R = Mat3::Identity();
};

/// VAL II program text: .PROGRAM, SPEED, MOVES per move, .END, then .LOCATIONS "name X Y Z O A T".
/// Both writers check every option and every number they write against ProgramLimits.
/// @throws std::invalid_argument "write_val2: location p00003 Y: expected ..., got nan" (the value and
/// where it would have gone) for a non-finite or out-of-range value, or a name that is not
/// [A-Za-z][A-Za-z0-9_]* of at most 64 characters.
std::string write_val2(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                       const ProgramOptions& options = {});
/// URScript text: def name(): [set_tcp(p[..])] movel(p[x,y,z,rx,ry,rz], a=, v=) / movec(p[..], p[..], a=,
/// v=) ... end (metres, m/s, m/s^2, rotation vectors in rad), poses in the UR base frame B
/// (options.ur_base). @throws std::invalid_argument as write_val2, also for ur_base or tcp values out of
/// ProgramLimits (ur_base_mm, tcp_mm, angle_deg), naming the option and the value.
std::string write_urscript(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                           const ProgramOptions& options = {});

/// Poses visited by a program from write_val2, in order of the MOVES.
/// @throws std::runtime_error naming the line for anything it does not understand.
std::vector<ProgramPose> parse_val2(const std::string& text);
/// Poses in a program from write_urscript, in order (for movec: via then target).
/// @throws std::runtime_error naming the line for anything it does not understand.
std::vector<ProgramPose> parse_urscript(const std::string& text);
/// The set_tcp pose of a program from write_urscript (mm), if it has one.
/// @throws std::runtime_error naming the line for a set_tcp it cannot read.
std::optional<ProgramPose> parse_urscript_tcp(const std::string& text);

}  // namespace humanpt::path
