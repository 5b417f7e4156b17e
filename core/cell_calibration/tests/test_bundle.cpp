// The TOB-only bundle adjustment against the simulator's truth: the cell as built differs from its
// nominal config (baseline +0.3 %, image centres by 1-2 px, the layout by 0.05 mm, the mount by 2 mm and
// 0.4 deg); from the nominal values and ViSP's closed-form hand-eye, the fit must land on the truth within
// its own standard deviations, and within the targets (baseline 0.1 %, layout 0.05 mm).
#include <humanpt/cell_calibration/bundle.hpp>
#include <humanpt/cell_calibration/check.hpp>

#include "sim_cell.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace humanpt::cellcal {
namespace {

struct Fixture {
  Config config = test::sim_config(test::kTruthSection);
  test::CellTruth truth = test::truth_of(config);
  AcquisitionResult acq = test::acquire_stations(config, 15);
  Campaign campaign = campaign_from(acq);
  Pose wTg_true = acq.captures.front().truths.front().wTg;
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(Bundle, RecoversTheSimulatedCellWithinItsSds) {
  const Fixture& f = fixture();
  ASSERT_TRUE(f.acq.completed()) << f.acq.end_detail;
  ASSERT_EQ(f.campaign.observations.size(), 15u) << (f.campaign.skipped.empty() ? "" : f.campaign.skipped.front());
  const PsvsParams nominal = PsvsParams::from_config(f.config.section("psvs"));
  const CellEstimate start =
      initial_estimate(f.campaign.observations, f.campaign.station_wTf, f.campaign.station_cTg, nominal);
  const BundleResult r = adjust_cell(f.campaign.observations, start);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.sd.has_value()) << r.message;
  const CellEstimate& e = r.estimate;
  const CellSd& sd = *r.sd;
  std::printf("rms %.4f px (start %.3f px), sigma %.4f px, %d coords, %d params, %d iterations\n", r.rms_px,
              r.start_rms_px, r.sigma_px, r.observations, r.parameters, r.iterations);
  const PsvsParams& t = f.truth.psvs;
  const struct {
    const char* name;
    double est, truth, sd;
  } p[] = {{"au", e.psvs.au, t.au, sd.au},     {"av", e.psvs.av, t.av, sd.av},       {"u0R", e.psvs.u0R, t.u0R, sd.u0R},
           {"v0R", e.psvs.v0R, t.v0R, sd.v0R}, {"u0L", e.psvs.u0L, t.u0L, sd.u0L}, {"v0L", e.psvs.v0L, t.v0L, sd.v0L},
           {"b", e.psvs.b_mm, t.b_mm, sd.b_mm}};
  for (const auto& q : p) {
    std::printf("%-4s %.4f truth %.4f error %+.4f sd %.4f\n", q.name, q.est, q.truth, q.est - q.truth, q.sd);
    EXPECT_LT(std::abs(q.est - q.truth), 3.5 * q.sd) << q.name;
    EXPECT_GT(q.sd, 0) << q.name;
  }
  // Targets: baseline within 0.1 %.
  EXPECT_LT(std::abs(e.psvs.b_mm - t.b_mm) / t.b_mm, 1e-3);
  // ^F T_C.
  const Pose d = f.truth.fTc.inverse() * e.fTc;
  const Vec3 dt = e.fTc.translation() - f.truth.fTc.translation();
  const Eigen::AngleAxisd dr(Mat3(e.fTc.linear() * f.truth.fTc.linear().transpose()));
  const Vec3 rv = dr.angle() * dr.axis();
  std::printf("fTc error %.4f %.4f %.4f mm (sd %.4f %.4f %.4f), rotation %.4f deg (%.4f %.4f %.4f; sd %.4f %.4f %.4f)\n",
              dt.x(), dt.y(), dt.z(), sd.fTc_t_mm.x(), sd.fTc_t_mm.y(), sd.fTc_t_mm.z(),
              rotation_angle_deg(d.linear(), Mat3::Identity()), rad2deg(rv.x()), rad2deg(rv.y()), rad2deg(rv.z()),
              sd.fTc_r_deg.x(), sd.fTc_r_deg.y(), sd.fTc_r_deg.z());
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(dt[i]), 3.5 * sd.fTc_t_mm[i]) << "fTc t" << i;
    EXPECT_LT(std::abs(rad2deg(rv[i])), 3.5 * sd.fTc_r_deg[i]) << "fTc r" << i;
  }
  // The as-built layout in G.
  const auto lt = f.truth.layout.sources_in_g();
  const auto le = e.layout_g();
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 err = le[i] - lt[i];
    worst = std::max(worst, err.norm());
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 3.5 * sd.layout_g_mm[i][k] + 1e-6) << "source " << i << " axis " << k;
  }
  std::printf("layout worst error %.4f mm\n", worst);
  EXPECT_LT(worst, 0.05);
  // The TOB in W.
  const Pose g = e.wTg();
  const auto truth_g = f.truth.layout.sources_in_g();
  for (int i = 0; i < 3; ++i) {
    const Vec3 err = e.wP_mm[i] - f.wTg_true * truth_g[i];
    std::printf("source %d in W error %+.4f %+.4f %+.4f sd %.4f %.4f %.4f\n", i, err.x(), err.y(), err.z(),
                sd.wP_mm[i].x(), sd.wP_mm[i].y(), sd.wP_mm[i].z());
  }
  std::printf("TOB sd %.4f %.4f %.4f mm\n", sd.wTg_t_mm.x(), sd.wTg_t_mm.y(), sd.wTg_t_mm.z());
  std::printf("TOB error %.4f mm, %.4f deg\n", (g.translation() - f.wTg_true.translation()).norm(),
              rotation_angle_deg(g.linear(), f.wTg_true.linear()));
  // The SDs describe the blob noise (here about 0.004 px); the renderer's and detector's own systematic
  // error, about 0.002 px in disparity (6 um in depth at 600 mm), is not in them: a floor of 0.01 mm.
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(g.translation()[k] - f.wTg_true.translation()[k]), 3.5 * sd.wTg_t_mm[k] + 0.01) << "TOB axis " << k;
  // The fit explains the images down to the blob noise.
  EXPECT_LT(r.rms_px, 0.2);
  EXPECT_LT(r.rms_px, 0.2 * r.start_rms_px);
}

