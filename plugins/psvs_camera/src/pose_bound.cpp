#include <humanpt/psvs/pose_bound.hpp>

#include <Eigen/Geometry>

#include <stdexcept>
#include <string>

namespace humanpt {

Eigen::MatrixXd image_information(const PsvsRenderer& renderer, const SceneOfParams& scene,
                                  const Eigen::VectorXd& p, const Eigen::VectorXd& step) {
  const Eigen::Index n = p.size();
  if (step.size() != n)
    throw std::invalid_argument("image_information: " + std::to_string(n) + " parameters but " +
                                std::to_string(step.size()) + " steps");
  for (Eigen::Index k = 0; k < n; ++k)
    if (!(step[k] > 0)) throw std::invalid_argument("image_information: step " + std::to_string(k) + " is not positive");
  // One derivative image per parameter (float: the expected image is a float image).
  std::vector<cv::Mat> d(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd plus = p, minus = p;
    plus[k] += step[k];
    minus[k] -= step[k];
    cv::Mat diff = renderer.render_expected(scene(plus)) - renderer.render_expected(scene(minus));
    diff.convertTo(d[k], CV_64F, 1.0 / (2 * step[k]));
  }
  Eigen::MatrixXd info(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a; b < n; ++b) info(a, b) = info(b, a) = d[a].dot(d[b]);
  return info;
}

Pose moved_in_g(const Pose& cTg, const Eigen::Matrix<double, 6, 1>& p) {
  Pose delta = Pose::Identity();
  delta.linear() = rotation_from_vector(p.tail<3>());
  delta.translation() = p.head<3>();
  return cTg * delta;
}

Mat6 tob_pose_information(const PsvsRenderer& renderer, const TobLayout& layout, const Pose& cTg) {
  // Steps that move the image by about 0.05 px at the TOB's depth: lateral au * t / z and the in-plane
  // turn by that at the layout's radius; depth and the tilts 10x more, as a millimetre of depth moves
  // the image about 10x less (disparity and perspective) than one across the line of sight.
  const double z = std::max(cTg.translation().z(), 1.0);
  const double px_per_mm = renderer.model().params().au / z;
  double radius_mm = 0;
  for (const Vec3& s : layout.sources_in_g()) radius_mm = std::max(radius_mm, s.norm());
  const double t = 0.05 / px_per_mm;
  Eigen::VectorXd step(6);
  step << t, t, t * 10, t / radius_mm * 10, t / radius_mm * 10, t / radius_mm;
  const SceneOfParams scene = [&](const Eigen::VectorXd& p) {
    return tob_discs(layout, moved_in_g(cTg, p.head<6>()));
  };
  return image_information(renderer, scene, Eigen::VectorXd::Zero(6), step);
}

}  // namespace humanpt
