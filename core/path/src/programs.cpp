// VAL II and URScript writers and their parsers.
#include <humanpt/path/programs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

namespace humanpt::path {
namespace {

std::string fmt(const char* f, double a, double b, double c, double d, double e, double g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e, g);
  return buf;
}

std::string location_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "p%05d", k);
  return buf;
}

[[noreturn]] void fail(int line, const std::string& what) {
  throw std::runtime_error("line " + std::to_string(line) + ": " + what);
}

std::vector<double> numbers(const std::string& text, int line) {
  std::vector<double> v;
  std::istringstream in(text);
  for (std::string tok; in >> tok;) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') fail(line, "not a number: '" + tok + "'");
    v.push_back(x);
  }
  return v;
}

// The writers' last guard: a value that is not finite or not in range never reaches a program.
void guard(const char* writer, const std::string& where, double v, const NumberRange& r) {
  const std::string problem = number_problem(v, r);
  if (!problem.empty()) throw std::invalid_argument(std::string(writer) + ": " + where + ": " + problem);
}

void guard_options(const char* writer, const ProgramOptions& o) {
  const bool name_ok = !o.name.empty() && o.name.size() <= 64 && std::isalpha(static_cast<unsigned char>(o.name[0])) &&
                       std::all_of(o.name.begin(), o.name.end(),
                                   [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!name_ok)
    throw std::invalid_argument(std::string(writer) + ": program name: expected letters, digits and '_' (a letter "
                                "first, at most 64), got '" + o.name + "'");
  guard(writer, "speed_mm_s", o.speed_mm_s, ProgramLimits::speed_mm_s());
  guard(writer, "accel_mm_s2", o.accel_mm_s2, ProgramLimits::accel_mm_s2());
  guard(writer, "max_arc_piece_deg", o.max_arc_piece_deg, ProgramLimits::max_arc_piece_deg());
}

// URScript only: the base transform and the TCP.
void guard_ur_options(const char* writer, const ProgramOptions& o) {
  static const char* const kField[6] = {"x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg"};
  const auto check_pose = [&](const char* what, const StateVector& s, const NumberRange& mm) {
    const auto v = s.as_array();
    for (int i = 0; i < 6; ++i) guard(writer, std::string(what) + " " + kField[i], v[i], i < 3 ? mm : ProgramLimits::angle_deg());
  };
  check_pose("ur_base", o.ur_base, ProgramLimits::ur_base_mm());
  if (o.tcp) check_pose("tcp", *o.tcp, ProgramLimits::tcp_mm());
}

// URScript's p[x, y, z, rx, ry, rz]: metres and a rotation vector in rad.
std::string ur_pose(const Vec3& p_mm, const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  const Vec3 rv = aa.axis() * aa.angle();
  const Vec3 m = p_mm / 1000.0;
  return fmt("p[%.7f, %.7f, %.7f, %.7f, %.7f, %.7f]", m.x(), m.y(), m.z(), rv.x(), rv.y(), rv.z());
}

void guard_path(const char* writer, const std::vector<PathSample>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string at = "path sample " + std::to_string(i);
    for (int a = 0; a < 3; ++a)
      guard(writer, at + " " + "XYZ"[a] + "_mm", path[i].p_mm[a], ProgramLimits::position_mm());
    if (!path[i].q.coeffs().allFinite() || path[i].q.norm() < 1e-6)
      throw std::invalid_argument(std::string(writer) + ": " + at + ": orientation is not a finite rotation");
  }
}

}  // namespace

Oat to_oat(const Mat3& R) {
  Oat r;
  const double s = std::hypot(R(0, 2), R(1, 2));
  r.a_deg = rad2deg(std::atan2(s, R(2, 2)));
  if (s > 1e-9) {
    r.o_deg = rad2deg(std::atan2(R(1, 2), R(0, 2)));
    r.t_deg = rad2deg(std::atan2(R(2, 1), -R(2, 0)));
  } else if (R(2, 2) > 0) {  // A = 0: R = Rz(O + T)
    r.t_deg = rad2deg(std::atan2(R(1, 0), R(0, 0)));
  } else {  // A = 180: R = Ry(180) Rz(T) with O = 0
    r.t_deg = rad2deg(std::atan2(R(1, 0), R(1, 1)));
  }
  return r;
}

Mat3 from_oat(const Oat& o) {
  return rot_z(deg2rad(o.o_deg)) * rot_y(deg2rad(o.a_deg)) * rot_z(deg2rad(o.t_deg));
}

