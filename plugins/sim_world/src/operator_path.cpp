#include <humanpt/sim_world/operator_path.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>
#include <humanpt/tob_layout.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace humanpt {

OperatorParams OperatorParams::from_config(const Config& config) {
  OperatorParams p;
  if (const auto tip = TobLayout::from_config(config.section("tob")).tip_mm) p.tip_mm = *tip;
  const ConfigNode s = config.section("world");
  if (!s.defined()) return p;
  s.check_keys({"path", "state", "centre_mm", "radius_mm", "start_deg", "end_deg", "b1_mm", "b2_mm", "h_mm",
                "origin_mm", "csv", "orientation_deg", "speed_mm_s", "accel_mm_s2", "start_delay_s",
                "tremor_mm", "tremor_hz", "seed", "occlusions", "tip_mm", "pivot_mm", "spread_deg", "stations",
                "hold_s", "move_s", "marker_s"});
  if (s.has("path")) {
    const auto k = s.require<std::string>("path");
    if (k == "static") p.kind = PathKind::Static;
    else if (k == "circle") p.kind = PathKind::Circle;
    else if (k == "trapezium") p.kind = PathKind::Trapezium;
    else if (k == "csv") p.kind = PathKind::Csv;
    else if (k == "pivot") p.kind = PathKind::Pivot;
    else s.child("path").fail("expected static, circle, trapezium, csv or pivot, got \"" + k + "\"");
  }
  p.tip_mm = s.get<Vec3>("tip_mm", p.tip_mm);  // the simulated TOB's real tip (what calibration finds)
  p.pivot_mm = s.get<Vec3>("pivot_mm", p.pivot_mm);
  p.spread_deg = s.get<double>("spread_deg", p.spread_deg);
  if (!(p.spread_deg > 0 && p.spread_deg <= 45)) s.child("spread_deg").fail("expected (0, 45] deg");
  p.stations = s.get<int>("stations", p.stations);
  if (p.stations < 1 || p.stations > 1000) s.child("stations").fail("expected 1 to 1000");
  p.hold_s = s.get<double>("hold_s", p.hold_s);
  if (!(p.hold_s > 0)) s.child("hold_s").fail("expected > 0 s");
  p.move_s = s.get<double>("move_s", p.move_s);
  if (!(p.move_s > 0)) s.child("move_s").fail("expected > 0 s");
  p.marker_s = s.get<double>("marker_s", p.marker_s);
  if (p.marker_s < 0) s.child("marker_s").fail("expected >= 0 s");
  p.static_state = s.get<StateVector>("state", p.static_state);
  p.centre_mm = s.get<Vec3>("centre_mm", p.centre_mm);
  p.radius_mm = s.get<double>("radius_mm", p.radius_mm);
  if (!(p.radius_mm > 0)) s.child("radius_mm").fail("expected > 0 mm");
  p.start_deg = s.get<double>("start_deg", p.start_deg);
  p.end_deg = s.get<double>("end_deg", p.end_deg);
  p.b1_mm = s.get<double>("b1_mm", p.b1_mm);
  p.b2_mm = s.get<double>("b2_mm", p.b2_mm);
  p.h_mm = s.get<double>("h_mm", p.h_mm);
  if (!(p.b1_mm > 0 && p.b2_mm > 0 && p.h_mm > 0)) s.fail("b1_mm, b2_mm and h_mm must be > 0 mm");
  p.origin_mm = s.get<Vec3>("origin_mm", p.origin_mm);
  if (s.has("csv")) p.csv_file = config.resolve_path(s.require<std::string>("csv"));
  if (p.kind == PathKind::Csv && p.csv_file.empty()) s.require_child("csv", "a CSV file of t_s,x_mm,...,roll_deg");
  p.orientation_deg = s.get<Vec3>("orientation_deg", p.orientation_deg);
  p.speed_mm_s = s.get<double>("speed_mm_s", p.speed_mm_s);
  if (!(p.speed_mm_s > 0 && p.speed_mm_s <= 1000)) s.child("speed_mm_s").fail("expected (0, 1000] mm/s");
  p.accel_mm_s2 = s.get<double>("accel_mm_s2", p.accel_mm_s2);
  if (!(p.accel_mm_s2 > 0)) s.child("accel_mm_s2").fail("expected > 0 mm/s^2");
  p.start_delay_s = s.get<double>("start_delay_s", p.start_delay_s);
  if (p.start_delay_s < 0) s.child("start_delay_s").fail("expected >= 0 s");
  p.tremor_mm = s.get<double>("tremor_mm", p.tremor_mm);
  if (p.tremor_mm < 0 || p.tremor_mm > 20) s.child("tremor_mm").fail("expected [0, 20] mm");
  p.tremor_hz = s.get<double>("tremor_hz", p.tremor_hz);
  if (!(p.tremor_hz > 0)) s.child("tremor_hz").fail("expected > 0 Hz");
  p.seed = static_cast<std::uint64_t>(s.get<int>("seed", static_cast<int>(p.seed)));
  const ConfigNode occ = s.child("occlusions");
  if (occ.defined()) {
    if (!occ.yaml().IsSequence()) occ.fail("expected a list of {from_s, to_s, sources: [A, B, C]}");
    for (std::size_t i = 0; i < occ.yaml().size(); ++i) {
      const ConfigNode o(occ.yaml()[i], occ.file(), occ.path() + "[" + std::to_string(i) + "]");
      o.check_keys({"from_s", "to_s", "sources"});
      OperatorParams::Occlusion x;
      x.from_s = o.require<double>("from_s");
      x.to_s = o.require<double>("to_s");
      if (!(x.to_s > x.from_s)) o.fail("expected to_s > from_s");
      if (o.has("sources")) {
        x.hidden = {false, false, false};
        for (const auto& name : o.require<std::vector<std::string>>("sources")) {
          if (name != "A" && name != "B" && name != "C") o.child("sources").fail("expected source names A, B, C");
          x.hidden[static_cast<std::size_t>(name[0] - 'A')] = true;
        }
      }
      p.occlusions.push_back(x);
    }
  }
  return p;
}

