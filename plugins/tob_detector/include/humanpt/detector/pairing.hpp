#pragma once
// Pairing the blobs of the complex image into the two views of each source, triangulating them and
// labelling them A, B, C (paper section 4, step 5). Two blobs of one source lie on (nearly) one scan
// line with the left view at the larger u - u0; when several blobs share a row (two sources at the same
// height) the row alone is ambiguous, so every consistent assignment is triangulated and the one whose
// side lengths match the configured TOB layout wins.
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/features.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/tob_layout.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {

struct PairingResult {
  std::vector<SourcePair> pairs;  ///< complete: A, B, C in order; partial: what was found
  std::string error;              ///< why not complete
};

class Pairer {
 public:
  Pairer(const PsvsModel& model, const TobLayout& layout, const DetectorParams& params);

  /// `previous` (may be empty): last frame's labelled pairs, used to label partial views and to break
  /// ties of symmetric layouts.
  PairingResult pair(const std::vector<Blob>& blobs, const std::vector<SourcePair>& previous) const;

  /// Tracking shortcut: blob indices already labelled (right A, B, C, left A, B, C) by the prediction.
  /// Checks them as pair() would (scan line, range, sides, chirality); empty when they do not hold.
  std::vector<SourcePair> check_labelled(const std::vector<Blob>& blobs, const std::array<int, 6>& idx) const;

  const PsvsModel& model() const { return model_; }

 private:
  struct Candidate {
    int right, left;
    Vec2 r_px, l_px;
    Vec3 p_mm;
    double residual_px;
  };
  std::vector<Candidate> candidates(const std::vector<Blob>& blobs) const;
  /// One right/left assignment: scan line, disparity and depth range, blob sizes. nullopt when it fails.
  std::optional<Candidate> test_pair(const std::vector<Blob>& blobs, int r, int l, const Vec2& ur, const Vec2& ul) const;
  /// Squared side-length error of points labelled A, B, C, or nullopt when a side is out of tolerance
  /// or the chirality is wrong.
  std::optional<double> layout_cost(const Vec3 (&P)[3]) const;
  static SourcePair to_pair(const Candidate& c, SourceLabel label);
  bool side_ok(double measured, double expected) const;
  void label_partial(std::vector<SourcePair>& pairs, const std::vector<SourcePair>& previous) const;

  PsvsModel model_;
  TobLayout layout_;
  DetectorParams p_;
  std::array<double, 3> sides_;  // |BC|, |CA|, |AB|
  double min_disp_px_, max_disp_px_;
};

}  // namespace humanpt
