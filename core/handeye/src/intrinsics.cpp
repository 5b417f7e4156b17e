// The intrinsics' modes (intrinsics.hpp).
#include <humanpt/handeye/intrinsics.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace humanpt::handeye {

IntrinsicsMode parse_intrinsics_mode(const std::string& s) {
  if (s == "off") return IntrinsicsMode::fixed;
  if (s == "pinhole") return IntrinsicsMode::pinhole;
  if (s == "all") return IntrinsicsMode::all;
  throw std::invalid_argument("'" + s + "': expected off, pinhole (fx fy cx cy) or all (and the lens distortion)");
}

IntrinsicsMode auto_intrinsics_mode(const IntrinsicsCovariance& c) {
  return c.full && c.cov.diagonal().minCoeff() > 0 ? IntrinsicsMode::all : IntrinsicsMode::fixed;
}

double intrinsics_change_chi2(const calib::CameraModel& file, const calib::CameraModel& refined, const IntrinsicsCovariance& c) {
  const auto vec = [](const calib::CameraModel& m) {
    Eigen::Matrix<double, 9, 1> v;
    v << m.fx, m.fy, m.cx, m.cy, m.dist[0], m.dist[1], m.dist[2], m.dist[3], m.dist[4];
    return v;
  };
  const Eigen::Matrix<double, 9, 1> sd = c.cov.diagonal().cwiseSqrt();
  if (!(sd.minCoeff() > 0)) return std::numeric_limits<double>::infinity();
  // In correlation form: px^2 and the distortion's tiny variances decomposed alike.
  const Eigen::Matrix<double, 9, 1> z = (vec(refined) - vec(file)).cwiseQuotient(sd);
  const Eigen::Matrix<double, 9, 9> R = sd.cwiseInverse().asDiagonal() * c.cov * sd.cwiseInverse().asDiagonal();
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(R);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return z.dot(llt.solve(z));
}

const char* to_string(IntrinsicsMode m) {
  switch (m) {
    case IntrinsicsMode::pinhole: return "pinhole";
    case IntrinsicsMode::all: return "all";
    case IntrinsicsMode::fixed: break;
  }
  return "off";
}

}  // namespace humanpt::handeye
