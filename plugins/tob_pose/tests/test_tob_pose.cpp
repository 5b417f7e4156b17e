// Pose estimators against poses whose image points are computed exactly from the PSVS model.
#include <humanpt/pose/tob_pose.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanpt;

namespace {

const PsvsModel kModel{PsvsParams{}};
const TobLayout kLayout{};

Pose pose(double ax, double ay, double az, const Vec3& t) {
  Pose p = Pose::Identity();
  p.linear() = rot_z(az) * rot_y(ay) * rot_x(ax);
  p.translation() = t;
  return p;
}

// The detection a perfect detector would give (blob centres at the discs' image-ellipse centres, or at
// the projected disc centres), plus optional pixel noise.
Detection detection_of(const Pose& cTg, std::mt19937* rng = nullptr, double sigma_px = 0, bool ellipse_centres = true) {
  std::normal_distribution<double> n(0, sigma_px);
  Detection d;
  const auto g = kLayout.sources_in_g();
  for (int k = 0; k < 3; ++k) {
    const Vec3 c = cTg * g[static_cast<std::size_t>(k)];
    StereoPoint s = *kModel.project(c);
    if (ellipse_centres) {
      s.right = disc_image_centre(kModel, c, cTg.linear(), kLayout.source_diameter_mm / 2, true);
      s.left = disc_image_centre(kModel, c, cTg.linear(), kLayout.source_diameter_mm / 2, false);
    }
    if (rng) s.right += Vec2(n(*rng), n(*rng)), s.left += Vec2(n(*rng), n(*rng));
    SourcePair p;
    p.label = static_cast<SourceLabel>(k);
    p.right_px = s.right, p.left_px = s.left;
    p.point_mm = *kModel.triangulate_ml(s);
    d.pairs.push_back(p);
  }
  return d;
}

}  // namespace

TEST(RigidFit, RecoversAnExactPose) {
  RigidFitEstimator est(kModel, kLayout, PoseParams{});
  const Pose truth = pose(0.4, -0.3, 1.2, Vec3(35, -20, 640));
  const PoseResult r = est.estimate(detection_of(truth));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR((r.cTg.translation() - truth.translation()).norm(), 0, 1e-6);
  EXPECT_NEAR(rotation_angle_deg(r.cTg.linear(), truth.linear()), 0, 1e-6);
  EXPECT_LT(r.rms_reprojection_px, 1e-6);
}

TEST(RigidFit, WithoutTheDiscCorrectionRecoversPosesFromProjectedCentres) {
  PoseParams p;
  p.disc_bias_correction = false;
  RigidFitEstimator est(kModel, kLayout, p);
  const Pose truth = pose(0.4, -0.3, 1.2, Vec3(35, -20, 640));
  const PoseResult r = est.estimate(detection_of(truth, nullptr, 0, false));
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR((r.cTg.translation() - truth.translation()).norm(), 0, 1e-6);
}

TEST(RigidFit, DiscCorrectionRemovesTheEllipseCentreBias) {
  // Exact ellipse centres: the corrected fit is exact, the uncorrected one is biased (in depth).
  PoseParams off;
  off.disc_bias_correction = false;
  RigidFitEstimator with(kModel, kLayout, PoseParams{}), without(kModel, kLayout, off);
  const Pose truth = pose(0.7, -0.2, 0.3, Vec3(120, -80, 560));
  const Detection d = detection_of(truth);
  const double e_with = (with.estimate(d).cTg.translation() - truth.translation()).norm();
  const double e_without = (without.estimate(d).cTg.translation() - truth.translation()).norm();
  EXPECT_LT(e_with, 1e-4);
  EXPECT_GT(e_without, 10 * e_with);
}

TEST(DiscImageCentre, MatchesTheCentroidOfTheProjectedRim) {
  // Independent check: the area centroid of the polygon through 4000 projected rim points.
  const Pose cTg = pose(0.6, 0.4, 0.2, Vec3(90, 60, 600));
  const Vec3 c = cTg * kLayout.sources_in_g()[1];
  const double r = 1.75;
  for (bool right : {true, false}) {
    double area = 0, cx = 0, cy = 0;
    const int n = 4000;
    auto rim = [&](int i) {
      const double a = 2 * kPi * i / n;
      const Vec3 p = c + r * (std::cos(a) * cTg.linear().col(0) + std::sin(a) * cTg.linear().col(1));
      return right ? kModel.project_right(p) : kModel.project_left(p);
    };
    for (int i = 0; i < n; ++i) {
      const Vec2 p = rim(i), q = rim(i + 1);
      const double cr = p.x() * q.y() - q.x() * p.y();
      area += cr, cx += (p.x() + q.x()) * cr, cy += (p.y() + q.y()) * cr;
    }
    const Vec2 centroid(cx / (3 * area), cy / (3 * area));
    const Vec2 got = disc_image_centre(kModel, c, cTg.linear(), r, right);
    EXPECT_NEAR((got - centroid).norm(), 0, 1e-6);
    EXPECT_GT((got - (right ? kModel.project_right(c) : kModel.project_left(c))).norm(), 1e-4);  // a real bias
  }
}

TEST(Eq78, RecoversAnExactPose) {
  Eq78Estimator est(kModel, PoseParams{});
  const Pose truth = pose(-0.2, 0.5, -2.0, Vec3(-60, 45, 710));
  const PoseResult r = est.estimate(detection_of(truth, nullptr, 0, false));
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR((r.cTg.matrix() - truth.matrix()).norm(), 0, 1e-6);
}

TEST(RigidFit, MoreAccurateThanEq78UnderNoise) {
  RigidFitEstimator rigid(kModel, kLayout, PoseParams{});
  Eq78Estimator eq78(kModel, PoseParams{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), xy(-80, 80), z(550, 750);
  double t_rigid = 0, t_eq = 0, r_rigid = 0, r_eq = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose truth = pose(ang(rng), ang(rng), 5 * ang(rng), Vec3(xy(rng), xy(rng), z(rng)));
    const Detection d = detection_of(truth, &rng, 0.02);
    const PoseResult a = rigid.estimate(d), b = eq78.estimate(d);
    ASSERT_TRUE(a.ok && b.ok);
    t_rigid += (a.cTg.translation() - truth.translation()).squaredNorm();
    t_eq += (b.cTg.translation() - truth.translation()).squaredNorm();
    r_rigid += std::pow(rotation_angle_deg(a.cTg.linear(), truth.linear()), 2);
    r_eq += std::pow(rotation_angle_deg(b.cTg.linear(), truth.linear()), 2);
  }
  EXPECT_LT(t_rigid, t_eq);
  EXPECT_LT(r_rigid, r_eq);
}

TEST(RigidFit, RefusesAPartialDetection) {
  RigidFitEstimator est(kModel, kLayout, PoseParams{});
  Detection d = detection_of(pose(0, 0, 0, Vec3(0, 0, 600)));
  d.pairs.pop_back();
  d.error = "only two sources found";
  const PoseResult r = est.estimate(d);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.error, "only two sources found");
}

TEST(RigidFit, RefusesAMislabelledDetection) {
  RigidFitEstimator est(kModel, kLayout, PoseParams{});
  Detection d = detection_of(pose(0.1, 0.2, 0.3, Vec3(10, 10, 650)));
  std::swap(d.pairs[0].right_px, d.pairs[1].right_px);  // A's right view paired with B's left view
  const PoseResult r = est.estimate(d);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("max_rms_px"), std::string::npos) << r.error;
}
