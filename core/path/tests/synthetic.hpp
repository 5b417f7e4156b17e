#pragma once
// Synthetic paths for the tests: polylines and arcs sampled with Gaussian noise (no data files).
#include <humanpt/path/path.hpp>

#include <random>
#include <vector>

namespace humanpt::path::test {

// The paper's trapezium (b1 451, b2 361, h 45 mm) in the x-z plane at y = 1378 mm, closed.
inline std::vector<Vec3> trapezium_vertices() {
  return {{-40, 1378, 448}, {411, 1378, 448}, {366, 1378, 493}, {5, 1378, 493}, {-40, 1378, 448}};
}

inline Quat tip_orientation() { return Quat(Eigen::AngleAxisd(deg2rad(-90), Vec3::UnitX())); }

// Points every spacing_mm along the polyline (corners included), noise sigma_mm on each axis.
inline RawPath sample_polyline(const std::vector<Vec3>& v, double spacing_mm, double sigma_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_mm);
  RawPath raw;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const double len = (v[k + 1] - v[k]).norm();
    const int n = int(std::round(len / spacing_mm));
    for (int i = (k == 0 ? 0 : 1); i <= n; ++i) {
      const Vec3 p = v[k] + (v[k + 1] - v[k]) * (double(i) / n);
      raw.p_mm.push_back(p + Vec3(noise(rng), noise(rng), noise(rng)));
      raw.q.push_back(tip_orientation());
    }
  }
  return raw;
}

// Like the simulated operator of configs/sim_trapezium.yaml: each edge with a trapezoidal speed
// profile (15 mm/s, 40 mm/s^2), stopping at the corners, one sample every 0.28 s (10 cycles).
inline RawPath recorded_like_trapezium(unsigned seed) {
  const std::vector<Vec3> v = trapezium_vertices();
  const double speed = 15, accel = 40, dt = 0.28;
  std::mt19937 rng(seed);
  std::normal_distribution<double> nx(0, 0.03), ny(0, 0.01), nz(0, 0.05), na(0, deg2rad(0.05));
  RawPath raw;
  double t_left = 0;  // time already spent into the current edge
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const double len = (v[k + 1] - v[k]).norm();
    const double t_acc = speed / accel, d_acc = 0.5 * accel * t_acc * t_acc;
    const double total = 2 * t_acc + (len - 2 * d_acc) / speed;
    for (double t = t_left; t < total; t += dt) {
      double d;
      if (t < t_acc) d = 0.5 * accel * t * t;
      else if (t < total - t_acc) d = d_acc + speed * (t - t_acc);
      else d = len - 0.5 * accel * (total - t) * (total - t);
      const Vec3 p = v[k] + (v[k + 1] - v[k]) * (d / len);
      raw.p_mm.push_back(p + Vec3(nx(rng), ny(rng), nz(rng)));
      raw.q.push_back(tip_orientation() * Quat(Eigen::AngleAxisd(na(rng), Vec3::UnitZ())));
      t_left = t + dt - total;
    }
  }
  raw.p_mm.push_back(v.back());
  raw.q.push_back(tip_orientation());
  return raw;
}

// Arc of radius_mm about centre in the plane spanned by u, v (unit, orthogonal), sweep_deg.
inline RawPath sample_arc(const Vec3& centre, const Vec3& u, const Vec3& v, double radius_mm, double sweep_deg,
                          double spacing_mm, double sigma_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_mm);
  RawPath raw;
  const int n = int(std::round(deg2rad(sweep_deg) * radius_mm / spacing_mm));
  for (int i = 0; i <= n; ++i) {
    const double a = deg2rad(sweep_deg) * i / n;
    raw.p_mm.push_back(centre + radius_mm * (std::cos(a) * u + std::sin(a) * v) + Vec3(noise(rng), noise(rng), noise(rng)));
    raw.q.push_back(tip_orientation());
  }
  return raw;
}

}  // namespace humanpt::path::test
