// The paper's square-grid corner detector (appendix); the steps are listed in square_grid.hpp.
#include <humanpt/camera_calibration/square_grid.hpp>

#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <queue>
#include <sstream>

namespace humanpt::calib {
namespace {

using P2 = cv::Point2d;

double norm2(const P2& p) { return p.x * p.x + p.y * p.y; }

struct Blob {
  int label = 0;
  int area = 0;
  P2 centroid;
  cv::Rect box;
};

struct Square {
  int gi = 0, gj = 0;             // grid coordinates (relative to the first square)
  std::array<P2, 4> corner;       // grid order: TL, TR, BR, BL of the grid axes
  bool from_templates = false;
  P2 centre() const { return 0.25 * (corner[0] + corner[1] + corner[2] + corner[3]); }
  // Grid axes at this square, scaled to one pitch.
  P2 ex(double k) const { return 0.5 * k * ((corner[1] + corner[2]) - (corner[0] + corner[3])); }
  P2 ey(double k) const { return 0.5 * k * ((corner[3] + corner[2]) - (corner[0] + corner[1])); }
};

double quad_area(const std::array<P2, 4>& c);

class Detector {
 public:
  Detector(const cv::Mat& grey, const SquareGridOptions& opt, int cross) : grey_(grey), opt_(opt) {
    cv::threshold(grey, bin_, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);  // 255 = "C" (dark square)
    // A seed is the centre of a cross of C pixels only: erosion by the cross is exactly that test.
    cv::erode(bin_, seeds_, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(cross, cross)));
    labels_ = cv::Mat1i(grey.size(), 0);
  }

  SquareGridResult run();

 private:
  bool grow(const cv::Point& seed, const cv::Rect& window, Blob& blob);
  bool find_seed(const P2& near, double radius, cv::Point& seed) const;
  bool square_from_blob(const Blob& blob, Square& sq);
  bool template_corners(const Blob& blob, std::array<P2, 4>& c) const;
  bool outline_corners(const Blob& blob, std::array<P2, 4>& c) const;
  void refine(Square& sq) const;
  bool refine_once(Square& sq, bool fit_model) const;
  bool edge_line(const P2& a, const P2& b, double margin_a, double margin_b, bool fit_model, P2& point, P2& dir) const;
  void fit_edge_model(const P2& a, double len, double margin_a, double margin_b, double half, P2& point, P2& dir) const;
  double sample(double x, double y) const;

  const cv::Mat& grey_;
  SquareGridOptions opt_;
  cv::Mat bin_, seeds_;
  cv::Mat1i labels_;
  int next_label_ = 1;
};

bool Detector::grow(const cv::Point& seed, const cv::Rect& window, Blob& blob) {
  const int label = next_label_++;
  std::vector<cv::Point> stack{seed};
  labels_(seed) = label;
  double sx = 0, sy = 0;
  int n = 0, x0 = seed.x, x1 = seed.x, y0 = seed.y, y1 = seed.y;
  bool touches = false;
  const int max_area = window.area() / 2 + 1;
  while (!stack.empty()) {
    const cv::Point p = stack.back();
    stack.pop_back();
    sx += p.x, sy += p.y, ++n;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    if (n > max_area) return false;  // not a square: the C region leaks beyond its region
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const cv::Point q(p.x + dx[k], p.y + dy[k]);
      if (!window.contains(q)) {
        touches = true;
        continue;
      }
      if (bin_.at<uchar>(q) && labels_(q) == 0) {
        labels_(q) = label;
        stack.push_back(q);
      }
    }
  }
  blob = {label, n, P2(sx / n, sy / n), cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)};
  const double fill = double(n) / blob.box.area();
  return !touches && n >= 16 && fill > 0.3;
}

bool Detector::find_seed(const P2& near, double radius, cv::Point& seed) const {
  const cv::Rect img(0, 0, grey_.cols, grey_.rows);
  const cv::Rect win = cv::Rect(cv::Point(int(near.x - radius), int(near.y - radius)),
                                cv::Point(int(near.x + radius) + 2, int(near.y + radius) + 2)) & img;
  double best = radius * radius;
  bool found = false;
  for (int y = win.y; y < win.y + win.height; ++y) {
    const uchar* s = seeds_.ptr<uchar>(y);
    const int* l = labels_[y];
    for (int x = win.x; x < win.x + win.width; ++x) {
      if (!s[x] || l[x]) continue;
      const double d = norm2(P2(x, y) - near);
      if (d < best) best = d, seed = cv::Point(x, y), found = true;
    }
  }
  return found;
}

