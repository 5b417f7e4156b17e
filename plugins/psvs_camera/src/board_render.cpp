// Rendered calibration boards (board_render.hpp). Each pixel is area-sampled through the lens: the measured
// image's pixel corners are undistorted exactly (Newton), the samples inside a pixel interpolated between
// them (the distortion is smooth at that scale), then taken onto the board plane by the inverse homography.
#include <humanpt/psvs/board_render.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace humanpt {

std::vector<Vec3> BoardPattern::feature_points_mm() const {
  std::vector<Vec3> pts;
  if (kind != Kind::squares) {
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) pts.emplace_back(i * square_mm, j * square_mm, 0);
    return pts;
  }
  const double s = square_mm;
  const double off[4][2] = {{0, 0}, {s, 0}, {s, s}, {0, s}};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      for (const auto& o : off) pts.emplace_back(i * pitch_mm + o[0], j * pitch_mm + o[1], 0);
  return pts;
}

std::array<double, 4> BoardPattern::extent_mm() const {
  const double m = margin_mm > 0 ? margin_mm : (kind == Kind::squares ? pitch_mm : square_mm);
  switch (kind) {
    case Kind::chessboard:  // (cols + 1) x (rows + 1) squares around the inner corners
      return {-square_mm - m, cols * square_mm + m, -square_mm - m, rows * square_mm + m};
    case Kind::circles:
      return {-m, (cols - 1) * square_mm + m, -m, (rows - 1) * square_mm + m};
    case Kind::squares:
      return {-m, (cols - 1) * pitch_mm + square_mm + m, -m, (rows - 1) * pitch_mm + square_mm + m};
  }
  return {0, 0, 0, 0};
}

bool BoardPattern::dark_at(double x, double y) const {
  switch (kind) {
    case Kind::chessboard: {
      const double a = std::floor(x / square_mm), b = std::floor(y / square_mm);
      if (a < -1 || a > cols - 1 || b < -1 || b > rows - 1) return false;
      // The square just before the first inner corner, (-1, -1), is dark.
      return (int(a) + int(b)) % 2 == 0;
    }
    case Kind::circles: {
      const double r = 0.5 * (disc_diameter_mm > 0 ? disc_diameter_mm : 0.5 * square_mm);
      const double i = std::round(x / square_mm), j = std::round(y / square_mm);
      if (i < 0 || i > cols - 1 || j < 0 || j > rows - 1) return light_discs;
      const double dx = x - i * square_mm, dy = y - j * square_mm;
      return (dx * dx + dy * dy <= r * r) != light_discs;
    }
    case Kind::squares: {
      const double i = std::floor(x / pitch_mm), j = std::floor(y / pitch_mm);
      if (i < 0 || i > cols - 1 || j < 0 || j > rows - 1) return false;
      return x - i * pitch_mm < square_mm && y - j * pitch_mm < square_mm;
    }
  }
  return false;
}

Vec2 BoardCamera::project_ideal(const Vec3& p) const {
  const Vec3 q = axes.transpose() * (p - centre_mm);
  return Vec2(cx + fx * q.x() / q.z(), cy + fy * q.y() / q.z());
}

namespace {
struct LensFrame {
  double fx, fy, cx, cy;
};
LensFrame lens_frame(const BoardCamera& c) {
  return {c.dist_fx > 0 ? c.dist_fx : c.fx, c.dist_fy > 0 ? c.dist_fy : c.fy, c.dist_cx >= 0 ? c.dist_cx : c.cx,
          c.dist_cy >= 0 ? c.dist_cy : c.cy};
}
Vec2 distort_normalised(const std::vector<double>& k, double x, double y) {
  const double r2 = x * x + y * y;
  const double k3 = k.size() > 4 ? k[4] : 0.0;
  const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k3 * r2 * r2 * r2;
  return Vec2(x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x),
              y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y);
}
}  // namespace

Vec2 BoardCamera::distort(const Vec2& ideal) const {
  if (distortion.empty()) return ideal;
  const LensFrame f = lens_frame(*this);
  const Vec2 d = distort_normalised(distortion, (ideal.x() - f.cx) / f.fx, (ideal.y() - f.cy) / f.fy);
  return Vec2(f.cx + f.fx * d.x(), f.cy + f.fy * d.y());
}

Vec2 BoardCamera::undistort(const Vec2& measured) const {
  if (distortion.empty()) return measured;
  const LensFrame f = lens_frame(*this);
  const Vec2 target((measured.x() - f.cx) / f.fx, (measured.y() - f.cy) / f.fy);
  Vec2 x = target;
  for (int it = 0; it < 30; ++it) {
    const Vec2 r = distort_normalised(distortion, x.x(), x.y()) - target;
    if (r.norm() < 1e-15) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distort_normalised(distortion, x.x() + h, x.y()) - distort_normalised(distortion, x.x() - h, x.y())) / (2 * h);
    J.col(1) = (distort_normalised(distortion, x.x(), x.y() + h) - distort_normalised(distortion, x.x(), x.y() - h)) / (2 * h);
    x -= J.partialPivLu().solve(r);
  }
  return Vec2(f.cx + f.fx * x.x(), f.cy + f.fy * x.y());
}

BoardCamera BoardCamera::psvs_view(const PsvsModel& model, bool left) {
  const PsvsParams& p = model.params();
  BoardCamera c;
  c.width = p.image_width, c.height = p.image_height;
  c.fx = left ? model.au_left() : p.au;
  c.fy = left ? model.av_left() : p.av;
  c.cx = left ? p.u0L : p.u0R;
  c.cy = left ? p.v0L : p.v0R;
  c.centre_mm = left ? model.left_centre() : model.right_centre();
  if (left) c.axes = model.left_axes();
  c.distortion = p.distortion;
  // The real camera's lens acts on the complex image about the real camera's centre (psvs_model.cpp).
  c.dist_fx = p.au, c.dist_fy = p.av;
  c.dist_cx = p.u0.value_or(0.5 * (p.u0R + p.u0L));
  c.dist_cy = p.v0.value_or(0.5 * (p.v0R + p.v0L));
  return c;
}

