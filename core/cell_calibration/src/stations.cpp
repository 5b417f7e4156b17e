#include <humanpt/cell_calibration/stations.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace humanpt::cellcal {

StationSpec StationSpec::from_config(const ConfigNode& s) {
  StationSpec p;
  if (!s.defined()) return p;
  s.check_keys({"count", "dz_mm", "depth_spread_mm", "tilt_deg", "spin_deg", "aim_spread_mm", "min_joint_margin_deg",
                "min_manipulability", "flange_poses"});
  if (const ConfigNode poses = s.child("flange_poses"); poses.defined()) {
    if (!poses.yaml().IsSequence() || poses.yaml().size() < 3 || poses.yaml().size() > 200)
      poses.fail("expected a list of 3 to 200 flange poses [x_mm, y_mm, z_mm, yaw_deg, pitch_deg, roll_deg]");
    for (std::size_t i = 0; i < poses.yaml().size(); ++i) {
      const ConfigNode one(poses.yaml()[i], poses.file(), poses.path() + "[" + std::to_string(i) + "]");
      const StateVector v = one.as<StateVector>();
      for (int k = 0; k < 3; ++k)
        if (std::abs(v.as_array()[static_cast<std::size_t>(k)]) > kMaxCoordinate_mm)
          one.fail("expected positions within +-" + std::to_string(static_cast<long>(kMaxCoordinate_mm)) + " mm");
      p.flange_poses_w.push_back(v);
    }
    p.count = static_cast<int>(p.flange_poses_w.size());
  }
  p.count = s.get<int>("count", p.count);
  if (p.count < 3 || p.count > 200) s.child("count").fail("expected an integer in [3, 200]");
  if (!p.flange_poses_w.empty() && p.count > static_cast<int>(p.flange_poses_w.size()))
    s.child("count").fail("expected at most the " + std::to_string(p.flange_poses_w.size()) + " stations flange_poses lists");
  p.dz_mm = s.get_number("dz_mm", p.dz_mm, NumberRange::closed(100, 2000));
  p.depth_spread_mm = s.get_number("depth_spread_mm", p.depth_spread_mm, NumberRange::closed(0, 500));
  p.tilt_deg = s.get_number("tilt_deg", p.tilt_deg, NumberRange::closed(0, 60));
  p.spin_deg = s.get_number("spin_deg", p.spin_deg, NumberRange::closed(0, 90));
  p.aim_spread_mm = s.get_number("aim_spread_mm", p.aim_spread_mm, NumberRange::closed(0, 500));
  p.min_joint_margin_deg = s.get_number("min_joint_margin_deg", p.min_joint_margin_deg, NumberRange::closed(0, 90));
  p.min_manipulability = s.get_number("min_manipulability", p.min_manipulability, NumberRange::non_negative(10));
  return p;
}

void StationSpec::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("StationSpec: " + what); };
  if (count < 3) bad("count must be >= 3 (got " + std::to_string(count) + ")");
  if (!(dz_mm > 0)) bad("dz_mm must be > 0");
  if (!(depth_spread_mm >= 0 && depth_spread_mm < dz_mm)) bad("depth_spread_mm must be in [0, dz_mm)");
  if (!(tilt_deg >= 0 && tilt_deg <= 80)) bad("tilt_deg must be in [0, 80]");
  if (!(spin_deg >= 0 && spin_deg <= 180)) bad("spin_deg must be in [0, 180]");
  if (!(aim_spread_mm >= 0)) bad("aim_spread_mm must be >= 0");
  if (!(min_joint_margin_deg >= 0)) bad("min_joint_margin_deg must be >= 0");
  if (!(min_manipulability >= 0)) bad("min_manipulability must be >= 0");
  if (max_candidates < 0) bad("max_candidates must be >= 0");
}

namespace {

double frac(double x) { return x - std::floor(x); }

std::string fmt(double v, int decimals = 1) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(decimals);
  os << v;
  return os.str();
}

}  // namespace

// The first `count` candidates cover the tilt cone evenly (area-uniform radii on a golden-angle spiral);
// later ones (replacing unreachable candidates) come from the same low-discrepancy sequences, shifted.
Pose candidate_tTc(const StationSpec& s, int k) {
  const double golden = 2.399963229728653;  // rad, 137.5 deg
  const double phi = k * golden;
  const double t = k < s.count ? (k + 0.5) / s.count : frac(0.5 + k * 0.6180339887498949);
  const double tilt = deg2rad(s.tilt_deg) * std::sqrt(t);
  const double spin = deg2rad(s.spin_deg) * (k % 2 ? -1.0 : 1.0) * (0.3 + 0.7 * frac(k * 0.41421356237));
  const double dz = s.dz_mm + s.depth_spread_mm * (2 * frac(0.5 + k * 0.7548776662) - 1);
  const double aim_r = s.aim_spread_mm * std::sqrt(frac(k * 0.5698402910));
  const double aim_phi = k * 2.0 * golden + kPi / 3;
  Pose tTc = Pose::Identity();
  tTc.translate(Vec3(aim_r * std::cos(aim_phi), aim_r * std::sin(aim_phi), 0));
  tTc.rotate(Eigen::AngleAxisd(tilt, Vec3(std::cos(phi), std::sin(phi), 0)));
  tTc.rotate(Eigen::AngleAxisd(spin, Vec3::UnitZ()));
  tTc.translate(Vec3(0, 0, -dz));  // the camera looks along its +z at the aimed point
  return tTc;
}

