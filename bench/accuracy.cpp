// Accuracy of the vision chain on rendered scenes it has never seen: 3D point error against the
// renderer's ground truth for the paper's eq. 4, the ML triangulation and the rigid-model fit, per
// condition; then, on the same images, each threshold mode's detection rate and centre spread.
// Prints markdown tables; progress goes to stderr.
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

using namespace humanpt;

namespace {

struct Errors {
  std::vector<double> pts;
  std::vector<double> rot_deg;
  void add(const Errors& o) {
    pts.insert(pts.end(), o.pts.begin(), o.pts.end());
    rot_deg.insert(rot_deg.end(), o.rot_deg.begin(), o.rot_deg.end());
  }
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

double max_of(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

struct Row {
  std::string name;
  int scenes = 0, complete = 0, expected_complete = 0, false_ok = 0, partial_right = 0;
  int blobs_expected = 0, blobs_found = 0;
  Errors eq4, ml, rigid;
  std::vector<double> centre_px;  ///< per found blob: distance to the projected disc centre
  void add(const Row& o) {
    scenes += o.scenes, complete += o.complete, expected_complete += o.expected_complete;
    blobs_expected += o.blobs_expected, blobs_found += o.blobs_found;
    eq4.add(o.eq4), ml.add(o.ml), rigid.add(o.rigid);
    centre_px.insert(centre_px.end(), o.centre_px.begin(), o.centre_px.end());
  }
};

// "-" where there is nothing to summarise (the partial views have no complete scene): never "nan".
std::string median_max(const std::vector<double>& v, const char* fmt) {
  if (v.empty()) return "-";
  char b[64];
  std::snprintf(b, sizeof b, fmt, quantile(v, 0.5), max_of(v));
  return b;
}

void print_row(const Row& r) {
  char rot[32] = "-";
  if (!r.rigid.rot_deg.empty()) std::snprintf(rot, sizeof rot, "%.4f", quantile(r.rigid.rot_deg, 0.5));
  std::printf("| %-14s | %4d | %4d/%-4d | %8d | %-17s | %-17s | %-17s | %-15s |\n", r.name.c_str(), r.scenes, r.complete,
              r.expected_complete, r.false_ok, median_max(r.eq4.pts, "%.4f / %.3f").c_str(),
              median_max(r.ml.pts, "%.4f / %.3f").c_str(), median_max(r.rigid.pts, "%.4f / %.3f").c_str(), rot);
}

void print_mode_row(const std::string& mode, const Row& r) {
  char blobs[16] = "-", centre[64] = "-";
  if (r.blobs_expected) std::snprintf(blobs, sizeof blobs, "%5.1f%%", 100.0 * r.blobs_found / r.blobs_expected);
  if (!r.centre_px.empty())
    std::snprintf(centre, sizeof centre, "%.4f / %.4f / %.3f", quantile(r.centre_px, 0.5), quantile(r.centre_px, 0.95),
                  max_of(r.centre_px));
  std::printf("| %-12s | %-16s | %4d/%-4d | %6s | %-28s | %-18s |\n", mode.c_str(), r.name.c_str(), r.complete,
              r.expected_complete, blobs, centre, median_max(r.ml.pts, "%.4f / %.3f").c_str());
}

// One detection scored against the scene's truth.
void score(const Scene& s, const std::vector<DiscTruth>& truth, const Detection& d, const PoseResult& pose,
           const PsvsModel& model, const std::array<Vec3, 3>& model_g, Row& row) {
  const bool all_lit = s.lit[0] && s.lit[1] && s.lit[2];
  ++row.scenes;
  row.expected_complete += all_lit;
  // Blobs: each visible disc image is found when a blob lies within 1.5 px of its projected centre.
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (!s.lit[k]) continue;
    const DiscTruth& t = truth[k];
    for (const auto& [visible, c] : {std::pair{t.visible_right, t.centre_px.right}, std::pair{t.visible_left, t.centre_px.left}}) {
      if (!visible) continue;
      ++row.blobs_expected;
      const Vec2 at = model.distort(c);
      double best = 1e9;
      for (const Blob& b : d.blobs) best = std::min(best, (b.centre_px - at).norm());
      if (best < 1.5) ++row.blobs_found, row.centre_px.push_back(best);
    }
  }
  if (!all_lit) {
    row.false_ok += pose.ok;
    const int lit = int(s.lit[0]) + int(s.lit[1]) + int(s.lit[2]);
    row.partial_right += static_cast<int>(d.pairs.size()) == lit;
  } else if (d.complete()) {
    ++row.complete;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec3& truth_mm = s.discs[k].centre_mm;
      const StereoPoint sp{d.pairs[k].right_px, d.pairs[k].left_px};
      row.eq4.pts.push_back((*model.triangulate_eq4(sp) - truth_mm).norm());
      row.ml.pts.push_back((*model.triangulate_ml(sp) - truth_mm).norm());
      if (pose.ok) row.rigid.pts.push_back((pose.cTg * model_g[k] - truth_mm).norm());
    }
    if (pose.ok) row.rigid.rot_deg.push_back(rotation_angle_deg(pose.cTg.linear(), s.cTg.linear()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of eq. 4, ML triangulation and the rigid fit on unseen rendered scenes, per threshold mode"};
  int count = 40;
  std::uint64_t seed = 2026;
  app.add_option("--count", count, "scenes per condition")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "scene seed (tests use 7 and 4242; the default is used nowhere else)");
  std::string centre = "disc_fit";
  app.add_option("--centre", centre, "blob centre: mean or disc_fit (detector.centre)")
      ->check(CLI::IsMember({"mean", "disc_fit"}));
  std::vector<std::string> mode_names{"adaptive", "block_median", "fixed", "otsu"};
  app.add_option("--modes", mode_names, "threshold modes to compare on the same images; the first gets the full table")
      ->check(CLI::IsMember({"fixed", "otsu", "adaptive", "block_median"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors are 2 (docs/cli.md), not CLI11's codes
  }

  const PsvsModel model{PsvsParams{}};
  const TobLayout layout{};
  std::vector<ThresholdMode> modes;
  for (const auto& n : mode_names)
    modes.push_back(n == "fixed" ? ThresholdMode::Fixed
                    : n == "otsu" ? ThresholdMode::Otsu
                    : n == "block_median" ? ThresholdMode::BlockMedian
                                          : ThresholdMode::Adaptive);
  std::vector<std::unique_ptr<TobDetector>> detectors;
  for (ThresholdMode m : modes) {
    DetectorParams dp;  // the library defaults (threshold 60 for the fixed mode)
    dp.threshold_mode = m;
    dp.centre = centre == "disc_fit" ? CentreMethod::DiscFit : CentreMethod::Mean;
    detectors.push_back(std::make_unique<TobDetector>(model, layout, dp));
  }
  RigidFitEstimator rigid(model, layout, PoseParams{});
  const auto model_g = layout.sources_in_g();

  // rows[mode][condition]
  std::vector<std::vector<Row>> rows(modes.size());
  const int n_total = count * static_cast<int>(all_conditions().size());
  int done = 0;
  cv::Mat img;
  for (auto cond : all_conditions()) {
    for (auto& r : rows) r.push_back(Row{to_string(cond)});
    for (int i = 0; i < count; ++i) {
      const Scene s = make_scene(cond, model, layout, RenderOptions{}, seed, i);
      const auto truth = PsvsRenderer(model, s.render).render(s.discs, img, 0);
      for (std::size_t m = 0; m < modes.size(); ++m) {
        detectors[m]->reset_tracking();
        const Detection d = detectors[m]->detect(img);
        score(s, truth, d, rigid.estimate(d), model, model_g, rows[m].back());
      }
      if (++done % 20 == 0 || done == n_total) std::cerr << "\rscenes " << done << "/" << n_total << std::flush;
    }
  }
  std::cerr << "\n";
  auto total_of = [](const std::vector<Row>& rs, const std::string& name, std::vector<std::string> only) {
    Row t;
    t.name = name;
    for (const Row& r : rs)
      if (r.name != "partial" && (only.empty() || std::find(only.begin(), only.end(), r.name) != only.end())) t.add(r);
    return t;
  };

  std::printf("3D point error (mm) against ground truth, median / max; seed %llu, %d scenes per condition, "
              "blob centre: %s, threshold mode: %s,\n",
              static_cast<unsigned long long>(seed), count, centre.c_str(), mode_names[0].c_str());
  std::printf("sigma = 2 grey noise, 550-750 mm, tilts up to 45 deg (see plugins/psvs_camera/src/scenes.cpp).\n\n");
  std::printf("false ok: scenes reported ok although a source was missing (must be 0); '-': nothing to summarise.\n\n");
  std::printf("| condition      | n    | complete  | false ok | eq. 4             | ML triangulation  | rigid fit         | rot. median deg |\n");
  std::printf("|----------------|------|-----------|----------|-------------------|-------------------|-------------------|-----------------|\n");
  for (const auto& r : rows[0]) print_row(r);
  print_row(total_of(rows[0], "all (no partial)", {}));
  const Row& partial = rows[0].back();
  std::printf("\nPartial views: %d/%d report exactly the lit sources; %d reported ok (must be 0).\n",
              partial.partial_right, partial.scenes, partial.false_ok);

  std::printf("\nThreshold modes on the same images. complete: scenes with all three sources paired; blobs: disc\n"
              "images with a blob within 1.5 px of the projected centre; centre: that distance (px, median / p95 /\n"
              "max); ML: 3D point error of the complete scenes (mm, median / max).\n\n");
  std::printf("| mode         | condition        | complete  | blobs  | centre px median / p95 / max | ML mm median / max |\n");
  std::printf("|--------------|------------------|-----------|--------|------------------------------|--------------------|\n");
  for (std::size_t m = 0; m < modes.size(); ++m) {
    for (const auto& r : rows[m]) print_mode_row(mode_names[m], r);
    print_mode_row(mode_names[m], total_of(rows[m], "bright clutter", {"glare", "lit_background"}));
    print_mode_row(mode_names[m], total_of(rows[m], "all (no partial)", {}));
  }
  std::printf("\nPosed with a source hidden (must be 0):");
  for (std::size_t m = 0; m < modes.size(); ++m) std::printf(" %s %d", mode_names[m].c_str(), rows[m].back().false_ok);
  std::printf("\n");
  return 0;
}