// The two 11x11 X templates, legs along the diagonals (pixels 2..5 from the centre). Orientation q has its
// square-colour leg along kLeg[q]: q = 0 finds a corner with the square to its lower right (image TL corner),
// then TR, BR, BL: a 90 deg rotation per step.
const int kLeg[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};

bool Detector::template_corners(const Blob& blob, std::array<P2, 4>& c) const {
  const cv::Rect img(6, 6, grey_.cols - 12, grey_.rows - 12);
  const cv::Rect scan = cv::Rect(blob.box.x - 6, blob.box.y - 6, blob.box.width + 12, blob.box.height + 12) & img;
  std::array<P2, 4> sum{};
  std::array<int, 4> count{};
  for (int y = scan.y; y < scan.y + scan.height; ++y) {
    for (int x = scan.x; x < scan.x + scan.width; ++x) {
      for (int q = 0; q < 4; ++q) {
        bool ok = true;
        for (int leg = 0; leg < 4 && ok; ++leg) {
          const int lx = kLeg[(q + leg) % 4][0], ly = kLeg[(q + leg) % 4][1];
          for (int k = 2; k <= 5 && ok; ++k) {
            const int px = x + k * lx, py = y + k * ly;
            const bool is_c = bin_.at<uchar>(py, px) != 0;
            // Leg 0 in the square's colour and on this very square; the other three on the substrate.
            ok = leg == 0 ? (is_c && labels_(py, px) == blob.label) : !is_c;
          }
        }
        // The centre pixel may be either colour: "C" template and "S" template, inner and outer side.
        if (ok) sum[q] += P2(x, y), ++count[q];
      }
    }
  }
  for (int q = 0; q < 4; ++q) {
    if (count[q] == 0) return false;
    c[q] = sum[q] / count[q];
  }
  return true;
}

bool Detector::outline_corners(const Blob& blob, std::array<P2, 4>& c) const {
  const cv::Rect roi = cv::Rect(blob.box.x - 1, blob.box.y - 1, blob.box.width + 2, blob.box.height + 2) &
                       cv::Rect(0, 0, grey_.cols, grey_.rows);
  cv::Mat mask = (labels_(roi) == blob.label);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, roi.tl());
  if (contours.empty()) return false;
  const auto& contour = *std::max_element(contours.begin(), contours.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });
  std::vector<cv::Point> hull, poly;
  cv::convexHull(contour, hull);
  for (double eps = 1.0; eps < 0.3 * std::max(blob.box.width, blob.box.height); eps *= 1.3) {
    cv::approxPolyDP(hull, poly, eps, true);
    if (poly.size() <= 4) break;
  }
  if (poly.size() != 4) return false;
  // Clockwise in the image (y down) from the vertex with the smallest x + y, as the templates order them.
  std::array<P2, 4> v;
  for (int k = 0; k < 4; ++k) v[k] = P2(poly[k].x, poly[k].y);
  const P2 m = 0.25 * (v[0] + v[1] + v[2] + v[3]);
  std::sort(v.begin(), v.end(), [&](const P2& a, const P2& b) {
    return std::atan2(a.y - m.y, a.x - m.x) < std::atan2(b.y - m.y, b.x - m.x);
  });
  int first = 0;
  for (int k = 1; k < 4; ++k)
    if (v[k].x + v[k].y < v[first].x + v[first].y) first = k;
  for (int k = 0; k < 4; ++k) c[k] = v[(first + k) % 4];
  return true;
}

double quad_area(const std::array<P2, 4>& c) {
  double a = 0;
  for (int k = 0; k < 4; ++k) a += c[k].x * c[(k + 1) % 4].y - c[(k + 1) % 4].x * c[k].y;
  return 0.5 * std::abs(a);
}