// The SDs themselves: exact projections of a known cell plus Gaussian noise of known sigma, 40 trials
// from perturbed start values. The normalised errors (error / SD) must scatter with unit variance.
TEST(Bundle, SdsMatchTheScatterOfRepeatedFits) {
  const Fixture& f = fixture();
  CellEstimate truth;
  truth.psvs = f.truth.psvs;
  truth.fTc = f.truth.fTc;
  const auto lg = f.truth.layout.sources_in_g();
  for (int i = 0; i < 3; ++i) truth.wP_mm[i] = f.wTg_true * lg[i];
  const PsvsModel model(truth.psvs);
  std::mt19937 rng(7);
  const double sigma_px = 0.05;
  std::normal_distribution<double> noise(0, sigma_px);
  const int trials = 40;
  std::vector<double> z2(5, 0.0);  // b, fTc x, fTc rot x, layout A x, TOB y
  for (int k = 0; k < trials; ++k) {
    std::vector<StationObservation> obs;
    for (std::size_t s = 0; s < f.campaign.station_wTf.size(); ++s) {
      StationObservation o{static_cast<int>(s), f.campaign.station_wTf[s], {}};
      const Pose cTw = (o.wTf * truth.fTc).inverse();
      for (int i = 0; i < 3; ++i) {
        SourcePair p;
        p.label = static_cast<SourceLabel>(i);
        const Vec3 pc = cTw * truth.wP_mm[i];
        p.right_px = model.project_right(pc) + Vec2(noise(rng), noise(rng));
        p.left_px = model.project_left(pc) + Vec2(noise(rng), noise(rng));
        o.pairs.push_back(p);
      }
      obs.push_back(o);
    }
    // Start: nominal PSVS, the mount off by 3 mm / 0.5 deg, the sources off by 2 mm.
    CellEstimate start = truth;
    start.psvs = PsvsParams::from_config(f.config.section("psvs"));
    start.fTc = truth.fTc * from_state({3, -2, 2, 0.5, -0.3, 0.4});
    for (int i = 0; i < 3; ++i) start.wP_mm[i] += Vec3(2, -1.5, 1) * (i + 1) / 3.0;
    BundleOptions bo;
    bo.huber_px = 0;  // Gaussian noise: plain least squares
    const BundleResult r = adjust_cell(obs, start, bo);
    ASSERT_TRUE(r.converged && r.sd) << r.message;
    const CellSd& sd = *r.sd;
    const Eigen::AngleAxisd dr(Mat3(r.estimate.fTc.linear() * truth.fTc.linear().transpose()));
    const double e[5] = {r.estimate.psvs.b_mm - truth.psvs.b_mm, r.estimate.fTc.translation().x() - truth.fTc.translation().x(),
                         rad2deg((dr.angle() * dr.axis()).x()), r.estimate.layout_g()[0].x() - lg[0].x(),
                         r.estimate.wTg().translation().y() - f.wTg_true.translation().y()};
    const double s[5] = {sd.b_mm, sd.fTc_t_mm.x(), sd.fTc_r_deg.x(), sd.layout_g_mm[0].x(), sd.wTg_t_mm.y()};
    for (int j = 0; j < 5; ++j) z2[j] += e[j] * e[j] / (s[j] * s[j]) / trials;
    EXPECT_NEAR(r.sigma_px, sigma_px, 0.25 * sigma_px);
  }
  const char* names[5] = {"b", "fTc x", "fTc rot x", "layout A x", "TOB y"};
  for (int j = 0; j < 5; ++j) {
    std::printf("%-10s mean (error/SD)^2 over %d fits: %.2f\n", names[j], trials, z2[j]);
    // chi-square with 40 dof / 40: 95 % within [0.6, 1.5]
    EXPECT_GT(z2[j], 0.5) << names[j];
    EXPECT_LT(z2[j], 1.7) << names[j];
  }
}

