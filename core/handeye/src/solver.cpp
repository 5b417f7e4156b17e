// The hand-eye pipeline (solver.hpp): target poses per station, the motions' conditioning, the closed forms,
// the refinement, and the numbers that say how far to trust the result.
#include "format.hpp"

#include <humanpt/handeye/solver.hpp>

#include "refine.hpp"
#include "target_order.hpp"

#include <humanpt/camera_calibration/zhang.hpp>

#include <opencv2/calib3d.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>

namespace humanpt::handeye {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// cTo from one station's observations (pixels: through the camera model whose optical centre is at view_mm
// in C); false when it cannot be found.
bool target_pose(const Station& s, const calib::CameraModel* cam, double scale, Pose& cTo, const Vec3& view_mm) {
  cTo = Pose::Identity();
  if (!s.image_px.empty()) {
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> ray;
    for (std::size_t i = 0; i < s.target_mm.size(); ++i) {
      const Vec3 P = scale * s.target_mm[i];
      obj.emplace_back(P.x(), P.y(), P.z());
      ray.push_back(cam->unproject(cv::Point2d(s.image_px[i].x(), s.image_px[i].y())));
    }
    cv::Mat rvec, tvec;
    bool ok = false;
    try {
      ok = cv::solvePnP(obj, ray, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) return false;
    const Vec3 w(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
    cTo.linear() = rotation_from_vector(w);
    cTo.translation() = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)) + view_mm;
  } else {
    Eigen::Matrix3Xd src(3, s.target_mm.size()), dst(3, s.target_mm.size());
    for (std::size_t i = 0; i < s.target_mm.size(); ++i) src.col(i) = scale * s.target_mm[i], dst.col(i) = s.camera_mm[i];
    cTo.matrix() = Eigen::umeyama(src, dst, false);
  }
  return cTo.matrix().allFinite() && cTo.translation().norm() < 1e7;
}

// Spread of the target's pose in the base implied by fTc, over `use`: RMS position and angle to the mean.
void target_spread(const std::vector<Pose>& bTf, const std::vector<Pose>& cTo, const std::vector<int>& use,
                   const Pose& fTc, Pose& mean, double& mm, double& deg) {
  PoseMean pm;
  for (int i : use) pm.add(bTf[i] * fTc * cTo[i]);
  mean = pm.mean();
  double s_mm = 0, s_deg = 0;
  for (int i : use) {
    const Pose b = bTf[i] * fTc * cTo[i];
    s_mm += (b.translation() - mean.translation()).squaredNorm();
    s_deg += std::pow(rotation_angle_deg(b.linear(), mean.linear()), 2);
  }
  mm = std::sqrt(s_mm / use.size()), deg = std::sqrt(s_deg / use.size());
}

struct Prepared {
  const std::vector<Station>* stations;
  const calib::CameraModel* camera;
  bool pixels;
  std::vector<Pose> bTf, cTo;  // per input station (cTo valid only for used ones)
  std::vector<int> used;
  double pixel_sigma = 1.0;    // pooled PnP residual SD (pixels), the corners' own noise
  const calib::CameraModel* file_camera = nullptr;  // the given intrinsics: the prior's mean (camera: the current ones)
  Vec3 view_mm = Vec3::Zero();  // pixels: the camera model's optical centre in C (SolverOptions::view_centre_mm)
};

double rms_of(const Prepared& P, const std::vector<int>& use, const Pose& fTc, const Pose& bTo, double scale,
              std::vector<double>* per_station = nullptr, const calib::CameraModel* camera = nullptr) {
  const calib::CameraModel* cam = camera ? camera : P.camera;  // null for 3D stations
  double ss = 0;
  int n = 0;
  for (int i : use) {
    double si = 0;
    int ni = 0;
    if (P.pixels) {
      for (const Vec2& r : detail::residuals_px((*P.stations)[i], *cam, fTc, bTo, scale, P.view_mm)) si += r.squaredNorm(), ++ni;
    } else {
      for (const Vec3& r : detail::residuals_3d((*P.stations)[i], fTc, bTo, scale)) si += r.squaredNorm(), ++ni;
    }
    if (per_station) per_station->push_back(std::sqrt(si / std::max(1, ni)));
    ss += si, n += ni;
  }
  return std::sqrt(ss / std::max(1, n));
}

// Huber scale from the residuals at a start: 3 robust SDs (MAD), at least 1 px (or 1 sigma_3d).
double huber_scale(const Prepared& P, const SolverOptions& o, const std::vector<int>& use, const Pose& fTc,
                   const Pose& bTo, double scale) {
  std::vector<double> a;
  for (int i : use) {
    if (P.pixels) {
      for (const Vec2& r : detail::residuals_px((*P.stations)[i], *P.camera, fTc, bTo, scale, P.view_mm)) a.push_back(std::abs(r.x())), a.push_back(std::abs(r.y()));
    } else {
      for (const Vec3& r : detail::shaped_residuals_3d((*P.stations)[i], fTc, bTo, scale))
        for (int k = 0; k < 3; ++k) a.push_back(std::abs(r(k)) / o.sigma_3d_mm);
    }
  }
  return std::max(1.0, 3.0 * 1.4826 * median(a));
}

detail::RefineResult run_refine(const Prepared& P, const SolverOptions& o, const std::vector<int>& use, const Pose& fTc,
                                const Pose& bTo, double scale, bool free_scale, bool covariance, bool components = false) {
  detail::RefineProblem rp;
  rp.stations = P.stations, rp.use = use, rp.camera = P.camera, rp.pixels = P.pixels, rp.sigma_3d_mm = o.sigma_3d_mm, rp.view_mm = P.view_mm;
  rp.free_scale = free_scale, rp.scale = scale, rp.fTc = fTc, rp.bTo = bTo;
  const bool arm = o.robot_sd_mm > 0 && o.robot_sd_deg > 0;
  if (arm) rp.robot_sd_mm = o.robot_sd_mm, rp.robot_sd_deg = o.robot_sd_deg, rp.pixel_sigma = P.pixels ? P.pixel_sigma : 1.0;
  rp.intrinsics_cov = &o.intrinsics_covariance;
  if (P.pixels) {
    rp.intrinsics = o.refine_intrinsics, rp.prior_camera = *P.file_camera;
    if (o.refine_intrinsics != IntrinsicsMode::fixed) rp.pixel_sigma = P.pixel_sigma;  // whitened, to weigh against the prior
  }
  const bool whitened = arm || (P.pixels && o.refine_intrinsics != IntrinsicsMode::fixed);
  // Two rounds: the first from the closed form with a loss scaled to its residuals, the second with a
  // loss scaled to the refined residuals (an outlier station is then down-weighted, not fitted).
  rp.huber = huber_scale(P, o, use, fTc, bTo, scale) / (whitened ? rp.pixel_sigma : 1.0);
  detail::RefineResult r = detail::refine(rp);
  if (!r.ok) return r;
  rp.fTc = r.fTc, rp.bTo = r.bTo, rp.scale = r.scale, rp.covariance = covariance, rp.variance_components = components;
  if (P.pixels) rp.camera = &r.camera;  // refined intrinsics: the second round starts from the first's
  // Whitened (the arm modelled, or the intrinsics refined against their prior), the residuals of the start no
  // longer say their scale.
  rp.huber = whitened ? 3.0 : huber_scale(P, o, use, r.fTc, r.bTo, r.scale);
  return detail::refine(rp);
}

// Closed forms on `order` (station indices in this order) and the refinement from the best of them.
struct CoreResult {
  std::vector<MethodResult> methods;
  std::vector<int> closed_form_stations;
  std::string start;
  detail::RefineResult refined;
};

// Every closed form on `order`, with the spread and residual each implies; `best` the index of the one with
// the smallest position spread (-1: none worked), `cf_stations` the stations they used.
std::vector<MethodResult> closed_forms_on(const Prepared& P, const SolverOptions& o, const std::vector<int>& order, int& best,
                                          std::vector<int>* cf_stations = nullptr) {
  std::vector<MethodResult> methods;
  std::vector<Pose> bTf, cTo;
  for (int i : order) bTf.push_back(P.bTf[i]), cTo.push_back(P.cTo[i]);
  std::vector<int> kept = stations_with_rotation(bTf, o.min_pair_rotation_deg);
  if (kept.size() < 3) {
    kept.resize(order.size());
    std::iota(kept.begin(), kept.end(), 0);
  }
  std::vector<Pose> kb, kc;
  for (int k : kept) {
    kb.push_back(bTf[k]), kc.push_back(cTo[k]);
    if (cf_stations) cf_stations->push_back(order[k]);
  }
  const std::vector<ClosedFormResult> cf = closed_form_solutions(kb, kc);
  best = -1;
  for (const auto& s : cf) {
    MethodResult m;
    m.solution = s;
    if (s.ok) {
      target_spread(P.bTf, P.cTo, order, s.fTc, m.bTo, m.spread_mm, m.spread_deg);
      m.rms = rms_of(P, order, s.fTc, m.bTo, 1.0);
      if (!std::isfinite(m.rms)) {
        m.solution.ok = false, m.solution.failure = "puts the target behind the camera";
      } else if (best < 0 || m.spread_mm < methods[best].spread_mm) {
        best = static_cast<int>(methods.size());
      }
    }
    methods.push_back(m);
  }
  return methods;
}

CoreResult solve_core(const Prepared& P, const SolverOptions& o, const std::vector<int>& order, bool covariance,
                      bool components = false) {
  CoreResult c;
  int best = -1;
  c.methods = closed_forms_on(P, o, order, best, &c.closed_form_stations);
  if (best < 0) {
    std::string why = "no closed-form method gave a solution:";
    for (const auto& m : c.methods) why += " " + m.solution.method + " " + m.solution.failure + ";";
    throw DegenerateInput(why + " check that the poses are the flange in the base (not the inverse) and in metres (ViSP) or mm (CSV)");
  }
  c.start = c.methods[best].solution.method;
  c.refined = run_refine(P, o, order, c.methods[best].solution.fTc, c.methods[best].bTo, 1.0, o.free_scale, covariance, components);
  if (!c.refined.ok) throw DegenerateInput("the refinement failed: " + c.refined.message);
  return c;
}

// Station k predicted from fTc and bTo solved without it (HeldOut): the target's pose seen from k against
// the predicted one, in B, and k's own residual under the prediction. False when k's target pose is not found.
struct HeldOutSums {
  int n = 0;
  double mm2 = 0, deg2 = 0, res2 = 0, worst_mm = 0;
  std::vector<double> per_mm, per_deg;
  explicit HeldOutSums(std::size_t stations = 0) : per_mm(stations, NAN), per_deg(stations, NAN) {}
  // `camera`: the intrinsics the solution was made with (a closed form's: the file's; a refinement's: its own).
  void add(const Prepared& P, int k, const Pose& fTc, const Pose& bTo, double scale, const calib::CameraModel* camera) {
    Pose cTo;
    if (!target_pose((*P.stations)[k], camera, scale, cTo, P.view_mm)) return;
    const double res = rms_of(P, {k}, fTc, bTo, scale, nullptr, camera);
    if (!std::isfinite(res)) return;
    const auto [mm, deg] = pose_difference(P.bTf[k] * fTc * cTo, bTo);
    ++n, mm2 += mm * mm, deg2 += deg * deg, res2 += res * res, worst_mm = std::max(worst_mm, mm);
    per_mm[std::size_t(k)] = mm, per_deg[std::size_t(k)] = deg;
  }
  HeldOut result() const {
    HeldOut h;
    h.done = n > 0, h.stations = n, h.per_station_mm = per_mm, h.per_station_deg = per_deg;
    if (n == 0) h.reason = "no station could be predicted";
    else h.rms_mm = std::sqrt(mm2 / n), h.rms_deg = std::sqrt(deg2 / n), h.rms_residual = std::sqrt(res2 / n), h.worst_mm = worst_mm;
    return h;
  }
};

// The motions' conditioning: largest rotation between stations and the spread of the motion axes (in F).
void motion_geometry(const std::vector<Pose>& bTf, const std::vector<int>& used, double min_rot_deg,
                     double& largest_deg, double& axis_spread_deg, int& pairs) {
  largest_deg = 0, axis_spread_deg = 0, pairs = 0;
  std::vector<Vec3> axes;
  for (std::size_t a = 0; a < used.size(); ++a)
    for (std::size_t b = a + 1; b < used.size(); ++b) {
      const Eigen::AngleAxisd m(Mat3(bTf[used[a]].linear().transpose() * bTf[used[b]].linear()));
      largest_deg = std::max(largest_deg, rad2deg(m.angle()));
      if (rad2deg(m.angle()) >= min_rot_deg) axes.push_back(m.axis());
    }
  pairs = static_cast<int>(axes.size());
  if (axes.empty()) return;
  Mat3 S = Mat3::Zero();
  for (const Vec3& a : axes) S += a * a.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> es(S);
  const Vec3 main_axis = es.eigenvectors().col(2);
  for (const Vec3& a : axes) axis_spread_deg = std::max(axis_spread_deg, rad2deg(std::acos(std::min(1.0, std::abs(a.dot(main_axis))))));
}

PoseUncertainty state_uncertainty(const Pose& fTc, const Eigen::Matrix<double, 6, 6>& cov) {
  PoseUncertainty u;
  for (int i = 0; i < 3; ++i) {
    u.sd_local[i] = std::sqrt(std::max(0.0, cov(i, i)));
    u.sd_local[3 + i] = rad2deg(std::sqrt(std::max(0.0, cov(3 + i, 3 + i))));
  }
  // The state vector's covariance through the numerical Jacobian of to_state at fTc.
  Eigen::Matrix<double, 6, 6> J;
  const auto s0 = to_state(fTc).as_array();
  for (int k = 0; k < 6; ++k) {
    const double h = k < 3 ? 1e-4 : 1e-7;
    Pose p = fTc;
    if (k < 3) p.translation()(k) += h;
    else p.linear() = rotation_from_vector(Vec3::Unit(k - 3) * h) * fTc.linear();
    const auto s1 = to_state(p).as_array();
    for (int r = 0; r < 6; ++r) J(r, k) = (s1[r] - s0[r]) / h;
  }
  const Eigen::Matrix<double, 6, 6> cs = J * cov * J.transpose();
  for (int i = 0; i < 6; ++i) u.sd_state[i] = std::sqrt(std::max(0.0, cs(i, i)));
  return u;
}

// Förstner's variance component estimation: three groups (the observations, the arm's translation priors,
// its rotation priors), each SD multiplied by sqrt(v'Pv / r) of its group, the fit redone, until the factors
// settle. The groups are separable because a station's points fix its camera pose in 6 dof many times over
// (their redundancy is the pixel group's), while the arm's priors carry the disagreement between stations
// (about 6 n - 12 of redundancy), and the flange's rotation error turns the target's orientation in the base
// while its translation error does not.
VarianceEstimate estimate_variances(Prepared& P, SolverOptions& o) {
  VarianceEstimate v;
  v.done = true;
  if (!(o.robot_sd_mm > 0 && o.robot_sd_deg > 0)) o.robot_sd_mm = 1.0, o.robot_sd_deg = 0.1;
  const double floor_mm = 1e-4, floor_deg = 1e-5;  // a component at its floor: the data show no such error
  double& obs_sd = P.pixels ? P.pixel_sigma : o.sigma_3d_mm;
  const double start_mm = o.robot_sd_mm, start_deg = o.robot_sd_deg;
  constexpr int kMaxIterations = 50;
  for (v.iterations = 1; v.iterations <= kMaxIterations; ++v.iterations) {
    const CoreResult c = solve_core(P, o, P.used, false, true);
    const detail::VarianceGroups& g = c.refined.components;
    v.note.clear();  // what the last fit says
    if (!g.done) {
      v.note = "the variance components could not be computed (singular normal equations); the start values were kept";
      break;
    }
    std::array<double, 3> f{};
    for (int k = 0; k < 3; ++k) {
      v.redundancy[k] = g.redundancy[k];
      // An arm SD that has shrunk to a tenth of its start loses its redundancy as its prior tightens: the data
      // show no such error (an exact arm), so it goes to the floor rather than being reported as unestimable.
      const double sd_now = k == 1 ? o.robot_sd_mm : o.robot_sd_deg, sd_start = k == 1 ? start_mm : start_deg;
      if (k > 0 && g.redundancy[k] < 1.0 && sd_now < 0.1 * sd_start) {
        f[k] = 0;
        continue;
      }
      if (g.redundancy[k] < 1.0) {  // a group the other parameters absorb: nothing to estimate it from
        f[k] = 1.0;
        static const char* const kGroup[3] = {"the observations' SD", "the arm's translation SD", "the arm's rotation SD"};
        v.note = detail::format("%s has a redundancy of %.2f (below 1: the data hardly show it) and was left at its last value", kGroup[k],
                                g.redundancy[k]);
        continue;
      }
      f[k] = g.vtpv[k] / g.redundancy[k];
    }
    obs_sd *= std::sqrt(f[0]);
    const double mm = std::max(floor_mm, o.robot_sd_mm * std::sqrt(f[1])), deg = std::max(floor_deg, o.robot_sd_deg * std::sqrt(f[2]));
    const bool settled = std::abs(f[0] - 1) < 1e-3 && (std::abs(f[1] - 1) < 1e-3 || mm == floor_mm) && (std::abs(f[2] - 1) < 1e-3 || deg == floor_deg);
    o.robot_sd_mm = mm, o.robot_sd_deg = deg;
    if (settled) {
      v.converged = true;
      break;
    }
  }
  v.iterations = std::min(v.iterations, kMaxIterations);
  if (!v.converged && v.note.empty()) v.note = detail::format("not settled after %d iterations", kMaxIterations);
  v.observation_sd = obs_sd, v.robot_sd_mm = o.robot_sd_mm, v.robot_sd_deg = o.robot_sd_deg;
  return v;
}

// A refinement that predicts left-out stations clearly worse than a closed form fits an error the model
// does not have (per-station errors taken as per-corner ones, a misstated board).
std::optional<Warning> held_out_warning(const HandEyeResult& R) {
  const MethodResult* by_mm = nullptr;
  const MethodResult* by_deg = nullptr;
  for (const MethodResult& m : R.methods) {
    if (!m.solution.ok || !m.held_out.done) continue;
    if (!by_mm || m.held_out.rms_mm < by_mm->held_out.rms_mm) by_mm = &m;
    if (!by_deg || m.held_out.rms_deg < by_deg->held_out.rms_deg) by_deg = &m;
  }
  const HeldOut& h = R.refined_held_out;
  // Clearly: 5 % and a floor worse, and beyond chance. Each left-out station's own measurement noise is in
  // both methods' errors, so the squared errors are compared station by station (a paired test, 2 SE):
  // a target whose per-station orientation is noisy (the TOB's three sources) ranks no method on chance.
  auto beyond_chance = [&](const std::vector<double>& ours, const std::vector<double>& theirs) {
    std::vector<double> d;
    for (std::size_t k = 0; k < ours.size() && k < theirs.size(); ++k)
      if (std::isfinite(ours[k]) && std::isfinite(theirs[k])) d.push_back(ours[k] * ours[k] - theirs[k] * theirs[k]);
    if (d.size() < 3) return false;
    const double mean = std::accumulate(d.begin(), d.end(), 0.0) / double(d.size());
    double ss = 0;
    for (double x : d) ss += (x - mean) * (x - mean);
    return mean > 2 * std::sqrt(ss / double(d.size() - 1) / double(d.size()));
  };
  const bool worse_mm = by_mm && h.done && h.rms_mm > 1.05 * by_mm->held_out.rms_mm + 0.1 &&
                        beyond_chance(h.per_station_mm, by_mm->held_out.per_station_mm);
  const bool worse_deg = by_deg && h.done && h.rms_deg > 1.05 * by_deg->held_out.rms_deg + 0.01 &&
                         beyond_chance(h.per_station_deg, by_deg->held_out.per_station_deg);
  if (!worse_mm && !worse_deg) return std::nullopt;
  std::string what;
  if (worse_mm) what += detail::format("%.2f mm against %s's %.2f mm", h.rms_mm, by_mm->solution.method.c_str(), by_mm->held_out.rms_mm);
  if (worse_deg)
    what += detail::format("%s%.3f deg against %s's %.3f deg", worse_mm ? ", " : "", h.rms_deg, by_deg->solution.method.c_str(), by_deg->held_out.rms_deg);
  return Warning{"the refined fTc predicts a station left out of the fit worse than a closed form (" + what +
                     "): the fit takes an error for something it is not",
                 R.arm_model ? "check the board's size (the scale warning) and the stations the held-out columns flag; compare the held-out table's rows"
                             : "model the arm's pose errors per station (calibrate-handeye does unless --exact-poses), and check the board's size"};
}

}  // namespace