std::vector<Move> plan_moves(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                             bool arcs_as_points, double max_arc_piece_deg) {
  std::vector<Move> moves;
  if (path.empty()) return moves;
  moves.push_back({false, -1, 0});
  for (const auto& seg : segments) {
    if (seg.kind == SegmentKind::kLine) { moves.push_back({false, -1, seg.last}); continue; }
    if (arcs_as_points) {
      for (int i = seg.first + 1; i <= seg.last; ++i) moves.push_back({false, -1, i});
      continue;
    }
    const double sweep = seg.end_angle_deg - seg.start_angle_deg;
    const int pieces = std::max(1, int(std::ceil(sweep / max_arc_piece_deg)));
    const int n = seg.last - seg.first;
    int from = seg.first;
    for (int k = 1; k <= pieces; ++k) {
      const int to = seg.first + int(std::lround(double(n) * k / pieces));
      if (to - from < 2) {  // too few samples for a via point: go straight
        if (to > from) moves.push_back({false, -1, to});
      } else {
        moves.push_back({true, (from + to) / 2, to});
      }
      from = to;
    }
  }
  return moves;
}

std::string write_val2(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                       const ProgramOptions& o) {
  constexpr const char* kWriter = "write_val2";
  guard_options(kWriter, o);
  guard_path(kWriter, path);
  const std::vector<Move> moves = plan_moves(path, segments, true);
  std::ostringstream out;
  out << ".PROGRAM " << o.name << "()\n";
  out << "; cleaned path from humanpt path: " << path.size() << " samples, " << segments.size()
      << " segments; locations in W, X Y Z mm, O A T deg (R = Rz(O) Ry(A) Rz(T))\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", o.speed_mm_s);
  out << "  SPEED " << buf << " MMPS ALWAYS\n";
  for (std::size_t k = 0; k < moves.size(); ++k) out << "  MOVES " << location_name(int(k)) << "\n";
  out << ".END\n.LOCATIONS\n";
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const PathSample& s = path[moves[k].target];
    const Oat oat = to_oat(s.q.normalized().toRotationMatrix());
    const std::string name = location_name(int(k));
    const double v[6] = {s.p_mm.x(), s.p_mm.y(), s.p_mm.z(), oat.o_deg, oat.a_deg, oat.t_deg};
    static const char* const kField[6] = {"X", "Y", "Z", "O", "A", "T"};
    for (int i = 0; i < 6; ++i)
      guard(kWriter, "location " + name + " " + kField[i], v[i],
            i < 3 ? ProgramLimits::position_mm() : ProgramLimits::angle_deg());
    out << name << fmt(" %.4f %.4f %.4f %.4f %.4f %.4f\n", v[0], v[1], v[2], v[3], v[4], v[5]);
  }
  out << ".END\n";
  return out.str();
}

std::string write_urscript(const std::vector<PathSample>& path, const std::vector<Segment>& segments,
                           const ProgramOptions& o) {
  constexpr const char* kWriter = "write_urscript";
  guard_options(kWriter, o);
  guard_ur_options(kWriter, o);
  guard_path(kWriter, path);
  const std::vector<Move> moves = plan_moves(path, segments, false, o.max_arc_piece_deg);
  const Pose bTw = from_state(o.ur_base);
  auto pose = [&](int i) {
    const Vec3 p_mm = bTw * path[i].p_mm;
    const Mat3 R = bTw.linear() * path[i].q.normalized().toRotationMatrix();
    const std::string at = "pose of path sample " + std::to_string(i) + " in the UR base frame";
    for (int a = 0; a < 3; ++a) guard(kWriter, at + " " + "xyz"[a] + "_mm", p_mm[a], ProgramLimits::position_mm());
    return ur_pose(p_mm, R);
  };
  char av[96];
  std::snprintf(av, sizeof av, "a=%.4f, v=%.4f", o.accel_mm_s2 / 1000.0, o.speed_mm_s / 1000.0);
  const auto b = o.ur_base;
  std::ostringstream out;
  out << "def " << o.name << "():\n";
  out << "  # cleaned path from humanpt path: " << path.size() << " samples, " << segments.size() << " segments\n";
  out << "  # poses in the UR base frame B = ^B T_W ^W T_P, ^B T_W = "
      << fmt("[%.3f, %.3f, %.3f mm, %.4f, %.4f, %.4f deg]", b.x_mm, b.y_mm, b.z_mm, b.yaw_deg, b.pitch_deg, b.roll_deg)
      << " (yaw pitch roll: R = Rz Ry Rx)\n";
  char sa[96];
  std::snprintf(sa, sizeof sa, "speed %.1f mm/s, acceleration %.1f mm/s^2", o.speed_mm_s, o.accel_mm_s2);
  out << "  # metres, rotation vectors in rad; " << sa << "\n";
  if (o.tcp) {
    const Pose fTt = from_state(*o.tcp);
    out << "  set_tcp(" << ur_pose(fTt.translation(), fTt.linear()) << ")  # the tool centre point in the flange frame\n";
  }
  for (const Move& m : moves) {
    if (m.circular) out << "  movec(" << pose(m.via) << ", " << pose(m.target) << ", " << av << ", r=0)\n";
    else out << "  movel(" << pose(m.target) << ", " << av << ")\n";
  }
  out << "end\n";
  return out.str();
}

