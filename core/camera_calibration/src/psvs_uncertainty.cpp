// What the PSVS calibration's covariance means for a triangulated point (psvs_uncertainty.hpp).
#include <humanpt/camera_calibration/psvs_uncertainty.hpp>

#include "median.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace humanpt::calib {
namespace {

constexpr int kN = PsvsLensFit::kParams;

// The parameters as the fit has them, each on its own: the left intrinsics, the lens (with its centre) and the
// rotation written out, so that moving one of the fit's parameters moves only that one (an absent au_left
// would follow au; an absent u0 the two views' centres).
PsvsParams explicit_params(const PsvsParams& p) {
  PsvsParams q = p;
  q.au_left = p.au_left.value_or(p.au), q.av_left = p.av_left.value_or(p.av);
  q.u0 = p.u0.value_or(0.5 * (p.u0R + p.u0L)), q.v0 = p.v0.value_or(0.5 * (p.v0R + p.v0L));
  q.distortion.resize(5, 0.0);
  if (!q.left_rotation_deg) q.left_rotation_deg = Vec3::Zero();
  return q;
}

// The model with the fit's parameter k moved by h (stereo.hpp's order); false for T.y and T.z, which the
// parallel model does not have.
bool move(PsvsParams& q, int k, double h) {
  if (k < 4) {
    double* right[4] = {&q.au, &q.av, &q.u0R, &q.v0R};
    *right[k] += h;
  } else if (k < 8) {
    double* left[4] = {&*q.au_left, &*q.av_left, &q.u0L, &q.v0L};
    *left[k - 4] += h;
  } else if (k < 13) {
    q.distortion[size_t(k - 8)] += h;
  } else if (k < 16) {
    // psvs.yaml's left_rotation_deg is minus R's rotation vector, in deg (psvs_files.cpp).
    (*q.left_rotation_deg)[k - 13] -= h * 180.0 / M_PI;
  } else if (k == 16) {
    q.b_mm += h;  // b = T.x - m
  } else {
    return false;
  }
  return true;
}

std::optional<Vec3> triangulate_exact(const PsvsModel& truth, const PsvsModel& model, const Vec3& p_c) {
  const auto sp = truth.project(p_c);
  if (!sp) return std::nullopt;
  const StereoPoint measured{truth.distort(sp->right), truth.distort(sp->left)};
  return model.triangulate_ml({model.undistort(measured.right), model.undistort(measured.left)});
}

using Jacobian = Eigen::Matrix<double, 3, kN>;
using Covariance = Eigen::Matrix<double, kN, kN>;

Covariance matrix_of(const std::vector<double>& C, const char* who) {
  if (C.size() != size_t(kN * kN))
    throw std::invalid_argument(std::string(who) + ": expected a 19 x 19 covariance, got " + std::to_string(C.size()) +
                                " values");
  if (!std::all_of(C.begin(), C.end(), [](double x) { return std::isfinite(x); }))
    throw std::invalid_argument(std::string(who) + ": the covariance has non-finite values");
  Covariance Cm;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) Cm(i, j) = C[size_t(i * kN + j)];
  return Cm;
}

// dX/dθ of the point triangulated from p_c's exact blob centres, by central differences of a tenth of each
// parameter's SD (well inside the linear range, far above triangulate_ml's convergence).
std::optional<Jacobian> point_jacobian(const PsvsParams& base, const PsvsModel& truth, const Covariance& C, const Vec3& p_c) {
  if (!triangulate_exact(truth, truth, p_c)) return std::nullopt;
  Jacobian A = Jacobian::Zero();
  for (int k = 0; k < kN; ++k) {
    const double sd = std::sqrt(std::max(0.0, C(k, k)));
    if (!(sd > 0)) continue;
    const double h = 0.1 * sd;
    PsvsParams plus = base, minus = base;
    if (!move(plus, k, h) || !move(minus, k, -h)) continue;
    const auto a = triangulate_exact(truth, PsvsModel(plus), p_c), b = triangulate_exact(truth, PsvsModel(minus), p_c);
    if (!a || !b) return std::nullopt;
    A.col(k) = (*a - *b) / (2 * h);
  }
  return A;
}

