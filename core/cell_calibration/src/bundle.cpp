// The cell bundle adjustment. Parameter blocks: psvs[7] = au, av, u0R, v0R, u0L, v0L, b; mount[6] = the
// rotation vector r (rad, a left correction of the start rotation, about F's axes) and the translation t
// (mm, in F) of ^F T_C = [exp(r) R0, t]; one block of 3 per source in W.
#include <humanpt/cell_calibration/bundle.hpp>

#include <humanpt/tob_layout.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace humanpt::cellcal {

Pose CellEstimate::wTg() const {
  const auto g = tob_frame_from_points(wP_mm[0], wP_mm[1], wP_mm[2]);
  if (!g) throw std::invalid_argument("CellEstimate: the three sources are collinear");
  return *g;
}

std::array<Vec3, 3> CellEstimate::layout_g() const {
  const Pose gTw = wTg().inverse();
  return {gTw * wP_mm[0], gTw * wP_mm[1], gTw * wP_mm[2]};
}

namespace {

struct Fixed {
  double m_mm, l_mm;    // refraction shift (eq. 5-6), fixed
  double kuL, kvL;      // left/right scale ratios (1 in the simplified model), fixed
};

template <class T>
void project(const T* psvs, const Fixed& f, const T p[3], T out[4]) {
  const T& au = psvs[0];
  const T& av = psvs[1];
  const T& b = psvs[6];
  const T zr = p[2] + b / 2.0, zl = p[2] + b / 2.0 - f.l_mm;
  out[0] = psvs[2] + au * (p[0] - b / 2.0) / zr;
  out[1] = psvs[3] + av * p[1] / zr;
  out[2] = psvs[4] + f.kuL * au * (p[0] + b / 2.0 + f.m_mm) / zl;
  out[3] = psvs[5] + f.kvL * av * p[1] / zl;
}

struct Reprojection {
  Reprojection(const Pose& wTf, const Mat3& R0, const Fixed& f, const SourcePair& s)
      : fTw(wTf.inverse().matrix()), R0t(R0.transpose()), fixed(f),
        obs{s.right_px.x(), s.right_px.y(), s.left_px.x(), s.left_px.y()} {}

  template <class T>
  bool operator()(const T* psvs, const T* mount, const T* wp, T* res) const {
    T pf[3];
    for (int i = 0; i < 3; ++i)
      pf[i] = T(fTw(i, 0)) * wp[0] + T(fTw(i, 1)) * wp[1] + T(fTw(i, 2)) * wp[2] + T(fTw(i, 3)) - mount[3 + i];
    // ^C p = R^T (^F p - t) with R = exp(r) R0: R^T = R0^T exp(-r).
    const T minus_r[3] = {-mount[0], -mount[1], -mount[2]};
    T e[3];
    ceres::AngleAxisRotatePoint(minus_r, pf, e);
    T pc[3];
    for (int i = 0; i < 3; ++i) pc[i] = T(R0t(i, 0)) * e[0] + T(R0t(i, 1)) * e[1] + T(R0t(i, 2)) * e[2];
    T uv[4];
    project(psvs, fixed, pc, uv);
    for (int i = 0; i < 4; ++i) res[i] = uv[i] - obs[i];
    return true;
  }