std::vector<ProgramPose> parse_val2(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> order;
  std::map<std::string, ProgramPose> locations;
  enum { kNone, kProgram, kLocations } part = kNone;
  int no = 0;
  for (std::string line; std::getline(in, line);) {
    ++no;
    std::istringstream words(line);
    std::string w;
    if (!(words >> w) || w[0] == ';') continue;
    if (w == ".PROGRAM") { part = kProgram; continue; }
    if (w == ".LOCATIONS") { part = kLocations; continue; }
    if (w == ".END") { part = kNone; continue; }
    if (part == kProgram) {
      if (w == "SPEED") continue;
      std::string name;
      if (w != "MOVES" || !(words >> name)) fail(no, "expected MOVES <location>: '" + line + "'");
      order.push_back(name);
    } else if (part == kLocations) {
      std::string rest;
      std::getline(words, rest);
      const std::vector<double> v = numbers(rest, no);
      if (v.size() != 6) fail(no, "a location needs X Y Z O A T");
      locations[w] = {Vec3(v[0], v[1], v[2]), from_oat({v[3], v[4], v[5]})};
    } else {
      fail(no, "text outside .PROGRAM/.LOCATIONS: '" + line + "'");
    }
  }
  std::vector<ProgramPose> out;
  for (const auto& name : order) {
    const auto it = locations.find(name);
    if (it == locations.end()) throw std::runtime_error("location " + name + " is not defined");
    out.push_back(it->second);
  }
  return out;
}

namespace {
ProgramPose read_ur_pose(const std::string& body, std::size_t& at, int no) {
  const std::size_t open = body.find("p[", at), close = body.find(']', open);
  if (open == std::string::npos || close == std::string::npos) fail(no, "expected a pose p[...]");
  std::string inner = body.substr(open + 2, close - open - 2);
  for (char& c : inner)
    if (c == ',') c = ' ';
  const std::vector<double> v = numbers(inner, no);
  if (v.size() != 6) fail(no, "a pose needs 6 numbers");
  const Vec3 rv(v[3], v[4], v[5]);
  const double angle = rv.norm();
  const Mat3 R = angle < 1e-15 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(angle, rv / angle));
  at = close + 1;
  return {Vec3(v[0], v[1], v[2]) * 1000.0, R};
}
}  // namespace

std::optional<ProgramPose> parse_urscript_tcp(const std::string& text) {
  std::istringstream in(text);
  int no = 0;
  for (std::string line; std::getline(in, line);) {
    ++no;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, 8, "set_tcp(") != 0) continue;
    std::size_t at = first;
    return read_ur_pose(line, at, no);
  }
  return std::nullopt;
}

std::vector<ProgramPose> parse_urscript(const std::string& text) {
  std::istringstream in(text);
  std::vector<ProgramPose> out;
  int no = 0;
  for (std::string line; std::getline(in, line);) {
    ++no;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string body = line.substr(first);
    if (body.rfind("def ", 0) == 0 || body == "end" || body.rfind("set_tcp(", 0) == 0) continue;
    if (body.rfind("movel(", 0) != 0 && body.rfind("movec(", 0) != 0) fail(no, "unknown statement: '" + body + "'");
    const int count = body[4] == 'c' ? 2 : 1;
    std::size_t at = 0;
    for (int k = 0; k < count; ++k) out.push_back(read_ur_pose(body, at, no));
  }
  return out;
}

}  // namespace humanpt::path