StationSet generate_stations(const StationSpec& spec, const Pose& wTt, const Pose& fTc, const ArmKinematics& arm,
                             const ArmKinematics::JointVector& seed_rad) {
  spec.validate();
  if (seed_rad.size() != arm.joint_count())
    throw std::invalid_argument("generate_stations: the seed has " + std::to_string(seed_rad.size()) +
                                " joints, the arm " + std::to_string(arm.joint_count()));
  StationSet set;
  const bool given = !spec.flange_poses_w.empty();
  if (given && spec.count > static_cast<int>(spec.flange_poses_w.size()))
    throw InputError(std::to_string(spec.count) + " stations asked for, but cell_calibration.stations.flange_poses lists " +
                     std::to_string(spec.flange_poses_w.size()));
  const int max_candidates = given ? spec.count : spec.max_candidates > 0 ? spec.max_candidates : 8 * spec.count;
  ArmKinematics::JointVector seed = seed_rad;
  const Pose cTf = fTc.inverse();
  for (int k = 0; k < max_candidates && static_cast<int>(set.stations.size()) < spec.count; ++k) {
    ++set.candidates_tried;
    Station st;
    if (given) {
      st.wTf = from_state(spec.flange_poses_w[static_cast<std::size_t>(k)]);
      st.wTc = st.wTf * fTc;
    } else {
      st.wTc = wTt * candidate_tTc(spec, k);
      st.wTf = st.wTc * cTf;
    }
    // From the previous station first (short joint motions on one branch), then from the caller's seed.
    std::optional<ArmKinematics::JointVector> q = arm.inverse(st.wTf, seed);
    if (!q) q = arm.inverse(st.wTf, seed_rad);
    const std::string who =
        given ? "cell_calibration.stations.flange_poses[" + std::to_string(k) + "]: " : "candidate " + std::to_string(k) + ": ";
    if (!q) {
      set.rejected.push_back(who + "out of reach (or only outside the joint limits)");
      continue;
    }
    st.q_rad = *q;
    st.joint_margin_deg = rad2deg(arm.limit_margin_rad(*q));
    st.manipulability = arm.manipulability(*q);
    if (st.joint_margin_deg < spec.min_joint_margin_deg) {
      set.rejected.push_back(who + "a joint within " + fmt(st.joint_margin_deg) + " deg of its limit (min_joint_margin_deg " +
                             fmt(spec.min_joint_margin_deg) + ")");
      continue;
    }
    if (!(st.manipulability >= spec.min_manipulability)) {
      set.rejected.push_back(who + "near a singularity (manipulability " + fmt(st.manipulability, 4) +
                             ", min_manipulability " + fmt(spec.min_manipulability, 4) + ")");
      continue;
    }
    seed = *q;
    set.stations.push_back(std::move(st));
  }
  // The operator chose these stations: one that cannot be taken is refused, not left out.
  if (given && !set.rejected.empty()) throw InputError("the operator's station " + set.rejected.front());
  if (static_cast<int>(set.stations.size()) < spec.count) {
    std::string why = "only " + std::to_string(set.stations.size()) + " of " + std::to_string(spec.count) +
                      " stations are reachable after " + std::to_string(set.candidates_tried) +
                      " candidates (target at " + fmt(wTt.translation().x()) + ", " + fmt(wTt.translation().y()) +
                      ", " + fmt(wTt.translation().z()) + " mm in W, dz " + fmt(spec.dz_mm) +
                      " mm): reduce tilt_deg, spin_deg, depth_spread_mm or move the target nearer the arm";
    if (!set.rejected.empty()) why += "; first refusal: " + set.rejected.front();
    throw InputError(why);
  }
  return set;
}

std::string check_spread(const std::vector<Pose>& wTf, SpreadCheck* figures, double min_rotation_deg,
                         double min_axis_spread_deg) {
  SpreadCheck f;
  std::vector<Vec3> axes;  // unit axes (in the first flange frame of each pair) of significant motions
  for (std::size_t i = 0; i < wTf.size(); ++i)
    for (std::size_t j = i + 1; j < wTf.size(); ++j) {
      const Eigen::AngleAxisd a(Mat3(wTf[i].linear().transpose() * wTf[j].linear()));
      const double deg = rad2deg(a.angle());
      f.max_relative_rotation_deg = std::max(f.max_relative_rotation_deg, deg);
      if (deg < min_rotation_deg) continue;
      ++f.significant_pairs;
      axes.push_back(a.axis());
    }
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = i + 1; j < axes.size(); ++j) {
      const double c = std::min(1.0, std::abs(axes[i].dot(axes[j])));
      f.axis_spread_deg = std::max(f.axis_spread_deg, rad2deg(std::acos(c)));  // axes, not directions
    }
  if (figures) *figures = f;
  if (wTf.size() < 3)
    return "only " + std::to_string(wTf.size()) + " station(s): at least 3 are needed (two motions about different axes)";
  if (f.significant_pairs == 0)
    return "no two stations differ by " + fmt(min_rotation_deg) + " deg or more (largest " +
           fmt(f.max_relative_rotation_deg, 2) + " deg): tilt the camera between stations";
  if (f.axis_spread_deg < min_axis_spread_deg)
    return "every motion between stations turns about nearly the same axis (largest angle between axes " +
           fmt(f.axis_spread_deg, 2) + " deg, at least " + fmt(min_axis_spread_deg) +
           " deg needed): the rotation about that axis is not determined; tilt about another axis too";
  return "";
}

}  // namespace humanpt::cellcal