  Eigen::Matrix4d fTw;
  Mat3 R0t;
  Fixed fixed;
  double obs[4];
};

Fixed fixed_of(const PsvsParams& p) {
  const RefractionShift sh = refraction_shift(p.mirror_thickness_mm, p.refraction_index, p.omega1_deg);
  return {sh.m_mm, sh.l_mm, p.au_left ? *p.au_left / p.au : 1.0, p.av_left ? *p.av_left / p.av : 1.0};
}

std::array<double, 7> psvs_block(const PsvsParams& p) { return {p.au, p.av, p.u0R, p.v0R, p.u0L, p.v0L, p.b_mm}; }

void apply_psvs(const std::array<double, 7>& x, const Fixed& f, PsvsParams& p) {
  p.au = x[0], p.av = x[1], p.u0R = x[2], p.v0R = x[3], p.u0L = x[4], p.v0L = x[5], p.b_mm = x[6];
  if (p.au_left) p.au_left = f.kuL * p.au;
  if (p.av_left) p.av_left = f.kvL * p.av;
}

Pose mount_pose(const double* mount, const Mat3& R0) {
  Pose fTc = Pose::Identity();
  fTc.linear() = rotation_from_vector(Vec3(mount[0], mount[1], mount[2])) * R0;
  fTc.translation() = Vec3(mount[3], mount[4], mount[5]);
  return fTc;
}

int label_index(SourceLabel l) { return l == SourceLabel::Unknown ? -1 : static_cast<int>(l); }

// The TOB as one station sees it, from its triangulated sources; nullopt with fewer than three.
std::optional<Pose> station_tob(const StationObservation& s, const CellEstimate& e, const PsvsModel& model) {
  std::array<std::optional<Vec3>, 3> pts;
  for (const SourcePair& p : s.pairs) {
    const int i = label_index(p.label);
    if (i < 0) continue;
    if (auto c = model.triangulate_ml(StereoPoint{p.right_px, p.left_px})) pts[i] = s.wTf * e.fTc * *c;
  }
  if (!pts[0] || !pts[1] || !pts[2]) return std::nullopt;
  return tob_frame_from_points(*pts[0], *pts[1], *pts[2]);
}

// Numeric Jacobian of f (R^n -> R^m) at x, central differences with step h.
template <class F>
Eigen::MatrixXd numeric_jacobian(F&& f, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd a = x, b = x;
    a[j] += h;
    b[j] -= h;
    J.col(j) = (f(a) - f(b)) / (2 * h);
  }
  return J;
}

// Small-rotation vector taking b to a (rad), for propagating orientation covariances.
Vec3 rotation_difference(const Mat3& a, const Mat3& b) {
  const Eigen::AngleAxisd aa(Mat3(a * b.transpose()));
  return aa.angle() * aa.axis();
}

}  // namespace

std::vector<StationResidual> station_residuals(const std::vector<StationObservation>& stations,
                                               const CellEstimate& e, double* rms_px) {
  const PsvsModel model(e.psvs);
  std::optional<Pose> wTg;
  try {
    wTg = e.wTg();
  } catch (const std::invalid_argument&) {
  }
  std::vector<StationResidual> out;
  double ss = 0;
  int n = 0;
  for (const StationObservation& s : stations) {
    StationResidual r;
    r.station = s.station;
    double st_ss = 0;
    const Pose cTw = (s.wTf * e.fTc).inverse();
    for (const SourcePair& p : s.pairs) {
      const int i = label_index(p.label);
      if (i < 0) continue;
      const Vec3 pc = cTw * e.wP_mm[i];
      const double d[4] = {model.project_right(pc).x() - p.right_px.x(), model.project_right(pc).y() - p.right_px.y(),
                           model.project_left(pc).x() - p.left_px.x(), model.project_left(pc).y() - p.left_px.y()};
      for (double v : d) {
        st_ss += v * v;
        r.max_px = std::max(r.max_px, std::abs(v));
      }
      ++r.sources;
    }
    if (r.sources) r.rms_px = std::sqrt(st_ss / (4.0 * r.sources));
    ss += st_ss;
    n += 4 * r.sources;
    r.tob_offset_mm = r.tob_offset_deg = std::nan("");
    if (wTg)
      if (auto g = station_tob(s, e, model)) {
        r.tob_offset_mm = (g->translation() - wTg->translation()).norm();
        r.tob_offset_deg = rotation_angle_deg(g->linear(), wTg->linear());
      }
    out.push_back(r);
  }
  if (rms_px) *rms_px = n ? std::sqrt(ss / n) : 0;
  return out;
}