bool Detector::square_from_blob(const Blob& blob, Square& sq) {
  sq.from_templates = template_corners(blob, sq.corner);
  // A strongly sheared square can put two of its corners under one template orientation: the clusters then
  // do not span the square. Their quadrilateral's area says so; the outline takes over.
  if (sq.from_templates && std::abs(quad_area(sq.corner) / blob.area - 1.0) > 0.25) sq.from_templates = false;
  if (!sq.from_templates && !outline_corners(blob, sq.corner)) return false;
  if (opt_.refine) refine(sq);
  return true;
}

double Detector::sample(double x, double y) const {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= grey_.cols || y0 + 1 >= grey_.rows) return -1;
  const double fx = x - x0, fy = y - y0;
  const uchar* r0 = grey_.ptr<uchar>(y0);
  const uchar* r1 = grey_.ptr<uchar>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// The edge between two rough corners: grey profiles across it, each edge point the gradient-weighted centre
// of its profile (unbiased for a symmetric blur), two passes (the second centred on the first line, so that
// the noise floor pulls towards the edge and not towards the rough guess), then a least-squares line.
bool Detector::edge_line(const P2& a, const P2& b, double margin_a, double margin_b, bool fit_model, P2& point,
                         P2& dir) const {
  const double len = std::sqrt(norm2(b - a));
  if (len < 6) return false;
  dir = (b - a) / len;
  const P2 n(-dir.y, dir.x);
  const double half = std::min(3.5, 0.3 * len);
  const double step = 0.25;
  const int samples = int(2 * half / step) + 1;
  P2 base = a;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<cv::Point2f> pts;
    std::vector<double> prof(samples);
    for (double s = margin_a; s <= len - margin_b; s += 1.0) {
      const P2 c = base + s * dir;
      bool inside = true;
      for (int i = 0; i < samples && inside; ++i) {
        const P2 p = c + (-half + i * step) * n;
        prof[i] = sample(p.x, p.y);
        inside = prof[i] >= 0;
      }
      if (!inside) continue;
      double gmax = 0;
      std::vector<double> g(samples - 1);
      for (int i = 0; i + 1 < samples; ++i) gmax = std::max(gmax, g[i] = std::abs(prof[i + 1] - prof[i]));
      if (gmax < 2.0) continue;
      double w = 0, wx = 0;
      for (int i = 0; i + 1 < samples; ++i) {
        const double gi = std::max(0.0, g[i] - 0.2 * gmax);  // the noise floor out
        w += gi, wx += gi * (-half + (i + 0.5) * step);
      }
      if (w <= 0) continue;
      const P2 e = c + (wx / w) * n;
      pts.emplace_back(float(e.x), float(e.y));
    }
    if (pts.size() < 3) return false;
    cv::Vec4f line;
    cv::fitLine(pts, line, cv::DIST_L2, 0, 0.01, 0.01);
    dir = P2(line[0], line[1]);
    if (dir.dot(b - a) < 0) dir = -dir;
    point = P2(line[2], line[3]);
    // Next pass: profiles centred on the fitted line, from the foot of a.
    base = point + ((a - point).dot(dir)) * dir;
  }
  if (fit_model) fit_edge_model(base, len, margin_a, margin_b, half, point, dir);
  return true;
}

