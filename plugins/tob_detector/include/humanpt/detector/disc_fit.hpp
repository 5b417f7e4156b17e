#pragma once
// A blob centre from a model fit instead of a mean: the grey of a blurred, uniformly bright disc,
//   background plane + A E(R - |p - c|), E a step blurred by a Gaussian s and integrated over a pixel,
// fitted by Gauss-Newton (c, R, A, s) to the pixels within R + 1 + 3 s of the centre (the background
// plane is the caller's, from the ring around the blob). The grey-weighted mean also
// weighs the disc's flat inside, whose pixels say nothing about where the disc is but add their noise;
// the fit weighs each pixel by how much the disc's position changes it (the rim), which is what
// the Cramer-Rao bound of the image asks (bench_simulation --noise-sweep measures both against it).
// A tilted disc's image is an ellipse; the circle fitted to it lands on the ellipse's centre, by
// symmetry, as the mean does.
#include <humanpt/geometry.hpp>

#include <opencv2/core/mat.hpp>

namespace humanpt {

/// grey(x, y) = value + slope_x (x - origin.x) + slope_y (y - origin.y).
struct PlaneBackground {
  Vec2 origin{0, 0};
  double value = 0, slope_x = 0, slope_y = 0;
  double at(double x, double y) const { return value + slope_x * (x - origin.x()) + slope_y * (y - origin.y()); }
};

struct DiscFitStart {
  Vec2 centre_px{0, 0};
  double radius_px = 3;
  double amplitude = 100;      ///< grey of the disc's inside above the background
  double edge_sigma_px = 0.5;  ///< the optics' Gaussian blur (the pixel's own width is in the model)
};

struct DiscFit {
  Vec2 centre_px{0, 0};
  double radius_px = 0, amplitude = 0, edge_sigma_px = 0;
  int iterations = 0;
  bool ok = false;  ///< false: the fit left its bounds (merged, cut or tiny blob); keep the start
};

/// Start values from a blob's mean centre and mass (its grey above the background, summed): the
/// inside's grey from the 3 x 3 pixels about the centre (well inside any disc big enough to be
/// fitted), the radius from that and the mass (A pi R^2). A radius of 0 (nothing above the
/// background there) makes fit_disc() refuse.
DiscFitStart disc_fit_start(const cv::Mat& image, bool invert, const PlaneBackground& background, const Vec2& centre_px,
                            double mass);

/// Fits the disc to `image` (CV_8UC1; grey ^ 255 when `invert`). Bounds: the centre stays within
/// 1 px of the start, the radius within [0.5, 2] x its start, the amplitude within [0.25, 4] x its
/// start, the edge sigma in [0.1, 3] px, the window inside the image; the start radius above 1 px.
DiscFit fit_disc(const cv::Mat& image, bool invert, const PlaneBackground& background, const DiscFitStart& start,
                 int max_iterations = 6);

}  // namespace humanpt
