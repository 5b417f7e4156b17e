#pragma once
// The exact image of one light-source disc in one virtual view: the disc's homography, the pixel
// coverage of its ellipse (with a first-order ramp across the rim), optionally through the lens
// model's distortion. Internal to the renderer (renderer.cpp draws, blurs and adds the nuisances).
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/psvs/renderer.hpp>

#include <opencv2/core/mat.hpp>

#include <array>
#include <optional>

namespace humanpt::raster {

struct ViewCamera {
  Vec3 centre_mm;
  double au, av, u0, v0;
  Mat3 axes = Mat3::Identity();  ///< the camera's axes in C (columns): not identity for a misaligned mirror
};

/// The right and the left virtual camera of the model.
std::array<ViewCamera, 2> views_of(const PsvsModel& model);

bool face_visible(const Disc& d, const Vec3& optical_centre_mm);

/// Inclusive pixel rectangle.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0 || y1 < y0; }
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
  PixelBox grown(int m) const { return {x0 - m, y0 - m, x1 + m, y1 + m}; }
  PixelBox clipped(int w, int h) const {
    return {std::max(x0, 0), std::max(y0, 0), std::min(x1, w - 1), std::min(y1, h - 1)};
  }
};

/// Pixels whose square [i-0.5, i+0.5] x [j-0.5, j+0.5] meets the real interval box, plus one for safety.
PixelBox pixels_touching(double u_min, double u_max, double v_min, double v_max);

/// A disc in one view. Unit-disc coordinates (s, t): p = centre + R (s e1 + t e2). H maps (s, t, 1) to
/// homogeneous image coordinates; Hinv maps (u, v, 1) back to (s, t, 1) / depth, so its third
/// coordinate is positive exactly when the pixel's ray meets the disc plane in front of the camera.
struct DiscView {
  Mat3 H, Hinv;
  double u_min, u_max, v_min, v_max;  // bounding box of the ellipse, from its tangent lines
};

/// nullopt when the view does not see the disc's face or the disc is not wholly in front of it.
std::optional<DiscView> disc_view(const Disc& d, const ViewCamera& cam);

/// With lens distortion, where a raster grid's point lies in the ideal (undistorted) image: grid (u, v)
/// is image pixel ((u + 0.5) / scale - 0.5 + x0, (v + 0.5) / scale - 0.5 + y0), taken through the
/// model's undistortion (the same function the detector uses on the measured centres).
struct LensGrid {
  const PsvsModel* model;
  double scale;
  double x0, y0;
  Vec3 ideal(double u, double v) const {
    const Vec2 p = model->undistort(Vec2((u + 0.5) / scale - 0.5 + x0, (v + 0.5) / scale - 0.5 + y0));
    return Vec3(p.x(), p.y(), 1.0);
  }
};

/// Adds grey * (covered fraction) of each pixel of `box` into `patch` (whose pixel (0, 0) is `origin`);
/// through the lens when `lens` is given.
void rasterise_disc(const DiscView& dv, const PixelBox& box, const cv::Point& origin, int samples, float grey,
                    cv::Mat& patch, const LensGrid* lens = nullptr);

/// Bounding box [u_min, u_max, v_min, v_max] in the measured (distorted) image of the ideal box.
std::array<double, 4> distorted_bounds(const PsvsModel& model, double u_min, double u_max, double v_min, double v_max);

}  // namespace humanpt::raster