// The edge line refined on the pixels themselves: every pixel of the band along the edge (between the margins,
// within `half` of the line) fitted by a blurred step, I = a + c Phi(d / s) with d the pixel's signed distance
// from the line, by Gauss-Newton over the line's angle and offset, a, c and s. The profile centroids above sample
// the image by bilinear interpolation; along an edge within a few degrees of a pixel axis every profile has
// the same sub-pixel phase, so interpolation's phase error does not average out along the edge (such edges'
// lines were 3x further off on rendered boards). The pixel values themselves have no phase error. The line
// is kept as it was when the fit does not converge close to it.
void Detector::fit_edge_model(const P2& a, double len, double margin_a, double margin_b, double half, P2& point,
                              P2& dir) const {
  const P2 c0 = a + (0.5 * (margin_a + len - margin_b)) * dir;  // the band's middle, on the line
  const P2 n0(-dir.y, dir.x);
  std::vector<cv::Point> px;
  std::vector<double> value;
  const double reach = 0.5 * (len - margin_a - margin_b) + half + 1;
  const int x0 = std::max(0, int(std::floor(c0.x - reach))), x1 = std::min(grey_.cols - 1, int(std::ceil(c0.x + reach)));
  const int y0 = std::max(0, int(std::floor(c0.y - reach))), y1 = std::min(grey_.rows - 1, int(std::ceil(c0.y + reach)));
  const double t0 = margin_a - (0.5 * (margin_a + len - margin_b)), t1 = -t0;
  double lo = 0, hi = 0;
  int n_lo = 0, n_hi = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const P2 r = P2(x, y) - c0;
      const double t = r.dot(dir), d = r.dot(n0);
      if (t < t0 || t > t1 || std::abs(d) > half) continue;
      const double v = grey_.at<uchar>(y, x);
      px.emplace_back(x, y), value.push_back(v);
      if (d < -1.5) lo += v, ++n_lo;
      if (d > 1.5) hi += v, ++n_hi;
    }
  if (px.size() < 20 || !n_lo || !n_hi) return;
  // theta: the normal's angle; delta: the line's offset along it from c0.
  double theta = std::atan2(n0.y, n0.x), delta = 0, base = lo / n_lo, contrast = hi / n_hi - base, blur = 1.0;
  if (std::abs(contrast) < 10) return;
  const double theta0 = theta;
  bool converged = false;
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix<double, 5, 5> H = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> g = Eigen::Matrix<double, 5, 1>::Zero();
    const P2 n(std::cos(theta), std::sin(theta)), dn(-std::sin(theta), std::cos(theta));
    for (size_t i = 0; i < px.size(); ++i) {
      const P2 r = P2(px[i].x, px[i].y) - c0;
      const double d = r.dot(n) - delta, z = d / blur;
      const double Phi = 0.5 * std::erfc(-z / std::sqrt(2.0)), pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
      const double e = base + contrast * Phi - value[i];
      Eigen::Matrix<double, 5, 1> J;
      J << contrast * pdf * r.dot(dn) / blur, -contrast * pdf / blur, 1.0, Phi, -contrast * pdf * z / blur;
      H += J * J.transpose(), g += J * e;
    }
    const Eigen::Matrix<double, 5, 1> step = -H.ldlt().solve(g);
    if (!step.allFinite()) return;
    theta += step[0], delta += step[1], base += step[2], contrast += step[3], blur += step[4];
    if (!(blur > 0.2 && blur < 5) || std::abs(delta) > 1.5 || std::abs(theta - theta0) > 0.1) return;
    if (std::abs(step[1]) < 1e-4 && std::abs(step[0]) < 1e-6) {  // far below the lines' noise (~0.005 px)
      converged = true;
      break;
    }
  }
  if (!converged) return;
  const P2 n(std::cos(theta), std::sin(theta));
  point = c0 + delta * n;
  dir = P2(n.y, -n.x);  // n0 = (-dir.y, dir.x) before: the same sense along the edge
}

void Detector::refine(Square& sq) const {
  // Twice: rough corners (the template clusters, or the outline at acute, slanted corners) can be a few px
  // off; the second pass samples the edges between the first pass's corners.
  // The pixel-level edge fit (fit_edge_model) only in the second, where the corners are already close.
  for (int pass = 0; pass < 2; ++pass)
    if (!refine_once(sq, pass == 1 && opt_.pixel_edge_fit)) return;
}

