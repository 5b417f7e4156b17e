#include <humanpt/detector/disc_fit.hpp>

#include <Eigen/Cholesky>

#include <array>
#include <cmath>

namespace humanpt {
namespace {

// Phi and phi of the standard normal on [-kZ, kZ], linearly interpolated (error < 1e-5, far below
// the image noise); the erfc and exp calls would be most of the fit's time.
constexpr double kZ = 6.0;
constexpr int kSteps = 1536;  // 128 per unit
struct NormalTable {
  std::array<float, kSteps + 2> cdf{}, pdf{};
  NormalTable() {
    for (int i = 0; i <= kSteps + 1; ++i) {
      const double z = -kZ + 2 * kZ * i / kSteps;
      cdf[i] = static_cast<float>(0.5 * std::erfc(-z / std::sqrt(2.0)));
      pdf[i] = static_cast<float>(std::exp(-0.5 * z * z) / std::sqrt(2 * kPi));
    }
  }
  void eval(double z, double& Phi, double& phi) const {
    if (z <= -kZ) { Phi = 0, phi = 0; return; }
    if (z >= kZ) { Phi = 1, phi = 0; return; }
    const double t = (z + kZ) * (kSteps / (2 * kZ));
    const int i = static_cast<int>(t);
    const double f = t - i;
    Phi = cdf[i] + f * (cdf[i + 1] - cdf[i]);
    phi = pdf[i] + f * (pdf[i + 1] - pdf[i]);
  }
};

const NormalTable& normal_table() {
  static const NormalTable t;
  return t;
}

}  // namespace

DiscFitStart disc_fit_start(const cv::Mat& im, bool invert, const PlaneBackground& bg, const Vec2& c, double mass) {
  const int flip = invert ? 255 : 0;
  const int qx = static_cast<int>(std::lround(c.x())), qy = static_cast<int>(std::lround(c.y()));
  double inside = 0;
  if (qx >= 1 && qy >= 1 && qx + 1 < im.cols && qy + 1 < im.rows)
    for (int y = qy - 1; y <= qy + 1; ++y)
      for (int x = qx - 1; x <= qx + 1; ++x) inside += ((im.ptr<std::uint8_t>(y)[x] ^ flip) - bg.at(x, y)) / 9;
  DiscFitStart start;
  start.centre_px = c;
  start.amplitude = inside;
  start.radius_px = inside > 0 && mass > 0 ? std::sqrt(mass / (kPi * inside)) : 0;
  return start;
}

DiscFit fit_disc(const cv::Mat& im, bool invert, const PlaneBackground& bg, const DiscFitStart& start,
                 int max_iterations) {
  const NormalTable& nt = normal_table();
  const int flip = invert ? 255 : 0;
  double cx = start.centre_px.x(), cy = start.centre_px.y();
  double R = start.radius_px, A = start.amplitude, s = start.edge_sigma_px;
  DiscFit out;
  out.centre_px = start.centre_px;
  if (!(R > 1.0) || !(A > 0) || !(s > 0)) return out;
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  for (int it = 0; it < max_iterations; ++it) {
    // The window: every pixel the rim's blur reaches (3 s past the pixel's half width), plus half a
    // pixel of background.
    const double L = R + 0.5 + 3 * s + 0.5;
    const int y0 = static_cast<int>(std::floor(cy - L)), y1 = static_cast<int>(std::ceil(cy + L));
    if (static_cast<int>(std::floor(cx - L)) < 0 || y0 < 0 || static_cast<int>(std::ceil(cx + L)) >= im.cols ||
        y1 >= im.rows)
      return out;
    // Normal equations, upper triangle, unrolled: this loop is the fit's whole cost.
    double h00 = 0, h01 = 0, h02 = 0, h03 = 0, h04 = 0, h11 = 0, h12 = 0, h13 = 0, h14 = 0, h22 = 0, h23 = 0,
           h24 = 0, h33 = 0, h34 = 0, h44 = 0, g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0;
    const double L2 = L * L, deep = R - 0.5 - 3 * s, inv_s = 1 / s;
    const double deep2 = deep > 0 ? deep * deep : -1;
    for (int y = y0; y <= y1; ++y) {
      const double dy = y - cy, dy2 = dy * dy;
      if (dy2 > L2) continue;
      const double half = std::sqrt(L2 - dy2);
      const int xa = static_cast<int>(std::ceil(cx - half)), xb = static_cast<int>(std::floor(cx + half));
      const std::uint8_t* row = im.ptr<std::uint8_t>(y);
      const double row_bg = bg.at(0, y);
      for (int x = xa; x <= xb; ++x) {
        const double dx = x - cx, d2 = dx * dx + dy2;
        const double v = (row[x] ^ flip) - (row_bg + bg.slope_x * x);
        if (d2 < deep2) {  // deep inside: only A is in the model
          h33 += 1, g3 += v - A;
          continue;
        }
        const double d = std::max(std::sqrt(d2), 1e-9);
        // The edge across one pixel: a Gaussian blur s integrated over the pixel's width,
        // E = s (G(t+) - G(t-)), t+- = (R - d +- 0.5) / s, G(u) = u Phi(u) + phi(u).
        const double tp = (R - d + 0.5) * inv_s, tm = (R - d - 0.5) * inv_s;
        double Pp, pp, Pm, pm;
        nt.eval(tp, Pp, pp);
        nt.eval(tm, Pm, pm);
        const double E = s * ((tp * Pp + pp) - (tm * Pm + pm));
        const double k = A * (Pp - Pm);  // A dE / d(R - d)
        const double e = v - A * E;
        const double j0 = k * dx / d, j1 = k * dy / d, j2 = k, j3 = E, j4 = A * (pp - pm);
        h00 += j0 * j0, h01 += j0 * j1, h02 += j0 * j2, h03 += j0 * j3, h04 += j0 * j4;
        h11 += j1 * j1, h12 += j1 * j2, h13 += j1 * j3, h14 += j1 * j4;
        h22 += j2 * j2, h23 += j2 * j3, h24 += j2 * j4;
        h33 += j3 * j3, h34 += j3 * j4, h44 += j4 * j4;
        g0 += j0 * e, g1 += j1 * e, g2 += j2 * e, g3 += j3 * e, g4 += j4 * e;
      }
    }
    Mat5 H;
    H << h00, h01, h02, h03, h04, h01, h11, h12, h13, h14, h02, h12, h22, h23, h24, h03, h13, h23, h33, h34, h04,
        h14, h24, h34, h44;
    Vec5 g;
    g << g0, g1, g2, g3, g4;
    const Eigen::LDLT<Mat5> ldlt(H);
    if (ldlt.info() != Eigen::Success) return out;
    const Vec5 step = ldlt.solve(g);
    if (!step.allFinite()) return out;
    cx += step(0), cy += step(1), R += step(2), A += step(3), s += step(4);
    out.iterations = it + 1;
    if ((Vec2(cx, cy) - start.centre_px).norm() > 1.0 || R < 0.5 * start.radius_px || R > 2 * start.radius_px ||
        !(A > 0.25 * start.amplitude) || A > 4 * start.amplitude || s < 0.1 || s > 3)
      return out;
    // Near the answer the steps shrink quadratically: after one below 1e-3 px the next is ~1e-5.
    if (std::hypot(step(0), step(1)) < 1e-3) break;
  }
  out.centre_px = Vec2(cx, cy);
  out.radius_px = R, out.amplitude = A, out.edge_sigma_px = s;
  out.ok = true;
  return out;
}

}  // namespace humanpt
