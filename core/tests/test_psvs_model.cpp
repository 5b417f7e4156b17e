// PSVS model: eq. 5-6 values, projection/triangulation round trips, the ML triangulation's optimality.
#include <humanpt/psvs/psvs_model.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <random>

using namespace humanpt;

namespace {
PsvsParams example() { return PsvsParams{}; }  // the defaults are the example values
}  // namespace

TEST(RefractionShift, PaperValuesForOneMillimetreGlass) {
  // Paper, section 2: d = 1 mm, n = 1.5, omega1 = 45 deg gives m = 0.329 mm, l = 0.378 mm.
  const RefractionShift s = refraction_shift(1.0, 1.5, 45.0);
  EXPECT_NEAR(s.m_mm, 0.329, 5e-4);
  EXPECT_NEAR(s.l_mm, 0.378, 5e-4);
}

TEST(RefractionShift, NoGlassNoShift) {
  const RefractionShift s = refraction_shift(0.0, 1.5, 45.0);
  EXPECT_DOUBLE_EQ(s.m_mm, 0.0);
  EXPECT_DOUBLE_EQ(s.l_mm, 0.0);
  // n = 1 (no refraction): the ray is not displaced, m = d cos(90 deg) / cos(45 deg) = 0.
  EXPECT_NEAR(refraction_shift(1.0, 1.0, 45.0).m_mm, 0.0, 1e-12);
}

TEST(PsvsModel, OpticalCentresFollowTheModel) {
  const PsvsModel m(example());
  EXPECT_NEAR(m.right_centre().x(), 50.0, 1e-12);
  EXPECT_NEAR(m.right_centre().z(), -50.0, 1e-12);
  EXPECT_NEAR(m.left_centre().x(), -50.0 - 0.329, 5e-4);
  EXPECT_NEAR(m.left_centre().z(), -50.0 + 0.378, 5e-4);
}

TEST(PsvsModel, ProjectionOfAPointOnTheAxis) {
  const PsvsModel m(example());
  const auto s = m.project(Vec3(0, 0, 600));
  ASSERT_TRUE(s);
  // uR = u0R + au (0 - 50) / (600 + 50)
  EXPECT_NEAR(s->right.x(), 636.2 - 1400.0 * 50 / 650, 1e-9);
  EXPECT_NEAR(s->right.y(), 509.1, 1e-9);
  EXPECT_GT(s->left.x() - 645.8, s->right.x() - 636.2);  // positive disparity
}

TEST(PsvsModel, Eq4InvertsTheProjectionExactly) {
  const PsvsModel m(example());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-150, 150), z(300, 1500);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    const auto s = m.project(p);
    ASSERT_TRUE(s);
    const auto q = m.triangulate_eq4(*s);
    ASSERT_TRUE(q);
    EXPECT_NEAR((*q - p).norm(), 0.0, 1e-8) << "at " << p.transpose();
  }
}

TEST(PsvsModel, GeneralFormWithUnequalIntrinsicsRoundTrips) {
  PsvsParams p = example();
  p.au_left = 1390.0;
  p.av_left = 1412.0;
  const PsvsModel m(p);
  const Vec3 pt(40, -25, 720);
  const auto s = m.project(pt);
  ASSERT_TRUE(s);
  EXPECT_NEAR((*m.triangulate_eq4(*s) - pt).norm(), 0.0, 1e-8);
  EXPECT_NEAR((*m.triangulate_ml(*s) - pt).norm(), 0.0, 1e-8);
}

TEST(PsvsModel, NegativeDisparityIsRefused) {
  const PsvsModel m(example());
  const auto s = *m.project(Vec3(0, 0, 600));
  EXPECT_FALSE(m.triangulate_eq4({s.left, s.right}));  // views swapped
  EXPECT_FALSE(m.triangulate_ml({s.left, s.right}));
}