TEST(Bundle, TooFewObservationsAreRefused) {
  const Fixture& f = fixture();
  std::vector<StationObservation> one(f.campaign.observations.begin(), f.campaign.observations.begin() + 1);
  const CellEstimate start = initial_estimate(f.campaign.observations, f.campaign.station_wTf, f.campaign.station_cTg,
                                              PsvsParams::from_config(f.config.section("psvs")));
  try {
    adjust_cell(one, start);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("12 image coordinates for 22 free parameters"), std::string::npos) << e.what();
  }
  EXPECT_THROW(handeye_visp({f.campaign.station_wTf[0], f.campaign.station_wTf[1]},
                            {f.campaign.station_cTg[0], f.campaign.station_cTg[1]}),
               std::invalid_argument);
}

}  // namespace
}  // namespace humanpt::cellcal

namespace humanpt::cellcal {
namespace {

// check-cell: the fixture's calibration as the reference; a short station set on the same cell passes,
// on a cell whose mount or mirror has moved it fails.
struct Reference {
  CellEstimate cell;
  double sigma_px = 0;
};
const Reference& reference() {
  static const Reference r = [] {
    const Fixture& f = fixture();
    const CellEstimate start = initial_estimate(f.campaign.observations, f.campaign.station_wTf, f.campaign.station_cTg,
                                                PsvsParams::from_config(f.config.section("psvs")));
    const BundleResult b = adjust_cell(f.campaign.observations, start);
    return Reference{b.estimate, b.sigma_px};
  }();
  return r;
}

CheckResult check_with_truth(const std::string& truth_section) {
  const Config c = test::sim_config(truth_section);
  const AcquisitionResult a = test::acquire_stations(c, 5);
  EXPECT_TRUE(a.completed()) << a.end_detail;
  EXPECT_TRUE(a.robot_stopped);
  const Campaign cam = campaign_from(a);
  EXPECT_EQ(cam.observations.size(), 5u);
  const CheckResult r = check_cell(cam.observations, reference().cell, reference().sigma_px);
  std::printf("%s\n", r.verdict.c_str());
  return r;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CheckCell, TheUnchangedCellPasses) {
  const CheckResult r = check_with_truth(test::kTruthSection);
  EXPECT_FALSE(r.drifted) << r.verdict;
  EXPECT_LT(r.rms_px, r.max_rms_px);
  EXPECT_DOUBLE_EQ(r.max_rms_px, 0.25) << "3 x sigma is below the 0.25 px floor here";
}

TEST(CheckCell, AMountMovedByHalfAMillimetreIsDrift) {
  const CheckResult r = check_with_truth(
      replaced(test::kTruthSection, "fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]", "fTc: [2.0, -2.0, 121.2, 0.35, -0.4, 0.25]"));
  EXPECT_TRUE(r.drifted) << r.verdict;
  EXPECT_NE(r.verdict.find("DRIFT"), std::string::npos);
}

TEST(CheckCell, AMountTurnedByAFifthOfADegreeIsDriftOfThePsvsOrMount) {
  const CheckResult r = check_with_truth(
      replaced(test::kTruthSection, "fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]", "fTc: [1.5, -2.0, 121.2, 0.35, -0.2, 0.25]"));
  EXPECT_TRUE(r.drifted) << r.verdict;
  EXPECT_NE(r.verdict.find("the PSVS (a mirror, the lens) or the camera's mount"), std::string::npos) << r.verdict;
}

TEST(CheckCell, AMirrorTiltMovingTheLeftViewByOnePixelIsDrift) {
  // A mirror turned about the camera's x axis by 0.04 deg moves the left view's rows by 1 px (au 1400).
  const CheckResult r = check_with_truth(replaced(test::kTruthSection, "v0L: 512.6", "v0L: 513.6"));
  EXPECT_TRUE(r.drifted) << r.verdict;
  EXPECT_NE(r.verdict.find("the PSVS (a mirror, the lens) or the camera's mount"), std::string::npos) << r.verdict;
}

}  // namespace
}  // namespace humanpt::cellcal