bool Detector::refine_once(Square& sq, bool fit_model) const {
  std::array<P2, 4> pt, dir;
  double longest = 0;
  for (int k = 0; k < 4; ++k) longest = std::max(longest, norm2(sq.corner[(k + 1) % 4] - sq.corner[k]));
  // (0.3 x the longest edge)^2: thin, slanted squares have rough corners several px off along their long edges.
  const double limit = std::max(9.0, 0.09 * longest);
  // Keep the profiles off the corners: at a corner of angle theta a profile of half-length h meets the other
  // edge within h / tan(theta) of the corner (acute corners of slanted squares), plus the blurred tip.
  std::array<double, 4> margin;
  for (int k = 0; k < 4; ++k) {
    const P2 e1 = sq.corner[(k + 1) % 4] - sq.corner[k], e0 = sq.corner[(k + 3) % 4] - sq.corner[k];
    const double c = e1.dot(e0) / std::sqrt(norm2(e1) * norm2(e0));
    const double theta = std::acos(std::clamp(c, -1.0, 1.0));
    margin[size_t(k)] = std::max(3.0, 4.5 / std::tan(std::clamp(theta, 0.17, 1.5)) + 1.5);
  }
  for (int k = 0; k < 4; ++k) {
    const double len = std::sqrt(norm2(sq.corner[(k + 1) % 4] - sq.corner[k]));
    double ma = margin[size_t(k)], mb = margin[size_t((k + 1) % 4)];
    if (ma + mb > 0.7 * len) {  // short edge: keep its middle 30 %
      const double f = 0.7 * len / (ma + mb);
      ma *= f, mb *= f;
    }
    if (!edge_line(sq.corner[k], sq.corner[(k + 1) % 4], ma, mb, fit_model, pt[k], dir[k])) return false;
  }
  std::array<P2, 4> refined;
  for (int k = 0; k < 4; ++k) {
    const int e0 = (k + 3) % 4, e1 = k;  // corner k joins edge k-1 (ends at k) and edge k (starts at k)
    const double det = dir[e0].x * (-dir[e1].y) - dir[e0].y * (-dir[e1].x);
    if (std::abs(det) < 1e-6) return false;
    const P2 r = pt[e1] - pt[e0];
    const double t = (r.x * (-dir[e1].y) - r.y * (-dir[e1].x)) / det;
    refined[k] = pt[e0] + t * dir[e0];
    if (norm2(refined[k] - sq.corner[k]) > limit) return false;  // ran away: keep the rough corners
  }
  sq.corner = refined;
  return true;
}

