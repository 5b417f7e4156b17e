#include <humanpt/path/programs.hpp>

#include "synthetic.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <functional>
#include <limits>

using namespace humanpt;
using namespace humanpt::path;
using namespace humanpt::path::test;

namespace {

constexpr double kPosTolMm = 0.01, kAngTolDeg = 0.01;  // the round-trip tolerances

// A cleaned path with lines and an arc whose orientation turns along it.
CleanResult lines_and_arc() {
  std::vector<Vec3> v{{0, 1300, 400}, {200, 1300, 400}, {200, 1300, 500}};
  RawPath raw = sample_polyline(v, 2.0, 0.0, 1);
  const RawPath arc = sample_arc(Vec3(100, 1300, 500), Vec3::UnitX(), Vec3::UnitZ(), 100, 180, 2.0, 0.0, 1);
  for (std::size_t i = 1; i < arc.p_mm.size(); ++i) { raw.p_mm.push_back(arc.p_mm[i]); raw.q.push_back(arc.q[i]); }
  for (std::size_t i = 0; i < raw.q.size(); ++i)
    raw.q[i] = Quat(Eigen::AngleAxisd(deg2rad(0.1 * double(i)), Vec3(0.3, 1, 0.2).normalized())) * raw.q[i];
  return clean_path(raw);
}

void expect_poses(const std::vector<ProgramPose>& got, const std::vector<PathSample>& path, const std::vector<int>& idx) {
  ASSERT_EQ(got.size(), idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const PathSample& s = path[idx[k]];
    EXPECT_LT((got[k].p_mm - s.p_mm).norm(), kPosTolMm) << "pose " << k;
    EXPECT_LT(rotation_angle_deg(got[k].R, s.q.normalized().toRotationMatrix()), kAngTolDeg) << "pose " << k;
  }
}

TEST(Oat, RoundTripIncludingGimbalLock) {
  for (const Vec3& ypr : {Vec3(10, 20, 30), Vec3(-170, 80, -90), Vec3(0, 0, -90), Vec3(30, 0, 0), Vec3(45, 90, 0)}) {
    Mat3 R = rot_z(deg2rad(ypr[0])) * rot_y(deg2rad(ypr[1])) * rot_x(deg2rad(ypr[2]));
    EXPECT_LT(rotation_angle_deg(from_oat(to_oat(R)), R), 1e-9);
  }
  const Mat3 flipped = rot_y(kPi) * rot_z(0.5);  // A = 180
  EXPECT_LT(rotation_angle_deg(from_oat(to_oat(flipped)), flipped), 1e-9);
  EXPECT_LT(rotation_angle_deg(from_oat(to_oat(rot_z(0.5))), rot_z(0.5)), 1e-9);
}

TEST(Oat, MatchesTheZyzDefinition) {
  const Oat oat = to_oat(rot_z(deg2rad(30)) * rot_y(deg2rad(40)) * rot_z(deg2rad(50)));
  EXPECT_NEAR(oat.o_deg, 30, 1e-9);
  EXPECT_NEAR(oat.a_deg, 40, 1e-9);
  EXPECT_NEAR(oat.t_deg, 50, 1e-9);
  // The trapezium's tip (yaw 0, pitch 0, roll -90), the example in docs/path.md.
  const Oat tip = to_oat(rot_x(deg2rad(-90)));
  EXPECT_NEAR(tip.o_deg, 90, 1e-9);
  EXPECT_NEAR(tip.a_deg, 90, 1e-9);
  EXPECT_NEAR(tip.t_deg, -90, 1e-9);
}

TEST(Val2, ParsesBackToThePathPoses) {
  const CleanResult r = lines_and_arc();
  ASSERT_GE(r.segments.size(), 3u);
  const std::string text = write_val2(r.path, r.segments);
  EXPECT_NE(text.find(".PROGRAM humanpt_path()"), std::string::npos);
  EXPECT_NE(text.find("SPEED 20.0 MMPS ALWAYS"), std::string::npos);
  std::vector<int> idx;
  for (const Move& m : plan_moves(r.path, r.segments, true)) idx.push_back(m.target);
  expect_poses(parse_val2(text), r.path, idx);
}

TEST(UrScript, ParsesBackToThePathPosesWithMovecForArcs) {
  const CleanResult r = lines_and_arc();
  const std::string text = write_urscript(r.path, r.segments);
  EXPECT_NE(text.find("def humanpt_path():"), std::string::npos);
  EXPECT_NE(text.find("movec(p["), std::string::npos);
  std::vector<int> idx;
  for (const Move& m : plan_moves(r.path, r.segments, false)) {
    if (m.circular) idx.push_back(m.via);
    idx.push_back(m.target);
  }
  expect_poses(parse_urscript(text), r.path, idx);
}

TEST(Programs, ParsersNameTheBadLine) {
  try {
    parse_urscript("def a():\n  movej([0,0,0,0,0,0])\nend\n");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_val2(".PROGRAM a()\n  MOVES p1\n.END\n.LOCATIONS\np1 1 2 x 4 5 6\n.END\n"), std::runtime_error);
}

}  // namespace

