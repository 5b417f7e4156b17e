#include <humanpt/detector/tob_detector.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <opencv2/imgcodecs.hpp>

#include <stdexcept>

namespace humanpt {
namespace {

int resolve_cross(const DetectorParams& p, const PsvsModel& m, const TobLayout& t) {
  return p.seed_cross_px ? p.seed_cross_px
                         : automatic_cross_px(m.params().au, t.source_diameter_mm, p.max_range_mm,
                                              m.params().b_mm, p.max_tilt_deg);
}

cv::Mat load_mask(const DetectorParams& p, const PsvsParams& psvs) {
  if (p.mask_file.empty()) return {};
  cv::Mat m = cv::imread(p.mask_file, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw InputError(p.mask_file + ": cannot read the detector mask (detector.mask)");
  if (m.cols != psvs.image_width || m.rows != psvs.image_height)
    throw InputError(p.mask_file + ": mask is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                     ", expected the image size " + std::to_string(psvs.image_width) + "x" +
                     std::to_string(psvs.image_height));
  return m;
}

}  // namespace

TobDetector::TobDetector(const PsvsModel& model, const TobLayout& layout, const DetectorParams& params,
                         cv::Mat mask)
    : p_(params),
      model_(model),
      seg_(params, resolve_cross(params, model, layout), mask),
      pairer_(model, layout, params) {
  if (!mask.empty() && (mask.cols != model.params().image_width || mask.rows != model.params().image_height))
    throw std::invalid_argument("detector mask size differs from the image size");
}

TobDetector::TobDetector(const Config& config)
    : TobDetector(PsvsModel(PsvsParams::from_config(config.section("psvs"))),
                  TobLayout::from_config(config.section("tob")), DetectorParams::from_config(config),
                  load_mask(DetectorParams::from_config(config), PsvsParams::from_config(config.section("psvs")))) {}

void TobDetector::reset_tracking() {
  have_track_ = false;
  previous_.clear();
}

SegmentationSettings TobDetector::segmentation() const {
  return {p_.threshold, p_.threshold_mode, p_.invert};
}

std::string TobDetector::set_segmentation(const SegmentationSettings& s) {
  if (s.threshold < 0 || s.threshold > 254)
    return "threshold " + std::to_string(s.threshold) + " is outside 0..254";
  p_.threshold = s.threshold;
  p_.threshold_mode = s.mode;
  p_.invert = s.invert;
  seg_.set_segmentation(s);
  reset_tracking();  // the last blobs were found with the old settings
  return "";
}

bool TobDetector::try_tracking(const cv::Mat& image, Detection& out) {
  std::vector<cv::Rect>& windows = windows_;
  windows.clear();
  hints_.clear();
  for (int i = 0; i < 6; ++i) {
    const Blob& b = last_[static_cast<std::size_t>(i)];
    const Vec2& mv = motion_px_[static_cast<std::size_t>(i)];
    const int m = p_.track_margin_px;
    windows.emplace_back(static_cast<int>(b.bbox_x + mv.x()) - m, static_cast<int>(b.bbox_y + mv.y()) - m,
                         b.bbox_w + 2 * m, b.bbox_h + 2 * m);
    hints_.push_back(b.centre_px + mv);
  }
  seg_.segment_windows(image, windows, scratch_, &stats_, &hints_);
  // Each predicted blob takes the nearest blob found; with six distinct matches the labels are known
  // and only three pairs need checking. Anything else goes through the general pairing.
  std::array<int, 6> idx{};
  bool distinct = scratch_.size() == 6;
  for (std::size_t k = 0; k < 6 && distinct; ++k) {
    const Vec2 predicted = last_[k].centre_px + motion_px_[k];
    double best = 1e18;
    for (std::size_t b = 0; b < scratch_.size(); ++b) {
      const double d = (scratch_[b].centre_px - predicted).squaredNorm();
      if (d < best) best = d, idx[k] = static_cast<int>(b);
    }
    for (std::size_t j = 0; j < k; ++j) distinct = distinct && idx[j] != idx[k];
  }
  std::vector<SourcePair> pairs;
  if (distinct) pairs = pairer_.check_labelled(scratch_, idx);
  if (pairs.size() != 3) pairs = pairer_.pair(scratch_, previous_).pairs;
  if (pairs.size() != 3) return false;
  out.blobs = scratch_;
  out.pairs = std::move(pairs);
  out.used_tracking = true;
  return true;
}

void TobDetector::remember(const Detection& d) {
  if (!d.complete()) {
    have_track_ = false;
    if (d.pairs.empty()) previous_.clear();
    return;
  }
  for (int s = 0; s < 3; ++s) {
    const SourcePair& sp = d.pairs[static_cast<std::size_t>(s)];
    for (int view = 0; view < 2; ++view) {
      const std::size_t k = static_cast<std::size_t>(view * 3 + s);
      const Blob& now = d.blobs[static_cast<std::size_t>(view == 0 ? sp.right_blob : sp.left_blob)];
      motion_px_[k] = have_track_ ? Vec2(now.centre_px - last_[k].centre_px) : Vec2(0, 0);
      last_[k] = now;
    }
  }
  have_track_ = p_.tracking;
  previous_ = d.pairs;
}

Detection TobDetector::detect(const cv::Mat& image) {
  Detection out;
  const auto& mp = model_.params();
  if (image.empty() || image.type() != CV_8UC1) {
    out.error = "expected an 8-bit grey image";
    reset_tracking();
    return out;
  }
  if (image.cols != mp.image_width || image.rows != mp.image_height) {
    out.error = "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
                std::to_string(mp.image_width) + "x" + std::to_string(mp.image_height);
    reset_tracking();
    return out;
  }
  if (have_track_ && try_tracking(image, out)) {
    remember(out);
    return out;
  }
  seg_.segment(image, out.blobs, &stats_);
  PairingResult pr = pairer_.pair(out.blobs, previous_);
  out.pairs = std::move(pr.pairs);
  out.error = std::move(pr.error);
  remember(out);
  return out;
}

}  // namespace humanpt
