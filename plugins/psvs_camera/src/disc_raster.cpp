#include "disc_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace humanpt::raster {
namespace {

/// Squared distance from the origin to a convex quadrilateral (0 when the origin is inside).
double distance_sq_to_quad(const std::array<Vec2, 4>& p) {
  int positive = 0, negative = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % 4];
    const Vec2 ab = b - a;
    const double cross = ab.x() * (-a.y()) - ab.y() * (-a.x());
    (cross >= 0 ? positive : negative)++;
    const double len_sq = ab.squaredNorm();
    const double t = len_sq > 0 ? std::clamp(-a.dot(ab) / len_sq, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab).squaredNorm());
  }
  return (positive == 4 || negative == 4) ? 0.0 : best;
}

/// Covered fraction of one sample cell (1/samples px wide) whose centre maps to q = Hinv (u, v, 1): a
/// linear ramp across the rim over the first-order distance to the ellipse, f / |grad f| px. Plain point
/// sampling quantises the coverage to 1/samples^2, which at 8 x 8 samples moves a centroid by ~0.01 px;
/// the ramp makes that error second order for the same number of samples.
double cell_coverage(const Vec3& q, const Eigen::Matrix<double, 2, 3>& gradient, int samples) {
  if (q.z() <= 0) return 0.0;  // the ray meets the disc plane behind the camera
  const double f = q.x() * q.x() + q.y() * q.y() - q.z() * q.z();
  const double g2 = (gradient * q).squaredNorm();
  if (!(g2 > 0)) return f <= 0 ? 1.0 : 0.0;
  // Most samples of a rim cell lie off the ramp, where the clamp below gives exactly 0 or 1: decide
  // those from squares, without the square root and the division (the bulk of the renderer's time).
  // The 1e-6 margin is far above the rounding of either form, so the result is bit for bit the same.
  const double t = samples * f;
  if (4 * t * t > g2 * (1 + 1e-6)) return t > 0 ? 0.0 : 1.0;
  return std::clamp(0.5 - t / std::sqrt(g2), 0.0, 1.0);
}

}  // namespace

std::array<ViewCamera, 2> views_of(const PsvsModel& model) {
  const PsvsParams& p = model.params();
  return {ViewCamera{model.right_centre(), p.au, p.av, p.u0R, p.v0R},
          ViewCamera{model.left_centre(), model.au_left(), model.av_left(), p.u0L, p.v0L, model.left_axes()}};
}

bool face_visible(const Disc& d, const Vec3& optical_centre_mm) {
  return d.normal.dot(optical_centre_mm - d.centre_mm) > 0;
}

/// Pixels whose square [i-0.5, i+0.5] x [j-0.5, j+0.5] meets the real interval box, plus one for safety.
/// Bounds are clamped first: a disc almost in the camera plane has an ellipse far larger than any image.
PixelBox pixels_touching(double u_min, double u_max, double v_min, double v_max) {
  auto low = [](double x) { return static_cast<int>(std::ceil(std::clamp(x, -1e7, 1e7) - 0.5)); };
  auto high = [](double x) { return static_cast<int>(std::floor(std::clamp(x, -1e7, 1e7) + 0.5)); };
  return PixelBox{low(u_min), low(v_min), high(u_max), high(v_max)}.grown(1);
}

std::optional<DiscView> disc_view(const Disc& d, const ViewCamera& cam) {
  if (!face_visible(d, cam.centre_mm)) return std::nullopt;
  const double radius_mm = 0.5 * d.diameter_mm;
  const Vec3 n = d.normal.normalized();
  const Vec3 e1 = n.unitOrthogonal();
  const Vec3 e2 = n.cross(e1);
  // In the camera's own axes (a rotated left camera: a misaligned mirror).
  const Mat3 At = cam.axes.transpose();
  const Vec3 rel = At * (d.centre_mm - cam.centre_mm);
  const Vec3 a1 = At * e1, a2 = At * e2;
  // The whole disc must be in front of the optical centre, or its image is not a bounded ellipse.
  const double nearest_depth_mm = rel.z() - radius_mm * std::hypot(a1.z(), a2.z());
  if (nearest_depth_mm <= 1e-3) return std::nullopt;

  Mat3 K;
  K << cam.au, 0, cam.u0, 0, cam.av, cam.v0, 0, 0, 1;
  Mat3 M;
  M.col(0) = radius_mm * a1;
  M.col(1) = radius_mm * a2;
  M.col(2) = rel;
  DiscView v;
  v.H = K * M;
  v.Hinv = v.H.inverse();
  // Dual conic of the ellipse; a vertical tangent u = c is the line (1, 0, -c) with l' C* l = 0.
  const Mat3 dual = v.H * Eigen::Vector3d(1, 1, -1).asDiagonal() * v.H.transpose();
  auto tangents = [&](int axis, double& lo, double& hi) {
    const double a = dual(2, 2), b = dual(axis, 2), c = dual(axis, axis);
    const double root = std::sqrt(std::max(0.0, b * b - a * c));
    lo = (b + root) / a;  // a < 0 for a disc in front of the camera
    hi = (b - root) / a;
    if (lo > hi) std::swap(lo, hi);
  };
  tangents(0, v.u_min, v.u_max);
  tangents(1, v.v_min, v.v_max);
  return v;
}

