#include <humanpt/report/paper_tables.hpp>

#include <gtest/gtest.h>

using namespace humanpt::report;

TEST(PaperTables, StaticTableMatchesTable1) {
  const PaperTable& t = paper_table("static");
  EXPECT_EQ(t.number, 1);
  EXPECT_EQ(t.samples, std::optional<std::size_t>(106));
  EXPECT_DOUBLE_EQ(t.me[0], 1.13e-13);
  EXPECT_DOUBLE_EQ(t.mae[2], 0.0949);
  EXPECT_DOUBLE_EQ(t.max_e[3], 0.2972);
  ASSERT_TRUE(t.sd);
  EXPECT_DOUBLE_EQ((*t.sd)[1], 0.0508);
  EXPECT_DOUBLE_EQ((*t.sd)[5], 0.0199);
}

TEST(PaperTables, CircleTableMatchesTable2) {
  const PaperTable& t = paper_table("circle");
  EXPECT_EQ(t.number, 2);
  const AxisValues me = {0.0436, 0.1093, -0.294, 0.1795, -0.0472, -0.1662};
  EXPECT_EQ(t.me, me);
  EXPECT_DOUBLE_EQ(t.mae[1], 0.4843);
  EXPECT_DOUBLE_EQ(t.max_e[5], 0.8604);
  EXPECT_FALSE(t.sd);
}

TEST(PaperTables, TrapeziumTableMatchesTable3) {
  const PaperTable& t = paper_table("trapezium");
  EXPECT_EQ(t.number, 3);
  EXPECT_DOUBLE_EQ(t.me[1], -0.428);
  EXPECT_DOUBLE_EQ(t.me[2], -4e-4);
  EXPECT_DOUBLE_EQ(t.mae[5], 1.0736);
  EXPECT_DOUBLE_EQ(t.max_e[0], 3.934);
}

TEST(PaperTables, UnknownExperimentIsNamedInTheError) {
  EXPECT_EQ(find_paper_table("spiral"), nullptr);
  try {
    paper_table("spiral");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'spiral'"), std::string::npos);
  }
}

TEST(PaperTables, StaticTruthIsThePapersState) {
  const auto s = paper_static_truth();
  EXPECT_DOUBLE_EQ(s.x_mm, 236.132);
  EXPECT_DOUBLE_EQ(s.y_mm, 1248.772);
  EXPECT_DOUBLE_EQ(s.z_mm, 85.284);
  EXPECT_DOUBLE_EQ(s.yaw_deg, -2.598);
  EXPECT_DOUBLE_EQ(s.pitch_deg, -0.883);
  EXPECT_DOUBLE_EQ(s.roll_deg, -4.535);
}
