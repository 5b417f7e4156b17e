#include <humanpt/calibration/tip_calibration.hpp>
#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace humanpt::calibration {

std::string to_string(TipMethod m) {
  switch (m) {
    case TipMethod::Geometric: return "geometric";
    case TipMethod::Paper: return "paper_eq10_13";
    case TipMethod::Pivot: return "pivot_ls";
  }
  return "?";
}

TipResult tip_geometric(double d_mm) {
  TipResult r;
  r.gTp_mm = Vec3(0, 0, d_mm);
  r.method = TipMethod::Geometric;
  return r;
}

Vec3 measure_point_eq10_11(const std::vector<CameraSample>& samples, const Pose& fTc) {
  if (samples.empty()) throw std::invalid_argument("eq. 10-11: no measurements of P'");
  Vec3 sum = Vec3::Zero();
  for (const auto& s : samples) sum += s.wTf * fTc * s.cP_mm;
  return sum / double(samples.size());
}

namespace {
double spread_deg(const std::vector<Mat3>& R) {
  double m = 0;
  for (const auto& r : R) m = std::max(m, rotation_angle_deg(R.front(), r));
  return m;
}
}  // namespace

TipResult tip_paper_eq12_13(const std::vector<CameraSample>& states, const Pose& fTc, const Vec3& wPprime_mm) {
  std::vector<Pose> wTg;
  for (const auto& s : states) wTg.push_back(s.wTf * fTc * s.cTg);
  return tip_paper_eq12_13(wTg, wPprime_mm);
}

TipResult tip_paper_eq12_13(const std::vector<Pose>& wTg, const Vec3& wPprime_mm) {
  if (wTg.empty()) throw std::invalid_argument("eq. 12-13: no TOB states with the tip on P'");
  std::vector<Vec3> est;
  std::vector<Mat3> R;
  for (const Pose& T : wTg) {
    est.push_back(T.inverse() * wPprime_mm);
    R.push_back(T.linear());
  }
  TipResult r;
  r.method = TipMethod::Paper;
  r.n_poses = wTg.size();
  r.wPivot_mm = wPprime_mm;
  for (const auto& e : est) r.gTp_mm += e / double(est.size());
  double ss = 0;
  for (const auto& e : est) ss += (e - r.gTp_mm).squaredNorm();
  r.residual_rms_mm = std::sqrt(ss / double(est.size()));
  r.rotation_spread_deg = spread_deg(R);
  return r;
}

TipResult tip_pivot(const std::vector<Pose>& wTg, const PivotLimits& limits) {
  if (wTg.size() < 3)
    throw std::invalid_argument("pivot calibration needs at least 3 poses, got " + std::to_string(wTg.size()));
  const Eigen::Index n = static_cast<Eigen::Index>(wTg.size());
  Eigen::MatrixXd A(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  std::vector<Mat3> R;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Pose& T = wTg[static_cast<std::size_t>(i)];
    A.block<3, 3>(3 * i, 0) = T.linear();
    A.block<3, 3>(3 * i, 3) = -Mat3::Identity();
    b.segment<3>(3 * i) = -T.translation();
    R.push_back(T.linear());
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd x = svd.solve(b);
  TipResult r;
  r.method = TipMethod::Pivot;
  r.n_poses = wTg.size();
  r.gTp_mm = x.head<3>();
  r.wPivot_mm = x.tail<3>();
  const auto& sv = svd.singularValues();
  r.condition_number = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
  double ss = 0;
  for (const auto& T : wTg) ss += (T * r.gTp_mm - r.wPivot_mm).squaredNorm();
  r.residual_rms_mm = std::sqrt(ss / double(wTg.size()));
  r.rotation_spread_deg = spread_deg(R);
  char buf[200];
  if (r.rotation_spread_deg < limits.min_rotation_spread_deg) {
    std::snprintf(buf, sizeof buf, "poses too similar: rotation spread %.2f deg < min_rotation_spread_deg %.2f",
                  r.rotation_spread_deg, limits.min_rotation_spread_deg);
    r.warnings.emplace_back(buf);
  }
  if (!(r.condition_number <= limits.max_condition_number)) {
    std::snprintf(buf, sizeof buf, "poses too similar: condition number %.3g > max_condition_number %.3g",
                  r.condition_number, limits.max_condition_number);
    r.warnings.emplace_back(buf);
  }
  return r;
}

void write_tip_yaml(const std::string& path, const TipResult& r) {
  // A tip that is not finite would go into a run config and from there into every recorded path.
  if (!r.gTp_mm.allFinite() || !r.wPivot_mm.allFinite())
    throw InputError(path + ": the tip calibration is not finite; not written");
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "# ^G t_P of the TOB driver tip; copy the tip line into the tob section of a run config\n"
                "tip: [%.4f, %.4f, %.4f]\nmethod: %s\nresidual_rms_mm: %.4f\nposes: %zu\n"
                "rotation_spread_deg: %.3f\ncondition_number: %.4g\npivot_mm: [%.4f, %.4f, %.4f]\n",
                r.gTp_mm.x(), r.gTp_mm.y(), r.gTp_mm.z(), to_string(r.method).c_str(), r.residual_rms_mm,
                r.n_poses, r.rotation_spread_deg, r.condition_number, r.wPivot_mm.x(), r.wPivot_mm.y(),
                r.wPivot_mm.z());
  std::string text = std::string(buf) + "warnings: [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) text += (i ? ", " : "") + ('"' + r.warnings[i] + '"');
  text += "]\n";
  write_file_atomic(path, text);
}

}  // namespace humanpt::calibration
