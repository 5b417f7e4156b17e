#include <humanpt/detector/detector_params.hpp>

#include <humanpt/config.hpp>

namespace humanpt {

DetectorParams DetectorParams::from_config(const Config& config) {
  DetectorParams p;
  const ConfigNode s = config.section("detector");
  if (!s.defined()) return p;
  s.check_keys({"threshold", "threshold_mode", "adaptive_offset", "adaptive_block_px", "invert", "mask",
                "seed_cross_px", "max_blob_px", "min_area_px", "max_elongation", "min_fill",
                "centroid_margin_px", "centre", "range_mm", "max_tilt_deg", "row_tolerance_px", "side_tolerance_mm",
                "side_tolerance_rel", "triangulation", "tracking", "track_margin_px"});
  p.threshold = s.get<int>("threshold", p.threshold);
  if (p.threshold < 0 || p.threshold > 254) s.child("threshold").fail("expected a grey level in [0, 254]");
  if (s.has("threshold_mode")) {
    const auto m = s.require<std::string>("threshold_mode");
    if (m == "fixed") p.threshold_mode = ThresholdMode::Fixed;
    else if (m == "otsu") p.threshold_mode = ThresholdMode::Otsu;
    else if (m == "adaptive") p.threshold_mode = ThresholdMode::Adaptive;
    else if (m == "block_median") p.threshold_mode = ThresholdMode::BlockMedian;
    else s.child("threshold_mode").fail("expected fixed, otsu, adaptive or block_median, got \"" + m + "\"");
  }
  p.adaptive_offset = s.get<int>("adaptive_offset", p.adaptive_offset);
  if (p.adaptive_offset < 0 || p.adaptive_offset > 200)
    s.child("adaptive_offset").fail("expected 0 (automatic) or a grey level offset in [1, 200]");
  p.adaptive_block_px = s.get<int>("adaptive_block_px", p.adaptive_block_px);
  if (p.adaptive_block_px < 8 || p.adaptive_block_px > 512)
    s.child("adaptive_block_px").fail("expected a block size in [8, 512] px");
  p.invert = s.get<bool>("invert", p.invert);
  if (s.has("mask")) p.mask_file = config.resolve_path(s.require<std::string>("mask"));
  p.seed_cross_px = s.get<int>("seed_cross_px", p.seed_cross_px);
  if (p.seed_cross_px != 0 && (p.seed_cross_px < 3 || p.seed_cross_px > 9 || p.seed_cross_px % 2 == 0))
    s.child("seed_cross_px").fail("expected 0 (from the geometry) or an odd size 3, 5, 7 or 9");
  p.max_blob_px = s.get<int>("max_blob_px", p.max_blob_px);
  if (p.max_blob_px < 4 || p.max_blob_px > 256) s.child("max_blob_px").fail("expected [4, 256] px");
  p.min_area_px = s.get<int>("min_area_px", p.min_area_px);
  if (p.min_area_px < 1) s.child("min_area_px").fail("expected >= 1 px");
  p.max_elongation = s.get<double>("max_elongation", p.max_elongation);
  if (p.max_elongation < 1) s.child("max_elongation").fail("expected >= 1");
  p.min_fill = s.get<double>("min_fill", p.min_fill);
  if (p.min_fill < 0 || p.min_fill > 1) s.child("min_fill").fail("expected a fraction in [0, 1]");
  if (s.has("centre")) {
    const auto m = s.require<std::string>("centre");
    if (m == "mean") p.centre = CentreMethod::Mean;
    else if (m == "disc_fit") p.centre = CentreMethod::DiscFit;
    else s.child("centre").fail("expected mean or disc_fit, got \"" + m + "\"");
  }
  p.centroid_margin_px = s.get<int>("centroid_margin_px", p.centroid_margin_px);
  if (p.centroid_margin_px < 0 || p.centroid_margin_px > 10)
    s.child("centroid_margin_px").fail("expected [0, 10] px");
  if (s.has("range_mm")) {
    const Vec2 r = s.require<Vec2>("range_mm");
    if (!(r.x() > 0 && r.y() > r.x())) s.child("range_mm").fail("expected [near, far] with 0 < near < far mm");
    p.min_range_mm = r.x(), p.max_range_mm = r.y();
  }
  p.max_tilt_deg = s.get<double>("max_tilt_deg", p.max_tilt_deg);
  if (p.max_tilt_deg < 0 || p.max_tilt_deg >= 85) s.child("max_tilt_deg").fail("expected [0, 85) deg");
  p.row_tolerance_px = s.get<double>("row_tolerance_px", p.row_tolerance_px);
  if (p.row_tolerance_px <= 0) s.child("row_tolerance_px").fail("expected > 0 px");
  p.side_tolerance_mm = s.get<double>("side_tolerance_mm", p.side_tolerance_mm);
  if (p.side_tolerance_mm <= 0) s.child("side_tolerance_mm").fail("expected > 0 mm");
  p.side_tolerance_rel = s.get<double>("side_tolerance_rel", p.side_tolerance_rel);
  if (p.side_tolerance_rel < 0 || p.side_tolerance_rel > 0.5)
    s.child("side_tolerance_rel").fail("expected a fraction in [0, 0.5]");
  if (s.has("triangulation")) {
    const auto t = s.require<std::string>("triangulation");
    if (t == "eq4") p.triangulation = Triangulation::Eq4;
    else if (t == "ml") p.triangulation = Triangulation::MaximumLikelihood;
    else s.child("triangulation").fail("expected eq4 or ml, got \"" + t + "\"");
  }
  p.tracking = s.get<bool>("tracking", p.tracking);
  p.track_margin_px = s.get<int>("track_margin_px", p.track_margin_px);
  if (p.track_margin_px < 2 || p.track_margin_px > 512) s.child("track_margin_px").fail("expected [2, 512] px");
  return p;
}

}  // namespace humanpt