// ---- the writers' last guard: no non-finite or out-of-range number in a robot program ----
namespace {

std::string writer_error(const std::function<std::string()>& write) {
  try {
    write();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool holds_non_finite(const std::string& text) {
  std::string lower = text;
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
}

}  // namespace

TEST(Programs, WritersRefuseANonFiniteOrHugePosition) {
  const CleanResult r = lines_and_arc();
  std::vector<PathSample> path = r.path;
  path[3].p_mm.y() = std::numeric_limits<double>::quiet_NaN();
  const std::string v = writer_error([&] { return write_val2(path, r.segments); });
  EXPECT_EQ(v, "write_val2: path sample 3 Y_mm: expected a number in [-1000000, 1000000], got nan") << v;
  const std::string u = writer_error([&] { return write_urscript(path, r.segments); });
  EXPECT_EQ(u, "write_urscript: path sample 3 Y_mm: expected a number in [-1000000, 1000000], got nan") << u;
  path = r.path;
  path.back().p_mm.z() = 1e308;
  EXPECT_NE(writer_error([&] { return write_val2(path, r.segments); }).find("got 1e+308"), std::string::npos);
  path = r.path;
  path[0].q.coeffs() << std::numeric_limits<double>::infinity(), 0, 0, 1;
  EXPECT_NE(writer_error([&] { return write_urscript(path, r.segments); }).find("path sample 0: orientation"),
            std::string::npos);
}

TEST(Programs, WritersRefuseBadOptions) {
  const CleanResult r = lines_and_arc();
  ProgramOptions o;
  o.speed_mm_s = std::numeric_limits<double>::quiet_NaN();  // was written as "SPEED nan MMPS ALWAYS"
  EXPECT_EQ(writer_error([&] { return write_val2(r.path, r.segments, o); }),
            "write_val2: speed_mm_s: expected a number in [0.1, 2000], got nan");
  o.speed_mm_s = 20;
  o.accel_mm_s2 = -1;
  EXPECT_EQ(writer_error([&] { return write_urscript(r.path, r.segments, o); }),
            "write_urscript: accel_mm_s2: expected a number in (0, 100000], got -1");
  o.accel_mm_s2 = 200;
  o.name = "seam\n.END";  // would end the program early
  EXPECT_NE(writer_error([&] { return write_val2(r.path, r.segments, o); }).find("program name"), std::string::npos);
}

// The round trip: what the writers emit parses back, holds no "nan"/"inf", and every number is finite.
TEST(Programs, WrittenProgramsNeverHoldNonFiniteText) {
  const CleanResult r = lines_and_arc();
  const std::string val2 = write_val2(r.path, r.segments), ur = write_urscript(r.path, r.segments);
  EXPECT_FALSE(holds_non_finite(val2.substr(val2.find(".LOCATIONS"))));
  EXPECT_FALSE(holds_non_finite(ur.substr(ur.find("\n"))));  // after "def humanpt_path():" (no "inf" in it)
  for (const auto& p : parse_val2(val2)) EXPECT_TRUE(p.p_mm.allFinite() && p.R.allFinite());
  for (const auto& p : parse_urscript(ur)) EXPECT_TRUE(p.p_mm.allFinite() && p.R.allFinite());
}

// --ur-base: ^B T_W = a turn of 90 deg about z and a shift; p_B = (1000 - y_W, x_W - 500, z_W + 200)
// and R_B = Rz(90) R_W, computed here by hand.
TEST(UrScript, PosesAreInTheUrBaseFrame) {
  const CleanResult r = lines_and_arc();
  ProgramOptions o;
  o.ur_base = StateVector{1000, -500, 200, 90, 0, 0};
  const std::string text = write_urscript(r.path, r.segments, o);
  EXPECT_NE(text.find("^B T_W = [1000.000, -500.000, 200.000 mm, 90.0000, 0.0000, 0.0000 deg]"), std::string::npos) << text;
  std::vector<int> idx;
  for (const Move& m : plan_moves(r.path, r.segments, false)) {
    if (m.circular) idx.push_back(m.via);
    idx.push_back(m.target);
  }
  const auto got = parse_urscript(text);
  ASSERT_EQ(got.size(), idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const PathSample& s = r.path[idx[k]];
    const Vec3 want(1000 - s.p_mm.y(), s.p_mm.x() - 500, s.p_mm.z() + 200);
    EXPECT_LT((got[k].p_mm - want).norm(), kPosTolMm) << "pose " << k;
    EXPECT_LT(rotation_angle_deg(got[k].R, rot_z(kPi / 2) * s.q.normalized().toRotationMatrix()), kAngTolDeg) << k;
  }
  EXPECT_FALSE(parse_urscript_tcp(text).has_value());
  EXPECT_EQ(text.find("set_tcp"), std::string::npos);
}

TEST(UrScript, TcpAndAccelerationAreWritten) {
  const CleanResult r = lines_and_arc();
  ProgramOptions o;
  o.tcp = StateVector{0, 0, 300, 0, 90, 0};  // the torch 300 mm along the flange's z, pitched 90 deg
  o.accel_mm_s2 = 500;
  o.speed_mm_s = 15;
  const std::string text = write_urscript(r.path, r.segments, o);
  const auto tcp = parse_urscript_tcp(text);
  ASSERT_TRUE(tcp.has_value()) << text;
  EXPECT_LT((tcp->p_mm - Vec3(0, 0, 300)).norm(), 1e-6);
  EXPECT_LT(rotation_angle_deg(tcp->R, rot_y(kPi / 2)), 1e-4);  // 7 decimals of a rad: 6e-6 deg
  EXPECT_LT(text.find("set_tcp("), text.find("movel(")) << "set_tcp comes before the first move";
  EXPECT_NE(text.find("a=0.5000, v=0.0150"), std::string::npos) << text;
  EXPECT_FALSE(holds_non_finite(text.substr(text.find("\n"))));
}

TEST(UrScript, RefusesANonFiniteOrHugeBaseOrTcpByName) {
  const CleanResult r = lines_and_arc();
  ProgramOptions o;
  o.ur_base.pitch_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(writer_error([&] { return write_urscript(r.path, r.segments, o); }),
            "write_urscript: ur_base pitch_deg: expected a number in [-360, 360], got nan");
  o.ur_base = StateVector{};
  o.tcp = StateVector{0, 0, 5000, 0, 0, 0};
  EXPECT_EQ(writer_error([&] { return write_urscript(r.path, r.segments, o); }),
            "write_urscript: tcp z_mm: expected a number in [-1000, 1000], got 5000");
  o.tcp.reset();
  o.ur_base = StateVector{0, 0, 0, 0, 0, 0};
  o.ur_base.x_mm = 2e4;
  EXPECT_EQ(writer_error([&] { return write_urscript(r.path, r.segments, o); }),
            "write_urscript: ur_base x_mm: expected a number in [-10000, 10000], got 20000");
}