SquareGridResult Detector::run() {
  SquareGridResult res;
  const cv::Rect img(0, 0, grey_.cols, grey_.rows);
  const double k = opt_.pitch_over_side;
  P2 start = opt_.start_px.x < 0 ? P2(0.5 * (grey_.cols - 1), 0.5 * (grey_.rows - 1))
                                 : P2(opt_.start_px.x, opt_.start_px.y);
  // First square: the seed nearest the start point whose region grows into a square-like blob; the search
  // window doubles until it holds a seed (no scan of the whole image when the board is near the start).
  std::vector<Square> squares;
  const double diag = std::hypot(grey_.cols, grey_.rows);
  int tries = 0;
  for (double radius = 16; squares.empty() && tries < 20;) {
    cv::Point seed;
    if (!find_seed(start, radius, seed)) {
      if (radius > diag) break;
      radius *= 2;
      continue;
    }
    ++tries;
    Blob blob;
    const int half = std::max(grey_.cols, grey_.rows) / 6;
    const cv::Rect win = cv::Rect(seed.x - half, seed.y - half, 2 * half, 2 * half) & img;
    Square sq;
    if (grow(seed, win, blob) && square_from_blob(blob, sq)) squares.push_back(sq);
  }
  if (tries == 0) {
    res.reason = "no seed: no dark region holds the cross template";
    return res;
  }
  if (squares.empty()) {
    res.reason = "no square grows from the seeds near the start point";
    return res;
  }
  // Ordered segmentation: from each square, the seeds of its four grid neighbours, predicted from its
  // centre and slope, searched only around the predicted point.
  std::map<std::pair<int, int>, int> at;
  at[{0, 0}] = 0;
  std::queue<int> todo;
  todo.push(0);
  const int limit = 2 * opt_.cols * opt_.rows + 4;
  while (!todo.empty() && int(squares.size()) < limit) {
    const Square cur = squares[todo.front()];
    todo.pop();
    const P2 ex = cur.ex(k), ey = cur.ey(k);
    const double radius = 0.35 * std::sqrt(std::min(norm2(ex), norm2(ey)));
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const std::pair<int, int> key{cur.gi + di[d], cur.gj + dj[d]};
      if (at.count(key)) continue;
      const P2 predicted = cur.centre() + di[d] * ex + dj[d] * ey;
      cv::Point seed;
      if (!find_seed(predicted, radius, seed)) continue;
      const double side = std::sqrt(std::max(norm2(ex), norm2(ey))) / k;
      const int half = int(1.5 * side) + 8;
      const cv::Rect win = cv::Rect(int(predicted.x) - half, int(predicted.y) - half, 2 * half, 2 * half) & img;
      Blob blob;
      Square sq;
      if (!grow(seed, win, blob) || !square_from_blob(blob, sq)) continue;
      // Relabel its corners so that its axes follow the grid's (a cyclic shift keeps the winding).
      int best = 0;
      double best_dot = -1e300;
      for (int r = 0; r < 4; ++r) {
        Square t = sq;
        for (int c = 0; c < 4; ++c) t.corner[c] = sq.corner[(c + r) % 4];
        // Both axes, as unit vectors: with strong shear one axis alone can favour the wrong shift.
        const P2 a = t.ex(1), b = t.ey(1);
        const double dot = a.dot(ex) / std::sqrt(norm2(a) * norm2(ex)) + b.dot(ey) / std::sqrt(norm2(b) * norm2(ey));
        if (dot > best_dot) best_dot = dot, best = r;
      }
      Square t = sq;
      for (int c = 0; c < 4; ++c) t.corner[c] = sq.corner[(c + best) % 4];
      if (norm2(t.centre() - predicted) > 4 * radius * radius) continue;
      t.gi = key.first, t.gj = key.second;
      at[key] = int(squares.size());
      squares.push_back(t);
      todo.push(int(squares.size()) - 1);
    }
  }
  res.squares_found = int(squares.size());
  int i0 = 1 << 30, i1 = -(1 << 30), j0 = i0, j1 = i1;
  for (const auto& s : squares)
    i0 = std::min(i0, s.gi), i1 = std::max(i1, s.gi), j0 = std::min(j0, s.gj), j1 = std::max(j1, s.gj);
  int span_i = i1 - i0 + 1, span_j = j1 - j0 + 1;
  const bool fits = span_i == opt_.cols && span_j == opt_.rows;
  const bool turned = span_i == opt_.rows && span_j == opt_.cols;
  if (int(squares.size()) != opt_.cols * opt_.rows || !(fits || turned)) {
    std::ostringstream os;
    os << "found " << squares.size() << " squares spanning " << span_i << " x " << span_j << ", expected "
       << opt_.cols << " x " << opt_.rows;
    res.reason = os.str();
    return res;
  }
  // Rotating the grid labels by 90 deg: (i, j) -> (j, -i), corner c -> c + 1 (keeps the handedness).
  auto rotate90 = [](Square& s) {
    const int gi = s.gi;
    s.gi = s.gj, s.gj = -gi;
    const auto c = s.corner;
    for (int q = 0; q < 4; ++q) s.corner[q] = c[(q + 1) % 4];
  };
  if (turned && !fits)
    for (auto& s : squares) rotate90(s);
  // Of the orientations the grid's symmetry allows, take the one whose rows run most to the image's right.
  const int step = opt_.cols == opt_.rows ? 1 : 2;
  int best_turns = 0;
  double best_u = -1e300;
  for (int turns = 0; turns < 4; turns += step) {
    Square s = squares[0];
    for (int t = 0; t < turns; ++t) rotate90(s);
    if (s.ex(1).x > best_u) best_u = s.ex(1).x, best_turns = turns;
  }
  for (auto& s : squares)
    for (int t = 0; t < best_turns; ++t) rotate90(s);
  i0 = j0 = 1 << 30;
  for (const auto& s : squares) i0 = std::min(i0, s.gi), j0 = std::min(j0, s.gj);
  res.corners_px.assign(size_t(4 * opt_.cols * opt_.rows), cv::Point2f());
  for (const auto& s : squares) {
    const int idx = (s.gj - j0) * opt_.cols + (s.gi - i0);
    for (int c = 0; c < 4; ++c) res.corners_px[size_t(4 * idx + c)] = cv::Point2f(float(s.corner[c].x), float(s.corner[c].y));
    res.template_corners += s.from_templates ? 4 : 0;
  }
  res.found = true;
  return res;
}

}  // namespace

SquareGridResult detect_square_grid(const cv::Mat& grey, const SquareGridOptions& options) {
  SquareGridResult res;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols < 24 || grey.rows < 24) {
    res.reason = "expected a grey (8-bit, one channel) image of at least 24 x 24 px";
    return res;
  }
  // The 9x9 cross first (noise-proof); the 5x5 cross when the squares are too small or too slanted for it.
  for (int cross : {9, 5}) {
    Detector det(grey, options, cross);
    res = det.run();
    if (res.found) return res;
  }
  return res;
}

}  // namespace humanpt::calib