std::pair<double, double> pose_difference(const Pose& a, const Pose& b) {
  return {(a.translation() - b.translation()).norm(), rotation_angle_deg(a.linear(), b.linear())};
}

Mat3 shape_sqrt_information(const Mat3& cov_mm2) {
  const Mat3 S = 0.5 * (cov_mm2 + cov_mm2.transpose());
  const double det = S.determinant();
  const Eigen::LLT<Mat3> llt(S);
  if (!cov_mm2.allFinite() || !(det > 0) || llt.info() != Eigen::Success || (S - cov_mm2).norm() > 1e-9 * cov_mm2.norm())
    throw std::invalid_argument("a 3D point's covariance must be symmetric positive definite");
  // shape = S / c with c = det^(1/3); S = L L' gives shape = (L / sqrt c)(L / sqrt c)', so W = sqrt(c) L^-1
  // has W' W = shape^-1.
  return std::sqrt(std::cbrt(det)) * Mat3(llt.matrixL().solve(Mat3::Identity()));
}

Station station_from_target_pose(const std::string& name, const Pose& bTf, const Pose& cTo, const std::vector<Vec3>& points_mm) {
  Station s;
  s.name = name, s.bTf = bTf, s.target_mm = points_mm;
  for (const Vec3& p : points_mm) s.camera_mm.push_back(cTo * p);
  return s;
}

