// The TOB frame of eq. 7-8 against hand-computed values for the example layout.
#include <humanpt/config.hpp>
#include <humanpt/tob_layout.hpp>

#include <gtest/gtest.h>

using namespace humanpt;

TEST(TobFrame, ExampleLayoutByHand) {
  // A(10,0), B(0,30), C(20,30): G = (10,20,0); Ra = (0,-20,0), Rb = (-10,10,0); W = Rb x Ra = (0,0,200),
  // U = -Ra = (0,20,0), V = W x U = (-4000,0,0). So u = +y, v = -x, w = +z.
  const TobLayout t;
  const auto f = tob_frame_from_points(t.sources_mm[0], t.sources_mm[1], t.sources_mm[2]);
  ASSERT_TRUE(f);
  EXPECT_NEAR((f->translation() - Vec3(10, 20, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f->linear().col(0) - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f->linear().col(1) - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f->linear().col(2) - Vec3(0, 0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR(f->linear().determinant(), 1.0, 1e-12);
}

TEST(TobFrame, RecoversAKnownPose) {
  const TobLayout t;
  const auto g = t.sources_in_g();
  Pose cTg = Pose::Identity();
  cTg.linear() = Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  cTg.translation() = Vec3(12, -30, 640);
  const auto f = tob_frame_from_points(cTg * g[0], cTg * g[1], cTg * g[2]);
  ASSERT_TRUE(f);
  EXPECT_NEAR((f->matrix() - cTg.matrix()).norm(), 0, 1e-9);
}

TEST(TobFrame, SourcesInG) {
  const auto g = TobLayout{}.sources_in_g();
  EXPECT_NEAR((g[0] - Vec3(-20, 0, 0)).norm(), 0, 1e-12);  // A on -u
  EXPECT_NEAR((g[1] - Vec3(10, 10, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((g[2] - Vec3(10, -10, 0)).norm(), 0, 1e-12);
}

TEST(TobFrame, CollinearPointsHaveNoFrame) {
  EXPECT_FALSE(tob_frame_from_points(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)));
}

TEST(TobLayout, ConfigRefusesACollinearLayout) {
  const Config c = Config::from_string(
      "tob:\n  sources:\n    A: [0, 0, 0]\n    B: [10, 0, 0]\n    C: [20, 0, 0]\n  source_diameter: 3.5\n", "t.yaml");
  try {
    TobLayout::from_config(c.section("tob"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t.yaml"), std::string::npos) << e.what();
  }
}
