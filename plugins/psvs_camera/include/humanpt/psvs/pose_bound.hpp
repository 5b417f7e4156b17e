#pragma once
// Cramér-Rao lower bounds: how well ANY estimator could measure a scene's parameters from one complex
// image with white Gaussian noise on every pixel. The Fisher information about parameters p is
// sum over pixels of (d mu / dp)(d mu / dp)^T / sigma^2, mu the expected (noise-free) image; the
// covariance of an unbiased estimate is at least its inverse. Used to tell a detector's excess noise
// from the physics of a geometry (bench_simulation --noise-sweep, docs/experiments.md).
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/tob_layout.hpp>

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace humanpt {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// The discs of a scene for parameter vector p.
using SceneOfParams = std::function<std::vector<Disc>(const Eigen::VectorXd& p)>;

/// Fisher information about p per unit pixel noise variance (divide by sigma^2): sum over the pixels
/// of d mu/dp d mu/dp^T, with d mu/dp by central differences of render_expected() with the given
/// steps (small enough for the image to be locally linear, large enough against float rounding:
/// about 0.05 px of image motion). @throws std::invalid_argument on sizes that do not match.
Eigen::MatrixXd image_information(const PsvsRenderer& renderer, const SceneOfParams& scene,
                                  const Eigen::VectorXd& p, const Eigen::VectorXd& step);

/// The same for the TOB pose at ^C T_G: parameters (t_u, t_v, t_w) mm, G moved along its own axes,
/// then (r_u, r_v, r_w) rad, G turned about them: ^C T_G' = ^C T_G [exp(r), t].
Mat6 tob_pose_information(const PsvsRenderer& renderer, const TobLayout& layout, const Pose& cTg);

/// ^C T_G moved by the six parameters of tob_pose_information().
Pose moved_in_g(const Pose& cTg, const Eigen::Matrix<double, 6, 1>& p);

}  // namespace humanpt
