#include <humanpt/path/path_io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace humanpt;
using namespace humanpt::path;

namespace {

class PathIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("humanpt_path_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  static std::string rows(int n) {
    std::string t;
    for (int i = 0; i < n; ++i) t += std::to_string(i * 0.28) + "," + std::to_string(i * 2.0) + ",1378,448,0,0,-90\n";
    return t;
  }
  std::string message(const std::string& file) {
    try {
      load_path(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  std::filesystem::path dir_;
};

constexpr const char* kHeader = "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n";

TEST_F(PathIo, MissingColumnNamesFileAndColumn) {
  const std::string f = write("missing.csv", "# units\nt_s,x_mm,y_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,0,0,0\n");
  const std::string m = message(f);
  EXPECT_NE(m.find(f + ":"), std::string::npos) << m;
  EXPECT_NE(m.find("z_mm"), std::string::npos) << m;
}

TEST_F(PathIo, NonNumericValueNamesFileAndLine) {
  const std::string f = write("text.csv", std::string("# units\n") + kHeader + rows(3) + "1,abc,1378,448,0,0,-90\n" + rows(3));
  const std::string m = message(f);
  EXPECT_NE(m.find(f + ":6:"), std::string::npos) << m;
}

TEST_F(PathIo, NanValueNamesFileLineAndColumn) {
  const std::string f = write("nan.csv", std::string(kHeader) + rows(4) + "1,2,nan,448,0,0,-90\n" + rows(3));
  const std::string m = message(f);
  EXPECT_NE(m.find(f + ":6:"), std::string::npos) << m;
  EXPECT_NE(m.find("y_mm"), std::string::npos) << m;
}

TEST_F(PathIo, TooFewPointsIsAnError) {
  const std::string f = write("short.csv", std::string(kHeader) + rows(3));
  const std::string m = message(f);
  EXPECT_NE(m.find(f + ": 3 usable G states, need at least 5"), std::string::npos) << m;
}

TEST_F(PathIo, GStatesAreUsedWhenThereIsNoTip) {
  const LoadedPath p = load_path(write("g.csv", std::string(kHeader) + rows(6)));
  EXPECT_FALSE(p.tip);
  ASSERT_EQ(p.raw.p_mm.size(), 6u);
  EXPECT_NEAR(p.raw.p_mm[5].x(), 10.0, 1e-9);
}

}  // namespace