TEST(PsvsModel, MaximumLikelihoodBeatsEq4UnderNoise) {
  // eq. 4 takes y from the right view only; ML uses all four coordinates. Over many noisy samples its
  // error must be smaller, and its reprojection error never larger (it minimises exactly that).
  const PsvsModel m(example());
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> xy(-100, 100), z(550, 750);
  double se4 = 0, seml = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    StereoPoint s = *m.project(p);
    s.right += Vec2(noise(rng), noise(rng));
    s.left += Vec2(noise(rng), noise(rng));
    const Vec3 a = *m.triangulate_eq4(s), b = *m.triangulate_ml(s);
    se4 += (a - p).squaredNorm();
    seml += (b - p).squaredNorm();
    EXPECT_LE(m.reprojection_error_px(b, s), m.reprojection_error_px(a, s) + 1e-9);
  }
  EXPECT_LT(seml, se4);
}

// The triangulation's covariance against repetition: 4000 noisy projections (0.1 px per coordinate) of
// points at 450 and 700 mm, triangulated by triangulate_ml; the sample covariance against the predicted one
// (each SD along its principal axes within 6 %, the long axis along the line of sight within 1 deg of the
// predicted one), and depth several times less precise than the lateral position.
TEST(PsvsModel, TriangulationCovarianceMatchesTheSpreadOfNoisyTriangulations) {
  const PsvsModel m(example());
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.1);
  for (const Vec3& p : {Vec3(30, -20, 450), Vec3(-60, 40, 700)}) {
    const auto predicted = m.triangulation_covariance(p, 0.1);
    ASSERT_TRUE(predicted);
    const int n = 4000;
    std::vector<Vec3> x;
    Vec3 mean = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      StereoPoint s = *m.project(p);
      s.right += Vec2(noise(rng), noise(rng));
      s.left += Vec2(noise(rng), noise(rng));
      x.push_back(*m.triangulate_ml(s));
      mean += x.back();
    }
    mean /= n;
    Mat3 sample = Mat3::Zero();
    for (const Vec3& v : x) sample += (v - mean) * (v - mean).transpose();
    sample /= n - 1;
    const Eigen::SelfAdjointEigenSolver<Mat3> e(*predicted);
    for (int k = 0; k < 3; ++k) {  // the sample's SD along each predicted principal axis
      const Vec3 axis = e.eigenvectors().col(k);
      const double sd_pred = std::sqrt(e.eigenvalues()(k)), sd_sample = std::sqrt(axis.dot(sample * axis));
      EXPECT_NEAR(sd_sample / sd_pred, 1.0, 0.06) << "axis " << k << " at z " << p.z();
    }
    const Vec3 long_axis = e.eigenvectors().col(2);
    const Eigen::SelfAdjointEigenSolver<Mat3> es(sample);
    EXPECT_LT(std::acos(std::min(1.0, std::abs(long_axis.dot(es.eigenvectors().col(2))))) * 180 / kPi, 1.0) << p.z();
    EXPECT_LT(std::acos(std::min(1.0, std::abs(long_axis.dot(p.normalized())))) * 180 / kPi, 5.0) << p.z();  // the line of sight (from C)
    EXPECT_GT(std::sqrt(e.eigenvalues()(2) / e.eigenvalues()(0)), 3.0) << p.z();
  }
  EXPECT_FALSE(m.triangulation_covariance(Vec3(0, 0, -100), 0.1));  // behind the cameras
}

TEST(PsvsModel, DistortionRoundTrip) {
  PsvsParams p = example();
  p.distortion = {-0.12, 0.05, 0.0008, -0.0005, 0.0};
  const PsvsModel m(p);
  for (const Vec2 q : {Vec2(100, 80), Vec2(640, 512), Vec2(1200, 990)}) {
    EXPECT_NEAR((m.undistort(m.distort(q)) - q).norm(), 0.0, 1e-6) << q.transpose();
  }
  EXPECT_GT((m.distort(Vec2(100, 80)) - Vec2(100, 80)).norm(), 1.0);  // it really distorts
}

TEST(PsvsParams, ValidationNamesTheParameter) {
  PsvsParams p = example();
  p.b_mm = -1;
  try {
    p.validate();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("baseline"), std::string::npos) << e.what();
  }
}

// A misaligned mirror: the left virtual camera turned about its optical centre (psvs.left_rotation_deg).
namespace {
PsvsParams rotated(const Vec3& deg) {
  PsvsParams p = example();
  p.left_rotation_deg = deg;
  return p;
}
}  // namespace