BundleResult adjust_cell(const std::vector<StationObservation>& stations, const CellEstimate& start,
                         const BundleOptions& o) {
  const Fixed fixed = fixed_of(start.psvs);
  const Mat3 R0 = start.fTc.linear();
  std::array<double, 7> psvs = psvs_block(start.psvs);
  std::array<double, 6> mount{0, 0, 0, start.fTc.translation().x(), start.fTc.translation().y(),
                              start.fTc.translation().z()};
  std::array<std::array<double, 3>, 3> wp;
  for (int i = 0; i < 3; ++i) wp[i] = {start.wP_mm[i].x(), start.wP_mm[i].y(), start.wP_mm[i].z()};

  ceres::Problem problem;
  int coords = 0;
  for (const StationObservation& s : stations)
    for (const SourcePair& p : s.pairs) {
      const int i = label_index(p.label);
      if (i < 0) continue;
      auto* cost = new ceres::AutoDiffCostFunction<Reprojection, 4, 7, 6, 3>(new Reprojection(s.wTf, R0, fixed, p));
      problem.AddResidualBlock(cost, o.huber_px > 0 ? new ceres::HuberLoss(o.huber_px) : nullptr, psvs.data(),
                               mount.data(), wp[i].data());
      coords += 4;
    }
  BundleResult res;
  res.observations = coords;
  res.parameters = (o.free_psvs ? 7 : 0) + (o.free_fTc ? 6 : 0);
  for (int i = 0; i < 3; ++i)
    if (problem.HasParameterBlock(wp[i].data()) && o.free_tob) res.parameters += 3;
  if (coords == 0 || coords <= res.parameters)
    throw std::invalid_argument("adjust_cell: " + std::to_string(coords) + " image coordinates for " +
                                std::to_string(res.parameters) + " free parameters: more stations are needed");
  std::vector<double*> free_blocks;
  auto set_free = [&](double* block, bool free) {
    if (!problem.HasParameterBlock(block)) return;
    if (free)
      free_blocks.push_back(block);
    else
      problem.SetParameterBlockConstant(block);
  };
  set_free(psvs.data(), o.free_psvs);
  set_free(mount.data(), o.free_fTc);
  for (auto& p : wp) set_free(p.data(), o.free_tob);

  CellEstimate start_est = start;
  station_residuals(stations, start_est, &res.start_rms_px);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  if (!free_blocks.empty()) ceres::Solve(so, &problem, &summary);
  res.converged = free_blocks.empty() || summary.IsSolutionUsable();
  res.message = free_blocks.empty() ? "nothing free: evaluated only" : summary.BriefReport();
  res.iterations = static_cast<int>(summary.iterations.size());

  CellEstimate& e = res.estimate;
  e = start;
  apply_psvs(psvs, fixed, e.psvs);
  e.fTc = mount_pose(mount.data(), R0);
  for (int i = 0; i < 3; ++i) e.wP_mm[i] = Vec3(wp[i][0], wp[i][1], wp[i][2]);

  res.stations = station_residuals(stations, e, &res.rms_px);
  double ssr = 0;
  for (const StationObservation& s : stations) {
    const Pose cTw = (s.wTf * e.fTc).inverse();
    const PsvsModel model(e.psvs);
    for (const SourcePair& p : s.pairs) {
      const int i = label_index(p.label);
      if (i < 0) continue;
      const Vec3 pc = cTw * e.wP_mm[i];
      const Vec2 r = model.project_right(pc) - p.right_px, l = model.project_left(pc) - p.left_px;
      res.residuals_px.push_back({r.x(), r.y(), l.x(), l.y()});
      ssr += r.squaredNorm() + l.squaredNorm();
    }
  }
  const int dof = coords - res.parameters;
  res.sigma_px = std::sqrt(ssr / dof);

  // Covariance of the free blocks (Gauss-Newton, J^T J inverse), scaled by the residual variance.
  if (!free_blocks.empty() && res.converged) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;  // a rank-deficient problem is reported, not silently pseudo-inverted
    co.min_reciprocal_condition_number = 1e-16;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (std::size_t a = 0; a < free_blocks.size(); ++a)
      for (std::size_t b = a; b < free_blocks.size(); ++b) pairs.emplace_back(free_blocks[a], free_blocks[b]);
    if (cov.Compute(pairs, &problem)) {
      std::vector<const double*> blocks(free_blocks.begin(), free_blocks.end());
      std::vector<int> sizes;
      int n = 0;
      for (const double* b : blocks) sizes.push_back(problem.ParameterBlockSize(b)), n += sizes.back();
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(n, n);
      cov.GetCovarianceMatrix(blocks, C.data());
      C *= res.sigma_px * res.sigma_px;
      CellSd sd;
      int off = 0;
      std::array<int, 3> wp_off{-1, -1, -1};
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        auto s = [&](int i) { return std::sqrt(std::max(0.0, C(off + i, off + i))); };
        if (blocks[k] == psvs.data()) {
          sd.au = s(0), sd.av = s(1), sd.u0R = s(2), sd.v0R = s(3), sd.u0L = s(4), sd.v0L = s(5), sd.b_mm = s(6);
        } else if (blocks[k] == mount.data()) {
          sd.fTc_r_deg = Vec3(rad2deg(s(0)), rad2deg(s(1)), rad2deg(s(2)));
          sd.fTc_t_mm = Vec3(s(3), s(4), s(5));
        } else {
          for (int i = 0; i < 3; ++i)
            if (blocks[k] == wp[i].data()) wp_off[i] = off, sd.wP_mm[i] = Vec3(s(0), s(1), s(2));
        }
        off += sizes[k];
      }
      // The layout in G and the TOB pose: functions of the nine source coordinates, propagated.
      if (wp_off[0] >= 0 && wp_off[1] >= 0 && wp_off[2] >= 0) {
        Eigen::MatrixXd C9(9, 9);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) C9.block<3, 3>(3 * a, 3 * b) = C.block<3, 3>(wp_off[a], wp_off[b]);
        Eigen::VectorXd x(9);
        for (int i = 0; i < 3; ++i) x.segment<3>(3 * i) = e.wP_mm[i];
        const Pose g0 = e.wTg();
        auto layout = [](const Eigen::VectorXd& v) {
          CellEstimate t;
          for (int i = 0; i < 3; ++i) t.wP_mm[i] = v.segment<3>(3 * i);
          const auto l = t.layout_g();
          Eigen::VectorXd out(9);
          for (int i = 0; i < 3; ++i) out.segment<3>(3 * i) = l[i];
          return out;
        };
        auto tob = [&](const Eigen::VectorXd& v) {
          CellEstimate t;
          for (int i = 0; i < 3; ++i) t.wP_mm[i] = v.segment<3>(3 * i);
          const Pose g = t.wTg();
          Eigen::VectorXd out(6);
          out.head<3>() = g.translation();
          out.tail<3>() = rotation_difference(g.linear(), g0.linear());
          return out;
        };
        const Eigen::MatrixXd Jl = numeric_jacobian(layout, x, 1e-4), Jt = numeric_jacobian(tob, x, 1e-4);
        const Eigen::MatrixXd Cl = Jl * C9 * Jl.transpose(), Ct = Jt * C9 * Jt.transpose();
        for (int i = 0; i < 3; ++i)
          sd.layout_g_mm[i] = Vec3(std::sqrt(Cl(3 * i, 3 * i)), std::sqrt(Cl(3 * i + 1, 3 * i + 1)), std::sqrt(Cl(3 * i + 2, 3 * i + 2)));
        sd.wTg_t_mm = Vec3(std::sqrt(Ct(0, 0)), std::sqrt(Ct(1, 1)), std::sqrt(Ct(2, 2)));
        sd.wTg_r_deg = Vec3(rad2deg(std::sqrt(Ct(3, 3))), rad2deg(std::sqrt(Ct(4, 4))), rad2deg(std::sqrt(Ct(5, 5))));
      }
      res.sd = sd;
    } else {
      res.message += "; covariance not computed (the problem is rank deficient: the stations do not determine every parameter)";
    }
  }
  return res;
}

}  // namespace humanpt::cellcal
