#include <humanpt/calibration/path_file.hpp>
#include <humanpt/errors.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace humanpt;
using namespace humanpt::calibration;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}
std::string error_of(const std::string& path) {
  try {
    read_path_csv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PathFile, ReadsACleanedPath) {
  const auto p = read_path_csv(write("clean.csv", "# cleaned\ns_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n"
                                                  "0,1,2,3,0,0,-90\n10,11,2,3,0,0,-90\n"));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[1].key, 10);
  EXPECT_DOUBLE_EQ(p[1].X_WP.x_mm, 11);
}

TEST(PathFile, PrefersTheTipColumnsOfARecording) {
  const auto p = read_path_csv(write("rec.csv", "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,xp_mm,yp_mm,zp_mm,"
                                                "yawp_deg,pitchp_deg,rollp_deg\n"
                                                "0,1,1,1,0,0,0,5,6,7,0,0,0\n0.28,,,,,,,,,,,,\n"
                                                "0.56,1,1,1,0,0,0,8,6,7,0,0,0\n"));
  ASSERT_EQ(p.size(), 2u);  // the lost sample is skipped
  EXPECT_DOUBLE_EQ(p[0].X_WP.x_mm, 5);
  EXPECT_DOUBLE_EQ(p[1].X_WP.x_mm, 8);
}

TEST(PathFile, MissingColumnIsNamed) {
  const std::string e = error_of(write("miss.csv", "t_s,x_mm,y_mm,z_mm,yaw_deg,roll_deg\n0,1,2,3,4,5\n"));
  EXPECT_NE(e.find("miss.csv:1: missing column pitch_deg"), std::string::npos) << e;
}

TEST(PathFile, NonNumericValueNamesTheLine) {
  const std::string e = error_of(write("nan.csv", "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n"
                                                  "0,1,2,3,4,5,6\n1,1,abc,3,4,5,6\n"));
  EXPECT_NE(e.find("nan.csv:3: column 'y_mm': expected a number in [-1000000, 1000000], got 'abc'"),
            std::string::npos) << e;
}

// NaN/inf in a path are bad input at their line (replay used to refuse them only as "not reachable").
TEST(PathFile, NonFiniteOrHugeValueIsRefusedAtItsLine) {
  const std::string head = "s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n";
  const struct { const char* row; const char* message; } cases[] = {
      {"1,1,nan,3,4,5,6", "bad.csv:3: column 'y_mm': expected a number in [-1000000, 1000000], got 'nan'"},
      {"1,1,2,inf,4,5,6", "bad.csv:3: column 'z_mm': expected a number in [-1000000, 1000000], got 'inf'"},
      {"1,1,2,3,4,1e308,6", "bad.csv:3: column 'pitch_deg': expected a number in [-10000, 10000], got '1e308'"},
      {"nan,1,2,3,4,5,6", "bad.csv:3: column 's_mm': expected a finite number, got 'nan'"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(write("bad.csv", head + c.row + "\n"));
    EXPECT_NE(e.find(c.message), std::string::npos) << c.row << ": " << e;
  }
}

TEST(PathFile, WrongFieldCountNamesTheLine) {
  const std::string e = error_of(write("short.csv", "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2\n"));
  EXPECT_NE(e.find("short.csv:2: expected 7 fields, got 3"), std::string::npos) << e;
}
