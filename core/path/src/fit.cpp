#include "fit.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace humanpt::path::detail {
namespace {

void centroid_and_scatter(const std::vector<Vec3>& p, int first, int last, Vec3& c, Mat3& scatter) {
  c = Vec3::Zero();
  for (int i = first; i <= last; ++i) c += p[i];
  c /= double(last - first + 1);
  scatter = Mat3::Zero();
  for (int i = first; i <= last; ++i) scatter += (p[i] - c) * (p[i] - c).transpose();
}

}  // namespace

double Circle3::distance(const Vec3& p) const {
  const Vec3 d = p - centre;
  const double h = d.dot(normal);
  const double rho = (d - h * normal).norm();
  return std::hypot(h, rho - radius);
}

Line3 fit_line(const std::vector<Vec3>& p, int first, int last) {
  Line3 line;
  Mat3 scatter;
  centroid_and_scatter(p, first, last, line.point, scatter);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  line.dir = eig.eigenvectors().col(2);
  // Orient along the motion so that projections of the ends keep their order.
  if (line.dir.dot(p[last] - p[first]) < 0) line.dir = -line.dir;
  return line;
}

Circle3 fit_circle(const std::vector<Vec3>& p, int first, int last) {
  Circle3 c;
  if (last - first < 3) return c;
  Vec3 mean;
  Mat3 scatter;
  centroid_and_scatter(p, first, last, mean, scatter);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  const Vec3 e1 = eig.eigenvectors().col(2), e2 = eig.eigenvectors().col(1);
  const int n = last - first + 1;
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  std::vector<Vec2> q(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 d = p[first + i] - mean;
    q[i] = Vec2(d.dot(e1), d.dot(e2));
    a.row(i) << q[i].x(), q[i].y(), 1.0;
    b(i) = -q[i].squaredNorm();
  }
  const Eigen::Vector3d sol = a.colPivHouseholderQr().solve(b);
  Vec2 centre(-sol(0) / 2, -sol(1) / 2);
  double r2 = centre.squaredNorm() - sol(2);
  if (!(r2 > 0) || !std::isfinite(r2)) return c;
  double r = std::sqrt(r2);
  // Kasa's algebraic fit is biased on short arcs; a few Gauss-Newton steps on |q - c| - r fix it.
  for (int it = 0; it < 10; ++it) {
    Eigen::MatrixXd j(n, 3);
    Eigen::VectorXd res(n);
    for (int i = 0; i < n; ++i) {
      const Vec2 d = q[i] - centre;
      const double dn = std::max(d.norm(), 1e-12);
      res(i) = dn - r;
      j.row(i) << -d.x() / dn, -d.y() / dn, -1.0;
    }
    const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-res);
    centre += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-9) break;
  }
  if (!(r > 0) || !std::isfinite(r)) return c;
  c.centre = mean + centre.x() * e1 + centre.y() * e2;
  c.normal = e1.cross(e2).normalized();
  c.radius = r;
  c.ok = true;
  return c;
}

}  // namespace humanpt::path::detail