namespace {

std::vector<std::vector<double>> read_csv_states(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open the operator path (world.csv)");
  std::vector<std::vector<double>> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || line.rfind("t_s", 0) == 0) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    // Finite and in range at the line: the operator path drives the simulated TOB and, through the
    // servo loop, the arm.
    static const char* const kColumns[] = {"t_s", "x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg"};
    while (std::getline(ss, cell, ',')) {
      const std::size_t k = row.size();
      const NumberRange range = k == 0  ? NumberRange::finite()
                                : k < 4 ? NumberRange::closed(-kMaxCoordinate_mm, kMaxCoordinate_mm)
                                        : NumberRange::closed(-kMaxAngle_deg, kMaxAngle_deg);
      const std::string column = k < 7 ? kColumns[k] : "column " + std::to_string(k + 1);
      row.push_back(parse_number(cell, range, file + ":" + std::to_string(n) + ": " + column));
    }
    if (row.size() != 7)
      throw InputError(file + ":" + std::to_string(n) + ": expected 7 values t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg, got " +
                       std::to_string(row.size()));
    if (!rows.empty() && row[0] <= rows.back()[0])
      throw InputError(file + ":" + std::to_string(n) + ": t_s must increase");
    rows.push_back(row);
  }
  if (rows.size() < 2) throw InputError(file + ": an operator path needs at least two rows");
  return rows;
}

}  // namespace