/// Adds grey * (covered fraction) of each pixel of `box` into `patch` (whose pixel (0, 0) is `origin`).
/// A homography maps a pixel square that does not cross the horizon onto the convex quadrilateral of its
/// mapped corners: all corners inside the unit disc => fully covered, quadrilateral farther than 1 from
/// the disc centre => empty, anything else (including corners behind the camera) => supersampled.
void rasterise_disc(const DiscView& dv, const PixelBox& box, const cv::Point& origin, int samples, float grey,
                    cv::Mat& patch, const LensGrid* lens) {
  // Each pixel corner, shared by up to four pixels, is mapped and classified once.
  struct Corner {
    Vec3 q;          // Hinv (u, v, 1)
    Vec2 p;          // q / q.z: unit-disc coordinates, when not behind
    bool behind;     // q.z <= 0
    bool inside;     // |p| <= 1
  };
  const int cols = box.width() + 1;
  std::vector<Corner> corner(static_cast<std::size_t>(cols) * (box.height() + 1));
  const Vec3 du = dv.Hinv.col(0), dvv = dv.Hinv.col(1), d0 = dv.Hinv.col(2);
  for (int r = 0; r <= box.height(); ++r)
    for (int c = 0; c < cols; ++c) {
      Corner& k = corner[r * cols + c];
      k.q = lens ? Vec3(dv.Hinv * lens->ideal(box.x0 + c - 0.5, box.y0 + r - 0.5))
                 : Vec3(d0 + (box.x0 + c - 0.5) * du + (box.y0 + r - 0.5) * dvv);
      k.behind = k.q.z() <= 0;
      k.p = k.behind ? Vec2(0, 0) : Vec2(k.q.head<2>() / k.q.z());
      k.inside = !k.behind && k.p.squaredNorm() <= 1.0;
    }

  const double step = 1.0 / samples;
  const float per_sample = grey / static_cast<float>(samples * samples);
  // Image conic C = Hinv' Q Hinv with Q = diag(1, 1, -1): its gradient at x = (u, v, 1) is 2 Hinv' Q q.
  const Eigen::Matrix<double, 2, 3> gradient =
      2.0 * (dv.Hinv.transpose() * Eigen::Vector3d(1, 1, -1).asDiagonal()).topRows<2>();
  for (int r = 0; r < box.height(); ++r) {
    float* out = patch.ptr<float>(box.y0 + r - origin.y);
    for (int c = 0; c < box.width(); ++c) {
      const std::array<const Corner*, 4> q{&corner[r * cols + c], &corner[r * cols + c + 1],
                                           &corner[(r + 1) * cols + c + 1], &corner[(r + 1) * cols + c]};
      const bool behind = q[0]->behind || q[1]->behind || q[2]->behind || q[3]->behind;
      float value;
      if (!behind && q[0]->inside && q[1]->inside && q[2]->inside && q[3]->inside) {
        value = grey;
      } else if (!behind && distance_sq_to_quad({q[0]->p, q[1]->p, q[2]->p, q[3]->p}) > 1.0) {
        continue;
      } else {
        double covered = 0;
        if (!lens) {
          for (int a = 0; a < samples; ++a) {
            const Vec3 row_start = q[0]->q + ((a + 0.5) * step) * dvv + (0.5 * step) * du;
            for (int b = 0; b < samples; ++b)
              covered += cell_coverage(row_start + (b * step) * du, gradient, samples);
          }
        } else {
          // Distorted: q is no longer affine in (u, v); within one pixel the lens is smooth, so the
          // samples interpolate the four mapped corners bilinearly, and the ramp's gradient is the
          // pixel's own (its mean edge vectors).
          const Vec3 eu = 0.5 * ((q[1]->q - q[0]->q) + (q[2]->q - q[3]->q));
          const Vec3 ev = 0.5 * ((q[3]->q - q[0]->q) + (q[2]->q - q[1]->q));
          Eigen::Matrix<double, 2, 3> g;
          g.row(0) = 2.0 * Eigen::Vector3d(eu.x(), eu.y(), -eu.z()).transpose();
          g.row(1) = 2.0 * Eigen::Vector3d(ev.x(), ev.y(), -ev.z()).transpose();
          for (int a = 0; a < samples; ++a) {
            const double fv = (a + 0.5) * step;
            for (int b = 0; b < samples; ++b) {
              const double fu = (b + 0.5) * step;
              const Vec3 qs = (1 - fu) * (1 - fv) * q[0]->q + fu * (1 - fv) * q[1]->q + fu * fv * q[2]->q +
                              (1 - fu) * fv * q[3]->q;
              covered += cell_coverage(qs, g, samples);
            }
          }
        }
        if (covered == 0) continue;
        value = per_sample * static_cast<float>(covered);
      }
      out[box.x0 + c - origin.x] += value;
    }
  }
}

/// Bounding box, in the measured (distorted) image, of the ideal box [u_min, u_max] x [v_min, v_max]:
/// the lens maps the region inside the box's outline to the region inside the outline's image, so
/// points along the outline bound it (8 per side; pixels_touching adds a pixel of margin).
std::array<double, 4> distorted_bounds(const PsvsModel& model, double u_min, double u_max, double v_min, double v_max) {
  std::array<double, 4> b{1e300, -1e300, 1e300, -1e300};
  for (int k = 0; k <= 8; ++k) {
    const double fu = u_min + (u_max - u_min) * k / 8.0, fv = v_min + (v_max - v_min) * k / 8.0;
    for (const Vec2& p : {Vec2(fu, v_min), Vec2(fu, v_max), Vec2(u_min, fv), Vec2(u_max, fv)}) {
      const Vec2 d = model.distort(p);
      b[0] = std::min(b[0], d.x()), b[1] = std::max(b[1], d.x()), b[2] = std::min(b[2], d.y()), b[3] = std::max(b[3], d.y());
    }
  }
  return b;
}

}  // namespace humanpt::raster