TriangulationUncertainty triangulation_uncertainty(const PsvsParams& params, const std::vector<double>& C,
                                                   double depth_mm, const std::vector<double>& sigmas) {
  TriangulationUncertainty u;
  u.depth_mm = depth_mm;
  if (C.empty()) {
    u.reason = "the solver gave no covariance of the PSVS fit";
    return u;
  }
  const Covariance Cm = matrix_of(C, "psvs_triangulation_uncertainty");
  const PsvsParams base = explicit_params(params);
  const PsvsModel model(base);
  const PsvsParams& p = model.params();
  const Vec3 o = model.right_centre();
  const double zr = depth_mm - o.z();
  auto at_pixel = [&](double u_px, double v_px) {
    return Vec3(o.x() + (u_px - p.u0R) / p.au * zr, o.y() + (v_px - p.v0R) / p.av * zr, depth_mm);
  };
  auto inside = [&](const Vec2& q) { return q.x() >= 0 && q.y() >= 0 && q.x() <= p.image_width - 1 && q.y() <= p.image_height - 1; };
  std::vector<Vec3> points;
  std::vector<Jacobian> jac;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 11; ++i) {
      const Vec3 X = at_pixel(i * (p.image_width - 1) / 10.0, j * (p.image_height - 1) / 8.0);
      const auto sp = model.project(X);
      if (!sp || !inside(model.distort(sp->right)) || !inside(model.distort(sp->left))) continue;
      if (const auto A = point_jacobian(base, model, Cm, X)) points.push_back(X), jac.push_back(*A);
    }
  if (points.size() < 3) {
    u.reason = "fewer than 3 points of the grid at " + std::to_string(depth_mm) + " mm are seen by both views";
    return u;
  }
  // The same errors after the best rigid motion of the frame over these points (what a hand-eye calibration
  // through this model absorbs): for small motions the fitted (w, t) is linear in the parameters' error, so the
  // residual is the projection of the stacked dX/dθ off the span of the motions w x (X - c) + t.
  const int P = int(points.size());
  Vec3 c = Vec3::Zero();
  for (const Vec3& X : points) c += X / double(P);
  Eigen::MatrixXd A_all(3 * P, kN), B(3 * P, 6);
  for (int i = 0; i < P; ++i) {
    A_all.block(3 * i, 0, 3, kN) = jac[size_t(i)];
    const Vec3 d = points[size_t(i)] - c;
    Mat3 cross;
    cross << 0, d.z(), -d.y(), -d.z(), 0, d.x(), d.y(), -d.x(), 0;  // w x d = cross * w
    B.block(3 * i, 0, 3, 3) = cross, B.block(3 * i, 3, 3, 3) = Mat3::Identity();
  }
  const Eigen::MatrixXd R_all = A_all - B * B.colPivHouseholderQr().solve(A_all);
  std::vector<double> cal, rigid;
  std::vector<std::vector<double>> noise(sigmas.size()), ratio(sigmas.size()), ratio_rigid(sigmas.size());
  for (int i = 0; i < P; ++i) {
    const double c2 = (jac[size_t(i)] * Cm * jac[size_t(i)].transpose()).trace();
    const Eigen::MatrixXd Ri = R_all.block(3 * i, 0, 3, kN);
    const double r2 = (Ri * Cm * Ri.transpose()).trace();
    cal.push_back(std::sqrt(c2)), rigid.push_back(std::sqrt(r2));
    for (size_t s = 0; s < sigmas.size(); ++s) {
      const auto N = model.triangulation_covariance(points[size_t(i)], sigmas[s]);
      if (!N) continue;
      noise[s].push_back(std::sqrt(N->trace()));
      ratio[s].push_back(std::sqrt((c2 + N->trace()) / N->trace()));
      ratio_rigid[s].push_back(std::sqrt((r2 + N->trace()) / N->trace()));
    }
  }
  u.computed = true;
  u.points = P;
  u.points_mm = points;
  for (int i = 0; i < P; ++i) u.rms_mm += cal[size_t(i)] * cal[size_t(i)] / P, u.rigid_rms_mm += rigid[size_t(i)] * rigid[size_t(i)] / P;
  u.rms_mm = std::sqrt(u.rms_mm), u.rigid_rms_mm = std::sqrt(u.rigid_rms_mm);
  u.median_mm = median_of(cal), u.largest_mm = *std::max_element(cal.begin(), cal.end());
  u.rigid_median_mm = median_of(rigid), u.rigid_largest_mm = *std::max_element(rigid.begin(), rigid.end());
  if (const auto A = point_jacobian(base, model, Cm, at_pixel(p.u0R, p.v0R))) {
    const Mat3 S = *A * Cm * A->transpose();
    u.centre_ok = true;
    u.centre_mm = std::sqrt(S.trace());
    u.centre_lateral_mm = std::sqrt(S(0, 0) + S(1, 1));
    u.centre_depth_mm = std::sqrt(S(2, 2));
  }
  for (size_t s = 0; s < sigmas.size(); ++s)
    u.ratios.push_back({sigmas[s], median_of(noise[s]), median_of(ratio[s]), median_of(ratio_rigid[s])});
  return u;
}

}  // namespace

std::optional<Mat3> psvs_point_covariance(const PsvsParams& params, const std::vector<double>& C, const Vec3& p_c) {
  const Covariance Cm = matrix_of(C, "psvs_point_covariance");
  const PsvsParams base = explicit_params(params);
  const auto A = point_jacobian(base, PsvsModel(base), Cm, p_c);
  if (!A) return std::nullopt;
  return Mat3(*A * Cm * A->transpose());
}

TriangulationUncertainty psvs_triangulation_uncertainty(const PsvsParams& params, const std::vector<double>& C,
                                                        double depth_mm, const std::vector<double>& sigmas) {
  try {
    return triangulation_uncertainty(params, C, depth_mm, sigmas);
  } catch (const std::exception& e) {  // PsvsModel refusing the (moved) parameters, a bad covariance
    TriangulationUncertainty u;
    u.depth_mm = depth_mm;
    u.reason = e.what();
    return u;
  }
}

}  // namespace humanpt::calib