OperatorPath::OperatorPath(const OperatorParams& params) : p_(params) {
  R_ = from_state({0, 0, 0, p_.orientation_deg.x(), p_.orientation_deg.y(), p_.orientation_deg.z()}).linear();
  switch (p_.kind) {
    case PathKind::Static: R_ = from_state(p_.static_state).linear(); break;
    case PathKind::Circle: {
      const int n = 2000;  // fine enough that the chord error is < 1e-4 mm
      for (int i = 0; i <= n; ++i) {
        const double a = deg2rad(p_.start_deg + (p_.end_deg - p_.start_deg) * i / n);
        vertices_.push_back(p_.centre_mm + p_.radius_mm * Vec3(std::sin(a), -std::cos(a), 0));
      }
      break;
    }
    case PathKind::Trapezium: {
      const double inset = 0.5 * (p_.b1_mm - p_.b2_mm);
      const Vec3 o = p_.origin_mm, x(1, 0, 0), z(0, 0, 1);
      vertices_ = {o, o + p_.b1_mm * x, o + (p_.b1_mm - inset) * x + p_.h_mm * z, o + inset * x + p_.h_mm * z, o};
      break;
    }
    case PathKind::Pivot: vertices_ = {p_.pivot_mm}; break;
    case PathKind::Csv: {
      const auto rows = read_csv_states(p_.csv_file);
      R_ = from_state({0, 0, 0, rows[0][4], rows[0][5], rows[0][6]}).linear();
      for (const auto& r : rows) {
        csv_t_.push_back(r[0]);
        vertices_.emplace_back(r[1], r[2], r[3]);
      }
      break;
    }
  }
  cum_mm_.push_back(0);
  for (std::size_t i = 1; i < vertices_.size(); ++i)
    cum_mm_.push_back(cum_mm_.back() + (vertices_[i] - vertices_[i - 1]).norm());
  length_mm_ = cum_mm_.empty() ? 0 : cum_mm_.back();
  if (p_.kind == PathKind::Circle) length_mm_ = p_.radius_mm * std::abs(deg2rad(p_.end_deg - p_.start_deg));
  ideal_ = p_.kind == PathKind::Static ? std::vector<Vec3>{wTp(0).translation()} : vertices_;
  if (p_.kind == PathKind::Pivot)
    duration_s_ = p_.marker_s + p_.start_delay_s + p_.stations * p_.hold_s + (p_.stations - 1) * p_.move_s;
  if (p_.kind == PathKind::Circle)  // the arc is G's; the recorded point is the tip when there is one
    for (auto& v : ideal_) v += R_ * p_.tip_mm;
  if (p_.kind == PathKind::Csv) {
    duration_s_ = csv_t_.back();
  } else if (p_.kind != PathKind::Static && p_.kind != PathKind::Pivot) {
    // Trapezoidal speed profile: accelerate, cruise, decelerate.
    const double v = p_.speed_mm_s, a = p_.accel_mm_s2;
    const double ramp_mm = v * v / a;  // both ramps together
    duration_s_ = p_.start_delay_s + (length_mm_ >= ramp_mm ? length_mm_ / v + v / a : 2 * std::sqrt(length_mm_ / a));
  }
  std::mt19937_64 rng(p_.seed);
  std::uniform_real_distribution<double> ph(0, 2 * kPi);
  tremor_phase_ = Vec3(ph(rng), ph(rng), ph(rng));
}

Mat3 OperatorPath::station_rotation(int i) const {
  const double a = deg2rad(137.50776 * i);  // golden angle: no two stations alike, whatever their number
  const double r = (i % 2 == 0 ? 1.0 : 0.5) * deg2rad(p_.spread_deg);
  return R_ * rot_x(r * std::cos(a)) * rot_y(r * std::sin(a));
}

// Hold station i, then turn to station i + 1 with a smooth (zero speed at both ends) slerp.
Mat3 OperatorPath::pivot_rotation(double t) const {
  const double tau = t - p_.marker_s - p_.start_delay_s;
  if (tau <= p_.hold_s) return station_rotation(0);
  const double cycle = p_.hold_s + p_.move_s;
  const int i = std::min(static_cast<int>((tau - p_.hold_s) / cycle), p_.stations - 1);
  if (i >= p_.stations - 1) return station_rotation(p_.stations - 1);
  const double u = std::clamp((tau - p_.hold_s - i * cycle) / p_.move_s, 0.0, 1.0);
  const double f = u * u * (3 - 2 * u);
  const Eigen::Quaterniond q0(station_rotation(i)), q1(station_rotation(i + 1));
  return q0.slerp(f, q1).toRotationMatrix();
}

std::optional<OperatorPath::Marker> OperatorPath::marker(double t) const {
  if (p_.kind != PathKind::Pivot || t >= p_.marker_s) return std::nullopt;
  return Marker{p_.pivot_mm, -R_.col(2)};  // facing the camera like the TOB's light face (-w)
}

bool OperatorPath::tracks_tip() const { return p_.kind == PathKind::Trapezium || p_.tip_mm.norm() > 0; }

double OperatorPath::arclength_at(double t) const {
  const double v = p_.speed_mm_s, a = p_.accel_mm_s2;
  double tau = t - p_.start_delay_s;
  if (tau <= 0) return 0;
  const double ramp_t = v / a, ramp_mm = 0.5 * v * v / a;
  if (length_mm_ < 2 * ramp_mm) {  // triangular profile
    const double th = std::sqrt(length_mm_ / a);
    if (tau <= th) return 0.5 * a * tau * tau;
    tau = std::min(tau, 2 * th);
    return length_mm_ - 0.5 * a * (2 * th - tau) * (2 * th - tau);
  }
  const double cruise_t = (length_mm_ - 2 * ramp_mm) / v;
  if (tau <= ramp_t) return 0.5 * a * tau * tau;
  if (tau <= ramp_t + cruise_t) return ramp_mm + v * (tau - ramp_t);
  const double td = std::min(tau - ramp_t - cruise_t, ramp_t);
  return std::min(length_mm_, ramp_mm + v * cruise_t + v * td - 0.5 * a * td * td);
}