HandEyeResult calibrate_hand_eye(const std::vector<Station>& input_stations, const calib::CameraModel* camera,
                                 const SolverOptions& options) {
  SolverOptions o = options;  // the variance estimation replaces the SDs
  std::vector<Station> stations = input_stations;  // a turned target's order is put back in this copy
  if (stations.size() < 3)
    throw DegenerateInput("only " + std::to_string(stations.size()) + " station(s): a hand-eye calibration needs at least 3 "
                          "(two motions about different axes); take 10-20");
  const bool pixels = !stations.front().image_px.empty();
  for (const Station& s : stations) {
    if (s.image_px.empty() == s.camera_mm.empty())
      throw std::invalid_argument(s.name + ": give either image_px or camera_mm");
    if (s.image_px.empty() == pixels) throw std::invalid_argument(s.name + ": all stations must be of one kind (pixels or 3D points)");
    const std::size_t obs = pixels ? s.image_px.size() : s.camera_mm.size();
    if (obs != s.target_mm.size()) throw std::invalid_argument(s.name + ": target points and observations differ in number");
    if (obs < (pixels ? 4u : 3u)) throw std::invalid_argument(s.name + ": too few points (pixels: 4, 3D: 3)");
    if (!s.camera_sqrt_info.empty() && s.camera_sqrt_info.size() != s.camera_mm.size())
      throw std::invalid_argument(s.name + ": camera_sqrt_info must have one matrix per camera_mm point");
    for (const Mat3& w : s.camera_sqrt_info)
      if (!w.allFinite()) throw std::invalid_argument(s.name + ": camera_sqrt_info is not finite");
    if (!s.bTf.matrix().allFinite()) throw std::invalid_argument(s.name + ": robot pose is not finite");
  }
  if (pixels && !camera) throw std::invalid_argument("pixel observations need the camera model");
  if (!pixels && o.refine_intrinsics != IntrinsicsMode::fixed)
    throw std::invalid_argument("refining the intrinsics needs pixel observations (these stations are 3D points)");

  HandEyeResult R;
  R.pixels = pixels;
  if (pixels) {
    // A camera model fitted to views that did not reach the image's edges can fold back there (calib::
    // CameraModel::unproject_valid): a corner seen beyond the fold has no ray, and the model cannot put any
    // point there from the right one. Such corners are left out, with a warning.
    for (Station& s : stations) {
      std::size_t kept = 0;
      for (std::size_t k = 0; k < s.image_px.size(); ++k) {
        if (!camera->unproject_valid(cv::Point2d(s.image_px[k].x(), s.image_px[k].y()))) continue;
        s.image_px[kept] = s.image_px[k], s.target_mm[kept] = s.target_mm[k], ++kept;
      }
      if (kept == s.image_px.size()) continue;
      R.warnings.push_back({s.name + detail::format(": %zu of %zu points lie where the camera model folds back (no ray there): left out",
                                                    s.image_px.size() - kept, s.image_px.size()),
                            "recalibrate the camera with views that put the board in those parts of the image"});
      s.image_px.resize(kept), s.target_mm.resize(kept);
    }
  }
  Prepared P{&stations, camera, pixels, {}, {}, {}};
  P.file_camera = camera;
  if (pixels) P.view_mm = o.view_centre_mm;
  if (!P.view_mm.allFinite()) throw std::invalid_argument("view_centre_mm must be finite");
  R.stations.resize(stations.size());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    P.bTf.push_back(stations[i].bTf);
    Pose cTo;
    R.stations[i].name = stations[i].name;
    if (target_pose(stations[i], camera, 1.0, cTo, P.view_mm)) {
      P.used.push_back(static_cast<int>(i));
    } else {
      R.stations[i].used = false;
      R.stations[i].problem = "the target's pose could not be found from its points";
      R.warnings.push_back({stations[i].name + ": " + R.stations[i].problem + " (station left out)",
                            "check the detection in the image"});
    }
    P.cTo.push_back(cTo);
  }
  {
    std::vector<bool> usable(stations.size(), false);
    for (int i : P.used) usable[std::size_t(i)] = true;
    for (const detail::TurnedStation& t : detail::align_target_orders(stations, P.cTo, usable)) {
      Pose cTo;
      if (target_pose(stations[t.index], camera, 1.0, cTo, P.view_mm)) P.cTo[t.index] = cTo;
      R.stations[t.index].turned_deg = t.turn_deg;
      R.warnings.push_back({stations[t.index].name + detail::format(": the target's points were found turned by %d deg against the "
                                                                    "other stations' (the detector cannot tell the board from itself turned); "
                                                                    "put back in their order", t.turn_deg),
                            "nothing to do; if many stations are turned, check the detections (stations.png)"});
    }
  }
  if (P.used.size() < 3)
    throw DegenerateInput("only " + std::to_string(P.used.size()) + " usable station(s): at least 3 are needed; take 10-20");
  if (pixels) {
    // The corners' own noise, free of the robot: each station's PnP residual, pooled with its dof.
    double ss = 0;
    int dof = 0;
    for (int i : P.used) {
      const Station& s = stations[i];
      for (std::size_t k = 0; k < s.target_mm.size(); ++k) {
        const Vec3 q = P.cTo[i] * s.target_mm[k] - P.view_mm;  // in the camera model's own frame
        const cv::Point2d px = camera->project_normalised(q.x() / q.z(), q.y() / q.z());
        ss += std::pow(px.x - s.image_px[k].x(), 2) + std::pow(px.y - s.image_px[k].y(), 2);
      }
      dof += 2 * static_cast<int>(s.target_mm.size()) - 6;
    }
    P.pixel_sigma = std::max(0.01, std::sqrt(ss / std::max(1, dof)));
    R.corner_sigma_px = P.pixel_sigma;
  }
  R.arm_model = (o.robot_sd_mm > 0 && o.robot_sd_deg > 0) || o.estimate_variances;

  int pairs = 0;
  motion_geometry(P.bTf, P.used, o.min_pair_rotation_deg, R.largest_rotation_deg, R.axis_spread_deg, pairs);
  if (pairs == 0)
    throw DegenerateInput(detail::format("the flange barely rotates between stations (largest rotation %.2f deg, %.1f deg needed): "
                              "the camera's position on the flange cannot be found; tilt the flange 20-40 deg about two different axes",
                              R.largest_rotation_deg, o.min_pair_rotation_deg));
  if (R.axis_spread_deg < o.min_axis_spread_deg)
    throw DegenerateInput(detail::format("every motion between stations rotates about parallel axes (within %.2f deg): the camera's "
                              "offset along that axis cannot be found; add stations tilted about a second, perpendicular axis",
                              R.axis_spread_deg));
  if (R.largest_rotation_deg < 30)
    R.warnings.push_back({detail::format("rotation spread too small: the largest rotation between two stations is %.1f deg", R.largest_rotation_deg),
                          "tilt the flange by 30-60 deg between stations (the error of fTc's position grows as the rotations shrink)"});
  if (R.axis_spread_deg < 20)
    R.warnings.push_back({detail::format("the motion axes are nearly parallel (all within %.1f deg of one axis)", R.axis_spread_deg),
                          "add stations rotated about the other two axes of the flange"});
  for (std::size_t a = 0; a < P.used.size(); ++a)
    for (std::size_t b = a + 1; b < P.used.size(); ++b) {
      const auto [mm, deg] = pose_difference(P.bTf[P.used[a]], P.bTf[P.used[b]]);
      if (mm < 5 && deg < 1)
        R.warnings.push_back({stations[P.used[a]].name + " and " + stations[P.used[b]].name +
                                  detail::format(": stations too similar (%.1f mm, %.2f deg apart)", mm, deg),
                              "replace one with a station rotated 20 deg or more from both"});
    }

  if (o.estimate_variances) {
    R.variances = estimate_variances(P, o);
    if (!R.variances.note.empty())
      R.warnings.push_back({"variance estimation: " + R.variances.note, "add stations (each adds 6 to the arm's redundancy)"});
  }

  // The main solution, with the covariance.
  const CoreResult core = solve_core(P, o, P.used, true);
  R.methods = core.methods;
  R.start_method = core.start;
  const detail::RefineResult& F = core.refined;
  R.fTc = F.fTc, R.bTo = F.bTo, R.scale = F.scale, R.rms = F.rms, R.sigma = F.sigma, R.points = F.points;
  R.sd = state_uncertainty(F.fTc, F.cov);
  if (!F.message.empty()) R.warnings.push_back({F.message, "add stations with more varied rotations"});
  if (pixels) {
    IntrinsicsResult& I = R.intrinsics;
    I.mode = o.refine_intrinsics, I.prior = o.intrinsics_covariance.known(), I.full_covariance = I.prior && o.intrinsics_covariance.full;
    I.file = *camera, I.used = F.camera, I.propagated = F.propagated;
    I.fTc_sd_hand_eye_only = state_uncertainty(F.fTc, F.cov_hand_eye);
    const Eigen::Matrix<double, 9, 9>& used_cov = o.refine_intrinsics == IntrinsicsMode::fixed ? o.intrinsics_covariance.cov : F.intrinsics_cov;
    for (int k = 0; k < 9; ++k) {
      I.file_sd[std::size_t(k)] = std::sqrt(std::max(0.0, o.intrinsics_covariance.cov(k, k)));
      I.sd[std::size_t(k)] = std::sqrt(std::max(0.0, used_cov(k, k)));
    }
    P.camera = &R.intrinsics.used;  // the stations' residuals, the scale fit, leave-one-out and shuffles from here on
    if (I.mode != IntrinsicsMode::fixed) {
      // A large change says the camera changed since its calibration, or that the intrinsics absorb another
      // error (a misstated board size moves fx, the arm's pose errors the principal point).
      const double file[4] = {camera->fx, camera->fy, camera->cx, camera->cy}, used[4] = {I.used.fx, I.used.fy, I.used.cx, I.used.cy};
      std::string moved;
      for (int k = 0; k < 4; ++k) {
        const double d = used[k] - file[k], sd = I.file_sd[std::size_t(k)];
        const bool far = sd > 0 ? std::abs(d) > 3 * sd : std::abs(d) > 0.01 * (k < 2 ? file[k] : camera->width);
        if (far) moved += detail::format(" %s %+.2f px%s", calib::kParameterNames[std::size_t(k)], d, sd > 0 ? detail::format(" (%.1f SD)", d / sd).c_str() : "");
      }
      if (!moved.empty())
        R.warnings.push_back({"the refined intrinsics moved far from the camera file's" + std::string(I.prior ? "" : " (no prior: more than 1 %)") + ":" + moved,
                              "recalibrate the camera if it changed (zoom, focus, a knock); otherwise they absorb another error: check the board's "
                              "size (the scale warning), the arm's poses (--robot-sd-mm/--robot-sd-deg), and compare with --refine-intrinsics off"});
    }
  }
  for (int i : core.closed_form_stations) R.stations[i].used_by_closed_form = true;
  for (std::size_t k = 0; k < F.corrections.size() && k < P.used.size(); ++k) {
    const auto& d = F.corrections[k];
    R.stations[P.used[k]].arm_correction_mm = Vec3(d[0], d[1], d[2]).norm();
    R.stations[P.used[k]].arm_correction_deg = rad2deg(Vec3(d[3], d[4], d[5]).norm());
  }

  // The scale the robot's motion implies (always fitted, so that a misstated board size is caught).
  if (o.free_scale) {
    R.fitted_scale = F.scale, R.fitted_scale_sd = F.scale_sd;
  } else {
    const detail::RefineResult S = run_refine(P, o, P.used, F.fTc, F.bTo, 1.0, true, true);
    if (S.ok) R.fitted_scale = S.scale, R.fitted_scale_sd = S.scale_sd;
  }
  if (std::abs(R.fitted_scale - 1) > 0.01) {
    std::string size = o.stated_size_mm > 0 ? detail::format(" (stated %.3f mm, the size that fits: %.3f mm)", o.stated_size_mm, o.stated_size_mm * R.fitted_scale) : "";
    R.warnings.push_back({detail::format("the target's stated size disagrees with the robot's motion by %.2f%% (scale %.4f +- %.4f)",
                              100 * (R.fitted_scale - 1), R.fitted_scale, R.fitted_scale_sd) + size,
                          o.free_scale ? "the result uses the fitted scale; measure the printed board to confirm"
                                       : "measure the printed board with a ruler and give its real square size, or run with --free-scale"});
  }

  // Per station: residual, and the target's pose in the base seen from it (its own PnP with the used scale).
  std::vector<double> rms_st, off_st;
  for (int i : P.used) {
    StationResult& s = R.stations[i];
    std::vector<double> one;
    rms_of(P, {i}, R.fTc, R.bTo, R.scale, &one);
    s.rms = one[0];
    Pose cTo;
    if (!target_pose(stations[i], P.camera, R.scale, cTo, P.view_mm)) cTo = P.cTo[i];
    const Pose b = P.bTf[i] * R.fTc * cTo;
    s.target_offset_mm = b.translation() - R.bTo.translation();
    s.target_angle_deg = rotation_angle_deg(b.linear(), R.bTo.linear());
    rms_st.push_back(s.rms), off_st.push_back(s.target_offset_mm.norm());
  }
  {
    // With the scale used (the stations' own poses of the scaled target), as the offsets above.
    std::vector<Pose> cTo_scaled = P.cTo;
    for (int i : P.used) {
      Pose cTo;
      if (target_pose(stations[i], P.camera, R.scale, cTo, P.view_mm)) cTo_scaled[i] = cTo;
    }
    Pose mean;
    target_spread(P.bTf, cTo_scaled, P.used, R.fTc, mean, R.refined_spread_mm, R.refined_spread_deg);
  }
  const double med_rms = median(rms_st), med_off = median(off_st);
  const char* unit = pixels ? "px" : "mm";
  for (int i : P.used) {
    StationResult& s = R.stations[i];
    const bool bad_rms = s.rms > 3 * med_rms && s.rms > (pixels ? 1.0 : 3 * o.sigma_3d_mm);
    const bool bad_off = s.target_offset_mm.norm() > 3 * med_off && s.target_offset_mm.norm() > 1.0;
    if (bad_rms || bad_off) {
      s.outlier = true;
      R.warnings.push_back({s.name + ": outlier station: " + detail::format("residual %.2f ", s.rms) + unit + detail::format(" (median %.2f ", med_rms) + unit +
                                detail::format("), target seen %.2f mm from the others' (median %.2f mm)", s.target_offset_mm.norm(), med_off),
                            "look at this image's detection and the robot pose recorded with it; re-take the station or leave it out"});
    }
  }

  // Leave-one-out: the refinement without each station in turn.
  if (o.leave_one_out && P.used.size() >= 4) {
    R.leave_one_out.done = true;
    R.leave_one_out.per_run_mm.assign(stations.size(), 0), R.leave_one_out.per_run_deg.assign(stations.size(), 0);
    HeldOutSums refined_sums(stations.size());
    std::vector<HeldOutSums> method_sums(R.methods.size(), HeldOutSums(stations.size()));
    for (int k : P.used) {
      std::vector<int> use;
      for (int i : P.used)
        if (i != k) use.push_back(i);
      int best = -1;
      const std::vector<MethodResult> others = closed_forms_on(P, o, use, best);
      for (std::size_t m = 0; m < others.size() && m < method_sums.size(); ++m)
        if (others[m].solution.ok) method_sums[m].add(P, k, others[m].solution.fTc, others[m].bTo, 1.0, P.file_camera);
      const detail::RefineResult L = run_refine(P, o, use, R.fTc, R.bTo, R.scale, o.free_scale, false);
      if (!L.ok) continue;
      refined_sums.add(P, k, L.fTc, L.bTo, L.scale, P.pixels ? &L.camera : nullptr);
      const auto [mm, deg] = pose_difference(L.fTc, R.fTc);
      R.leave_one_out.per_run_mm[k] = mm, R.leave_one_out.per_run_deg[k] = deg;
      R.leave_one_out.max_mm = std::max(R.leave_one_out.max_mm, mm);
      R.leave_one_out.max_deg = std::max(R.leave_one_out.max_deg, deg);
    }
    R.refined_held_out = refined_sums.result();
    for (std::size_t m = 0; m < R.methods.size(); ++m) R.methods[m].held_out = method_sums[m].result();
    if (auto w = held_out_warning(R)) R.warnings.push_back(*w);
    // The SDs assume independent errors per point; errors shared by a station's points (the arm's pose error,
    // a bent board) make them optimistic, and leaving a station out shows it.
    const double sd_mm = std::sqrt(R.sd.sd_local[0] * R.sd.sd_local[0] + R.sd.sd_local[1] * R.sd.sd_local[1] + R.sd.sd_local[2] * R.sd.sd_local[2]);
    const double sd_deg = std::sqrt(R.sd.sd_local[3] * R.sd.sd_local[3] + R.sd.sd_local[4] * R.sd.sd_local[4] + R.sd.sd_local[5] * R.sd.sd_local[5]);
    if (R.leave_one_out.max_mm > 3 * sd_mm + 0.05 || R.leave_one_out.max_deg > 3 * sd_deg + 0.005)
      R.warnings.push_back({detail::format("leaving one station out moves fTc by up to %.2f mm and %.3f deg, more than 3 standard deviations "
                                "(%.2f mm, %.3f deg): the errors are per station (the arm's pose accuracy, a bent board), not per corner",
                                R.leave_one_out.max_mm, R.leave_one_out.max_deg, sd_mm, sd_deg),
                            "trust the leave-one-out figures rather than the SDs; check the stations the leave-one-out table flags, "
                            "add stations, and check the camera's intrinsics and the board's size"});
  } else {
    R.leave_one_out.reason = o.leave_one_out ? "needs 4 or more stations" : "not asked for";
    R.refined_held_out.reason = R.leave_one_out.reason;
    for (MethodResult& m : R.methods) m.held_out.reason = R.leave_one_out.reason;
  }

  // Shuffled order: the whole pipeline, closed forms included, on permutations of the stations.
  if (o.shuffles > 0) {
    R.shuffled.done = true;
    std::mt19937_64 rng(o.seed);
    for (int k = 0; k < o.shuffles; ++k) {
      std::vector<int> order = P.used;
      std::shuffle(order.begin(), order.end(), rng);
      try {
        const CoreResult c = solve_core(P, o, order, false);
        const auto [mm, deg] = pose_difference(c.refined.fTc, R.fTc);
        R.shuffled.per_run_mm.push_back(mm), R.shuffled.per_run_deg.push_back(deg);
        R.shuffled.max_mm = std::max(R.shuffled.max_mm, mm), R.shuffled.max_deg = std::max(R.shuffled.max_deg, deg);
        for (std::size_t m = 0; m < c.methods.size() && m < R.methods.size(); ++m) {
          if (!c.methods[m].solution.ok || !R.methods[m].solution.ok) continue;
          const auto [a, b] = pose_difference(c.methods[m].solution.fTc, R.methods[m].solution.fTc);
          R.methods[m].shuffled_max_mm = std::max(R.methods[m].shuffled_max_mm, a);
          R.methods[m].shuffled_max_deg = std::max(R.methods[m].shuffled_max_deg, b);
        }
      } catch (const DegenerateInput& e) {
        R.shuffled.reason = e.what();
      }
    }
  } else {
    R.shuffled.reason = "not asked for";
  }
  return R;
}

}  // namespace humanpt::handeye