TEST(PsvsModel, RotatedLeftCameraProjectsAsOpenCvDoes) {
  // Independent: OpenCV's projectPoints with the left camera's pose, rvec = rotation of C into the camera
  // (axes^T), tvec = -axes^T O2.
  const Vec3 deg(0.7, -0.4, 1.1);
  const PsvsModel m(rotated(deg));
  const Mat3 axes = Eigen::AngleAxisd(deg2rad(deg.norm()), deg.normalized()).toRotationMatrix();
  const Mat3 Rt = axes.transpose();
  const Vec3 t = -Rt * m.left_centre();
  cv::Matx33d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = Rt(i, j);
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  const cv::Matx33d K(m.au_left(), 0, m.params().u0L, 0, m.av_left(), m.params().v0L, 0, 0, 1);
  std::vector<cv::Point3d> X{{0, 0, 600}, {120, -80, 450}, {-150, 100, 1200}};
  std::vector<cv::Point2d> uv;
  cv::projectPoints(X, rvec, cv::Vec3d(t.x(), t.y(), t.z()), K, cv::noArray(), uv);
  for (size_t i = 0; i < X.size(); ++i) {
    const Vec2 ours = m.project_left(Vec3(X[i].x, X[i].y, X[i].z));
    EXPECT_NEAR(ours.x(), uv[i].x, 1e-9);
    EXPECT_NEAR(ours.y(), uv[i].y, 1e-9);
  }
  // The right view is untouched, and the rotation matters: a degree is ~24 px.
  const PsvsModel parallel(example());
  EXPECT_NEAR((m.project_right(Vec3(10, 20, 600)) - parallel.project_right(Vec3(10, 20, 600))).norm(), 0, 1e-12);
  EXPECT_GT((m.project_left(Vec3(10, 20, 600)) - parallel.project_left(Vec3(10, 20, 600))).norm(), 10);
}

TEST(PsvsModel, RotatedLeftCameraRectifiesAndTriangulatesExactly) {
  const PsvsModel m(rotated(Vec3(-0.9, 0.5, 0.6)));
  const PsvsModel parallel(example());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> xy(-150, 150), z(300, 1500);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    const auto s = m.project(p);
    ASSERT_TRUE(s);
    // The rectified left pixel is where the parallel camera sees the point; unrectify undoes it.
    EXPECT_NEAR((m.rectify_left(s->left) - parallel.project_left(p)).norm(), 0, 1e-8);
    EXPECT_NEAR((m.unrectify_left(m.rectify_left(s->left)) - s->left).norm(), 0, 1e-9);
    const auto q4 = m.triangulate_eq4(*s), qml = m.triangulate_ml(*s);
    ASSERT_TRUE(q4 && qml);
    EXPECT_NEAR((*q4 - p).norm(), 0.0, 1e-7) << "at " << p.transpose();
    EXPECT_NEAR((*qml - p).norm(), 0.0, 1e-7) << "at " << p.transpose();
    EXPECT_LT(m.reprojection_error_px(*qml, *s), 1e-6);
  }
}

TEST(PsvsModel, RotatedLeftCameraMlIsAsGoodAsOnAnAlignedRig) {
  // Under the same pixel noise the general model's ML triangulation errs as much as the aligned rig's.
  const PsvsModel m(rotated(Vec3(1.5, -1.0, 2.0))), aligned(example());
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> xy(-100, 100), z(500, 800);
  double se_rot = 0, se_par = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    const Vec2 n[2] = {Vec2(noise(rng), noise(rng)), Vec2(noise(rng), noise(rng))};
    const auto a = m.project(p), b = aligned.project(p);
    ASSERT_TRUE(a && b);
    const auto qa = m.triangulate_ml({a->right + n[0], a->left + n[1]});
    const auto qb = aligned.triangulate_ml({b->right + n[0], b->left + n[1]});
    ASSERT_TRUE(qa && qb);
    se_rot += (*qa - p).squaredNorm(), se_par += (*qb - p).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(se_rot / se_par), 1.0, 0.05);
}

TEST(PsvsParams, LeftRotationIsRangeChecked) {
  PsvsParams p = rotated(Vec3(0, 6, 0));
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.left_rotation_deg = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.left_rotation_deg = Vec3(0.3, -0.2, 4.0);
  EXPECT_NO_THROW(p.validate());
}