Vec3 OperatorPath::point_at_arclength(double s) const {
  if (p_.kind == PathKind::Circle) {  // exact, not the polyline (whose chords are 2e-5 mm inside)
    const double f = length_mm_ > 0 ? std::clamp(s / length_mm_, 0.0, 1.0) : 0.0;
    const double a = deg2rad(p_.start_deg + (p_.end_deg - p_.start_deg) * f);
    return p_.centre_mm + p_.radius_mm * Vec3(std::sin(a), -std::cos(a), 0);
  }
  if (vertices_.size() < 2) return vertices_.empty() ? Vec3::Zero() : vertices_[0];
  const auto it = std::upper_bound(cum_mm_.begin(), cum_mm_.end(), s);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - cum_mm_.begin()), 1, vertices_.size() - 1);
  const double seg = cum_mm_[i] - cum_mm_[i - 1];
  const double f = seg > 0 ? std::clamp((s - cum_mm_[i - 1]) / seg, 0.0, 1.0) : 0.0;
  return vertices_[i - 1] + f * (vertices_[i] - vertices_[i - 1]);
}

Pose OperatorPath::wTp(double t) const {
  Pose p = Pose::Identity();
  p.linear() = R_;
  Vec3 point;
  if (p_.kind == PathKind::Pivot) {
    // The tip is held on the pivot: hand tremor turns the TOB about it instead of moving it.
    p.linear() = pivot_rotation(t);
    if (p_.tremor_mm > 0) {
      const double w = 2 * kPi * p_.tremor_hz, lever = std::max(p_.tip_mm.norm(), 1.0);
      const Vec3 rv = p_.tremor_mm / lever * Vec3(std::sin(w * t + tremor_phase_.x()), std::sin(1.13 * w * t + tremor_phase_.y()),
                                                  std::sin(0.87 * w * t + tremor_phase_.z()));
      p.linear() = rotation_from_vector(rv) * p.linear();
    }
    p.translation() = p_.pivot_mm;
    return p;
  }
  if (p_.kind == PathKind::Static) {
    point = from_state(p_.static_state).translation() + R_ * p_.tip_mm;
  } else if (p_.kind == PathKind::Csv) {
    const double tc = std::clamp(t, csv_t_.front(), csv_t_.back());
    const auto it = std::upper_bound(csv_t_.begin(), csv_t_.end(), tc);
    const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - csv_t_.begin()), 1, csv_t_.size() - 1);
    const double f = (tc - csv_t_[i - 1]) / (csv_t_[i] - csv_t_[i - 1]);
    point = vertices_[i - 1] + f * (vertices_[i] - vertices_[i - 1]);  // the recorded point itself
  } else {
    point = point_at_arclength(arclength_at(t));
    // The circle moves G (the TOB on the rotating base); the trapezium moves the tip.
    if (p_.kind == PathKind::Circle) point += R_ * p_.tip_mm;
  }
  if (p_.tremor_mm > 0) {
    const double w = 2 * kPi * p_.tremor_hz;
    point += p_.tremor_mm * Vec3(std::sin(w * t + tremor_phase_.x()), std::sin(1.13 * w * t + tremor_phase_.y()),
                                 std::sin(0.87 * w * t + tremor_phase_.z()));
  }
  p.translation() = point;
  return p;
}

Pose OperatorPath::wTg(double t) const {
  Pose gTp = Pose::Identity();
  gTp.translation() = p_.tip_mm;
  return wTp(t) * gTp.inverse();
}

std::array<bool, 3> OperatorPath::hidden(double t) const {
  if (marker(t)) return {true, true, true};  // the TOB is not yet in view while P' is measured
  std::array<bool, 3> h{false, false, false};
  for (const auto& o : p_.occlusions)
    if (t >= o.from_s && t < o.to_s)
      for (std::size_t i = 0; i < 3; ++i) h[i] = h[i] || o.hidden[i];
  return h;
}

bool OperatorPath::finished(double t) const { return p_.kind != PathKind::Static && t >= duration_s_; }

}  // namespace humanpt
