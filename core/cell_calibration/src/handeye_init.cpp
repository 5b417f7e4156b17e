// The bundle adjustment's start: ViSP's closed-form hand-eye (vpHandEyeCalibration, eye in hand) on the
// TOB poses, then the sources in W through it. ViSP works in metres: its VVS refinement weighs rotation
// and translation errors together, so the units matter.
#include <humanpt/cell_calibration/bundle.hpp>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace humanpt::cellcal {

namespace {

vpHomogeneousMatrix to_visp_m(const Pose& p) {
  vpHomogeneousMatrix M;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M[i][j] = p.linear()(i, j);
    M[i][3] = p.translation()(i) / 1000.0;
  }
  return M;
}

Pose from_visp_m(const vpHomogeneousMatrix& M) {
  Pose p = Pose::Identity();
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = M[i][j];
    p.translation()(i) = M[i][3] * 1000.0;
  }
  // Re-orthonormalise (ViSP's matrix is rigid to ~1e-12; Pose users check 1e-6).
  const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  p.linear() = svd.matrixU() * svd.matrixV().transpose();
  return p;
}

// Sends stdout (the C++ stream and file descriptor 1) to /dev/null while it lives.
class StdoutMute {
 public:
  StdoutMute() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(1);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null_fd >= 0) ::dup2(null_fd, 1);
    if (null_fd >= 0) ::close(null_fd);
  }
  ~StdoutMute() {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, 1);
      ::close(saved_);
    }
  }
  StdoutMute(const StdoutMute&) = delete;
  StdoutMute& operator=(const StdoutMute&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

Pose handeye_visp(const std::vector<Pose>& wTf, const std::vector<Pose>& cTg) {
  if (wTf.size() != cTg.size()) throw std::invalid_argument("handeye_visp: as many TOB poses as flange poses needed");
  if (wTf.size() < 3)
    throw std::invalid_argument("handeye_visp: " + std::to_string(wTf.size()) + " station(s); at least 3 are needed");
  std::vector<vpHomogeneousMatrix> cMo, rMe;
  for (std::size_t i = 0; i < wTf.size(); ++i) {
    cMo.push_back(to_visp_m(cTg[i]));
    rMe.push_back(to_visp_m(wTf[i]));
  }
  vpHomogeneousMatrix eMc;
  int rc = -1;
  {
    // ViSP 3.5 prints its per-station check of rMo to stdout (40 lines, std::cout and printf); our
    // report gives the residuals that matter, so stdout is muted for the call.
    StdoutMute mute;
    try {
      rc = vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("ViSP vpHandEyeCalibration failed: ") + e.what());
    }
  }
  if (rc != 0) throw std::invalid_argument("ViSP vpHandEyeCalibration failed (return code " + std::to_string(rc) + ")");
  const Pose fTc = from_visp_m(eMc);
  if (!fTc.matrix().allFinite()) throw std::invalid_argument("ViSP vpHandEyeCalibration returned a non-finite ^F T_C");
  return fTc;
}

CellEstimate initial_estimate(const std::vector<StationObservation>& stations, const std::vector<Pose>& wTf,
                              const std::vector<Pose>& cTg, const PsvsParams& nominal_psvs) {
  CellEstimate e;
  e.psvs = nominal_psvs;
  e.fTc = handeye_visp(wTf, cTg);
  const PsvsModel model(nominal_psvs);
  std::array<Vec3, 3> sum{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<int, 3> n{0, 0, 0};
  for (const auto& s : stations)
    for (const SourcePair& p : s.pairs) {
      if (p.label == SourceLabel::Unknown) continue;
      const int i = static_cast<int>(p.label);
      if (const auto c = model.triangulate_ml(StereoPoint{p.right_px, p.left_px})) {
        sum[i] += s.wTf * e.fTc * *c;
        ++n[i];
      }
    }
  for (int i = 0; i < 3; ++i) {
    if (!n[i]) throw std::invalid_argument(std::string("initial_estimate: source ") + "ABC"[i] + " was never seen");
    e.wP_mm[i] = sum[i] / n[i];
  }
  return e;
}

}  // namespace humanpt::cellcal
