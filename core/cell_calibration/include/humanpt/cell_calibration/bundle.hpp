#pragma once
// The cell from the TOB and the robot alone: one bundle adjustment (Ceres) of the PSVS parameters, the
// camera on the flange ^F T_C and the three light sources in the world (from which the TOB's pose ^W T_G
// and its as-built layout follow, eq. 7-8), on the blob centres of every complex image taken at stations
// whose flange poses ^W T_F the robot reports.
//
// Model (PSVS_MODEL.md): a source at ^W p is seen at ^C p = (^W T_F ^F T_C)^-1 ^W p and projected into
// both virtual cameras by the forward projection (uR, vR, uL, vL) of the simplified model.
// Free: au, av, u0R, v0R, u0L, v0L, b (the baseline) - 7; ^F T_C - 6; the sources A, B, C in W - 9.
// Fixed (not separable from the free ones here): the beam splitter's d, n, omega1 and so m and l (m adds
// to b in every disparity; l is a 0.4 mm shift along the axis), the lens distortion (the detector hands in
// undistorted points), the image size. The robot's translations fix the scale, so nothing else is gauge:
// the TOB's own frame follows from its three sources, not from a parameter.
// Units: mm, px; rotation SDs in deg about the axes of F.
#include <humanpt/features.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace humanpt::cellcal {

/// What the bundle adjustment estimates (and starts from).
struct CellEstimate {
  PsvsParams psvs;                ///< au, av, u0R, v0R, u0L, v0L, b_mm estimated; the rest kept
  Pose fTc = Pose::Identity();    ///< ^F T_C, mm
  std::array<Vec3, 3> wP_mm{};    ///< sources A, B, C in W, mm

  /// ^W T_G by eq. 7-8 from the three sources. @throws std::invalid_argument when they are collinear.
  Pose wTg() const;
  /// The sources in G (as built): what the `tob.sources` layout should be, up to its drawing frame.
  std::array<Vec3, 3> layout_g() const;
};

/// One station's observations: the flange pose and the labelled, undistorted pairs of blob centres.
struct StationObservation {
  int station = 0;               ///< index for the report
  Pose wTf = Pose::Identity();   ///< ^W T_F as the robot reported it at the capture
  std::vector<SourcePair> pairs; ///< label A, B or C with right_px / left_px (undistorted)
};

/// The 22 free parameters' standard deviations (1 sigma, scaled by the residuals' variance).
struct CellSd {
  double au = 0, av = 0, u0R = 0, v0R = 0, u0L = 0, v0L = 0, b_mm = 0;  ///< px, mm
  Vec3 fTc_t_mm = Vec3::Zero();    ///< translation of ^F T_C, in F
  Vec3 fTc_r_deg = Vec3::Zero();   ///< small rotations of ^F T_C about x, y, z of F
  std::array<Vec3, 3> wP_mm{};     ///< per source, in W
  std::array<Vec3, 3> layout_g_mm{};  ///< the as-built layout in G (propagated)
  Vec3 wTg_t_mm = Vec3::Zero();    ///< TOB position in W (propagated)
  Vec3 wTg_r_deg = Vec3::Zero();   ///< TOB orientation, small rotations about x, y, z of W (propagated)
};

struct BundleOptions {
  bool free_psvs = true;   ///< false: PSVS held at the start values (check-cell, hand-eye only)
  bool free_fTc = true;
  bool free_tob = true;    ///< false: the sources held in W (check-cell against a calibration)
  double huber_px = 1.0;   ///< robust loss scale (a blob misdetected by more is down-weighted)
  int max_iterations = 200;
};

/// Per station after the fit.
struct StationResidual {
  int station = 0;
  int sources = 0;
  double rms_px = 0;              ///< over its 4 x sources coordinates
  double max_px = 0;
  /// The TOB as this station alone sees it (triangulated with the fitted PSVS, through the fitted ^F T_C)
  /// against the fitted ^W T_G: position mm, orientation deg. nan when fewer than 3 sources.
  double tob_offset_mm = 0, tob_offset_deg = 0;
};

struct BundleResult {
  bool converged = false;
  std::string message;            ///< Ceres' summary line, or why the fit was refused
  CellEstimate estimate;
  std::optional<CellSd> sd;       ///< nullopt when the covariance could not be computed (rank deficient)
  double rms_px = 0;              ///< over every coordinate
  double sigma_px = 0;            ///< residual SD with the degrees of freedom: sqrt(SSR / (N - p))
  double start_rms_px = 0;        ///< with the start values
  int observations = 0;           ///< image coordinates (4 per source and station)
  int parameters = 0;             ///< free parameters
  int iterations = 0;
  std::vector<StationResidual> stations;
  /// Every coordinate's residual (predicted - measured, px): per station and source, (uR, vR, uL, vL).
  std::vector<std::array<double, 4>> residuals_px;
};

/// Runs the bundle adjustment from `start`. Pairs without a label A/B/C are ignored.
/// @throws std::invalid_argument when fewer coordinates than free parameters are observed.
BundleResult adjust_cell(const std::vector<StationObservation>& stations, const CellEstimate& start,
                         const BundleOptions& options = {});

/// Per-station residuals and TOB offsets of `estimate` on `stations`, no fit (for start values and checks).
std::vector<StationResidual> station_residuals(const std::vector<StationObservation>& stations,
                                               const CellEstimate& estimate, double* rms_px = nullptr);

/// The closed-form start: ^F T_C by ViSP's vpHandEyeCalibration on the TOB poses ^C T_G (one per station,
/// from the pose estimator with the nominal PSVS) and the stations' flange poses; then the sources in W as
/// the mean over the observations of ^W T_F ^F T_C ^C p (triangulated with the nominal PSVS).
/// @throws std::invalid_argument for fewer than 3 stations or when ViSP fails (with its return code).
CellEstimate initial_estimate(const std::vector<StationObservation>& observations, const std::vector<Pose>& station_wTf,
                              const std::vector<Pose>& station_cTg, const PsvsParams& nominal_psvs);

/// The ViSP hand-eye alone (eye in hand: cMo = ^C T_G, rMe = ^W T_F), mm. @throws like initial_estimate.
Pose handeye_visp(const std::vector<Pose>& wTf, const std::vector<Pose>& cTg);

}  // namespace humanpt::cellcal
