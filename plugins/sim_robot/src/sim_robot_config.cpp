// SimRobotParams::from_config: the strict `robot:` section.
#include <humanpt/sim_robot/sim_robot.hpp>

#include <humanpt/config.hpp>

#include <cmath>
#include <sstream>

namespace humanpt {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

ConfigNode element(const ConfigNode& list, std::size_t i) {
  return ConfigNode(list.yaml()[i], list.file(), list.path() + "[" + std::to_string(i) + "]");
}

// A number in [lo, hi] (or (lo, hi] when lo_open); `what` describes it for the message.
double in_range(const ConfigNode& node, double lo, double hi, bool lo_open, const std::string& what) {
  const double v = node.as<double>();
  if ((lo_open ? v <= lo : v < lo) || v > hi)
    node.fail("expected " + what + " in " + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + "], got " + num(v));
  return v;
}

double read_number(const ConfigNode& s, const std::string& key, double fallback, double lo, double hi,
                   bool lo_open, const std::string& what) {
  const ConfigNode n = s.child(key);
  return n.defined() ? in_range(n, lo, hi, lo_open, what) : fallback;
}

std::vector<ConfigNode> list_of(const ConfigNode& n, std::size_t count, const std::string& what) {
  if (!n.yaml().IsSequence() || n.yaml().size() != count)
    n.fail("expected a list of " + std::to_string(count) + " " + what);
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(element(n, i));
  return out;
}

// Six numbers, each in (lo, hi], scaled by `unit` (e.g. deg -> rad).
Joints read_joints(const ConfigNode& s, const std::string& key, const Joints& fallback, double lo, double hi,
                   double unit, const std::string& what) {
  const ConfigNode n = s.child(key);
  if (!n.defined()) return fallback;
  Joints out;
  const auto items = list_of(n, 6, what + " (one per joint)");
  for (int i = 0; i < 6; ++i) out[i] = in_range(items[i], lo, hi, true, what) * unit;
  return out;
}

JointLimits read_limits(const ConfigNode& s) {
  const ConfigNode n = s.child("joint_limits_deg");
  if (!n.defined()) return JointLimits::puma762();
  JointLimits l;
  const auto pairs = list_of(n, 6, "[lower, upper] pairs in degrees (one per joint)");
  for (int i = 0; i < 6; ++i) {
    const auto ends = list_of(pairs[i], 2, "numbers [lower, upper] in degrees");
    const double lo = in_range(ends[0], -360, 360, false, "a lower limit in degrees");
    const double hi = in_range(ends[1], -360, 360, false, "an upper limit in degrees");
    if (hi - lo < 1) pairs[i].fail("expected lower < upper by at least 1 deg, got [" + num(lo) + ", " + num(hi) + "]");
    l.lower_rad[i] = deg2rad(lo);
    l.upper_rad[i] = deg2rad(hi);
  }
  return l;
}

}  // namespace

SimRobotParams SimRobotParams::from_config(const Config& config) {
  const ConfigNode s = config.section("robot");
  s.check_keys({"period_s", "physics_step_s", "q0_deg", "base", "max_linear_mm_s", "max_angular_deg_s",
                "max_joint_deg_s", "max_joint_accel_deg_s2", "joint_limits_deg", "joint_limit_margin_deg", "dls_lambda_max",
                "manipulability_threshold", "torque_limits_nm", "gravity"});
  SimRobotParams p;
  p.period_s = read_number(s, "period_s", p.period_s, 0, 1, true, "a control period in s");

  const ConfigNode step = s.child("physics_step_s");
  if (step.defined()) {
    p.physics_step_s = in_range(step, 0, p.period_s, true, "a physics step in s");
    const double n = std::round(p.period_s / p.physics_step_s);
    if (std::abs(n * p.physics_step_s - p.period_s) > 1e-9 * p.period_s)
      step.fail("expected a step that divides robot.period_s = " + num(p.period_s) +
                " s into a whole number of steps, got " + num(p.physics_step_s));
  } else if (std::abs(std::round(p.period_s / p.physics_step_s) * p.physics_step_s - p.period_s) >
             1e-9 * p.period_s) {
    s.child("period_s").fail("expected a multiple of the default robot.physics_step_s = 0.001 s, got " +
                             num(p.period_s) + " (or set physics_step_s)");
  }

  p.max_linear_mm_s = read_number(s, "max_linear_mm_s", p.max_linear_mm_s, 0, 2000, true, "a speed in mm/s");
  p.max_angular_rad_s =
      deg2rad(read_number(s, "max_angular_deg_s", rad2deg(p.max_angular_rad_s), 0, 360, true, "a rate in deg/s"));
  p.max_joint_rad_s =
      read_joints(s, "max_joint_deg_s", p.max_joint_rad_s, 0, 1000, kPi / 180, "joint rates in deg/s");
  p.max_joint_accel_rad_s2 = read_joints(s, "max_joint_accel_deg_s2", p.max_joint_accel_rad_s2, 0, 1e6, kPi / 180,
                                         "joint accelerations in deg/s^2");
  p.limits = read_limits(s);
  p.joint_limit_margin_rad = deg2rad(read_number(s, "joint_limit_margin_deg", rad2deg(p.joint_limit_margin_rad),
                                                 0, 20, false, "a margin in deg"));
  p.dls_lambda_max = read_number(s, "dls_lambda_max", p.dls_lambda_max, 0, 1, true,
                                 "a damping in metre-scaled Jacobian units");
  p.manipulability_threshold = read_number(s, "manipulability_threshold", p.manipulability_threshold, 0, 0.5, true,
                                           "a manipulability of the metre-scaled Jacobian (m^3)");
  p.torque_limits_nm = read_joints(s, "torque_limits_nm", p.torque_limits_nm, 0, 1e5, 1, "torques in N m");
  p.gravity = s.get<bool>("gravity", p.gravity);

  if (s.has("base")) p.wTb = from_state(s.require<StateVector>("base"));

  const ConfigNode q0 = s.child("q0_deg");
  if (q0.defined()) {
    const auto items = list_of(q0, 6, "joint angles in degrees");
    for (int i = 0; i < 6; ++i) {
      const double lo = rad2deg(p.limits.lower_rad[i] + p.joint_limit_margin_rad);
      const double hi = rad2deg(p.limits.upper_rad[i] - p.joint_limit_margin_rad);
      p.q0_rad[i] = deg2rad(in_range(items[i], lo, hi, false, "joint " + std::to_string(i + 1) +
                                                                 " angle in deg (its limits less the margin)"));
    }
  } else if (!PumaKinematics(p.limits).within_limits(p.q0_rad, p.joint_limit_margin_rad)) {
    s.fail("the default q0_deg lies outside joint_limits_deg less the margin: set q0_deg");
  }
  return p;
}

}  // namespace humanpt