Pose board_pose(const BoardPattern& p, const Vec3& centre_c, double tilt_deg, double axis_deg, double roll_deg) {
  const auto e = p.extent_mm();
  const Vec3 mid(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0);
  const Vec3 axis(std::cos(deg2rad(axis_deg)), std::sin(deg2rad(axis_deg)), 0);
  const Mat3 R = rotation_from_vector(deg2rad(roll_deg) * Vec3::UnitZ()) * rotation_from_vector(deg2rad(tilt_deg) * axis);
  Pose cTb = Pose::Identity();
  cTb.linear() = R;
  cTb.translation() = centre_c - R * mid;
  return cTb;
}

BoardView render_board(const BoardPattern& pattern, const BoardCamera& cam, const Pose& cTb,
                       const BoardRenderOptions& opt) {
  if (cam.width < 8 || cam.height < 8 || !(cam.fx > 0 && cam.fy > 0) || !std::isfinite(cam.cx + cam.cy))
    throw std::invalid_argument("render_board: camera size and focal lengths must be positive and finite");
  if (cam.distortion.size() != 0 && cam.distortion.size() != 4 && cam.distortion.size() != 5)
    throw std::invalid_argument("render_board: distortion must list 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
  const auto ext = pattern.extent_mm();
  for (double x : {ext[0], ext[1]})
    for (double y : {ext[2], ext[3]})
      if ((cam.axes.transpose() * (cTb * Vec3(x, y, 0) - cam.centre_mm)).z() <= 1.0)
        throw std::invalid_argument("render_board: the board is not wholly in front of the camera");

  // Board plane (x, y, 1) -> ideal homogeneous pixel, and back.
  // The board in the camera's own frame (its centre and axes).
  const Mat3 R = cam.axes.transpose() * cTb.linear();
  const Vec3 t = cam.axes.transpose() * (cTb.translation() - cam.centre_mm);
  Mat3 K;
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  Mat3 G;
  G.col(0) = R.col(0), G.col(1) = R.col(1), G.col(2) = t;
  const Mat3 Ginv = (K * G).inverse();

  const int W = cam.width, H = cam.height;
  // Ideal coordinates of every pixel corner (i - 0.5, j - 0.5), i in [0, W], j in [0, H].
  cv::Mat2d corners(H + 1, W + 1);
  for (int j = 0; j <= H; ++j)
    for (int i = 0; i <= W; ++i) {
      const Vec2 u = cam.undistort(Vec2(i - 0.5, j - 0.5));
      corners(j, i) = cv::Vec2d(u.x(), u.y());
    }
  const float light = float(opt.light_grey), dark = float(opt.dark_grey);
  // Grey at an ideal pixel position: the board's print, or the background where the ray misses the board.
  auto grey_at = [&](double u, double v) -> float {
    const Vec3 b = Ginv * Vec3(u, v, 1.0);
    if (b.z() <= 0) return float(opt.background_grey);
    const double x = b.x() / b.z(), y = b.y() / b.z();
    if (x < ext[0] || x > ext[1] || y < ext[2] || y > ext[3]) return float(opt.background_grey);
    return pattern.dark_at(x, y) ? dark : light;
  };
  const int S = std::max(1, opt.samples);
  cv::Mat1f img(H, W);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const cv::Vec2d c00 = corners(j, i), c10 = corners(j, i + 1), c01 = corners(j + 1, i), c11 = corners(j + 1, i + 1);
      const float g00 = grey_at(c00[0], c00[1]), g10 = grey_at(c10[0], c10[1]);
      const float g01 = grey_at(c01[0], c01[1]), g11 = grey_at(c11[0], c11[1]);
      const cv::Vec2d cc = 0.25 * (c00 + c10 + c01 + c11);
      const float gc = grey_at(cc[0], cc[1]);
      if (g00 == g10 && g00 == g01 && g00 == g11 && g00 == gc) {  // uniform pixel (features span many px)
        img(j, i) = g00;
        continue;
      }
      double sum = 0;
      for (int b = 0; b < S; ++b) {
        const double fy = (b + 0.5) / S;
        for (int a = 0; a < S; ++a) {
          const double fx = (a + 0.5) / S;
          const cv::Vec2d p = (1 - fy) * ((1 - fx) * c00 + fx * c10) + fy * ((1 - fx) * c01 + fx * c11);
          sum += grey_at(p[0], p[1]);
        }
      }
      img(j, i) = float(sum / (S * S));
    }
  }
  if (opt.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), opt.blur_sigma_px, opt.blur_sigma_px, cv::BORDER_REPLICATE);
  if (opt.noise_sigma > 0) {
    cv::Mat1f noise(H, W);
    cv::RNG rng(opt.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, opt.noise_sigma);
    img += noise;
  }
  BoardView view;
  img.convertTo(view.image, CV_8U);  // rounds and saturates
  view.all_inside = true;
  for (const Vec3& X : pattern.feature_points_mm()) {
    const Vec2 px = cam.distort(cam.project_ideal(cTb * X));
    view.feature_px.push_back(px);
    const bool in = px.x() >= 3 && px.y() >= 3 && px.x() <= W - 4 && px.y() <= H - 4;
    view.feature_inside.push_back(in);
    view.all_inside = view.all_inside && in;
  }
  return view;
}

}  // namespace humanpt
