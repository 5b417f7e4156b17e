// Accuracy of the vision chain on rendered scenes it has never seen: 3D point error against the
// renderer's ground truth for the paper's eq. 4, the ML triangulation and the rigid-model fit, per
// condition. Prints a markdown table; progress goes to stderr.
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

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

struct Row {
  std::string name;
  int scenes = 0, complete = 0, expected_complete = 0, false_ok = 0, partial_right = 0;
  Errors eq4, ml, rigid;
};

void print_row(const Row& r) {
  auto cell = [](const Errors& e) {
    char b[64];
    std::snprintf(b, sizeof b, "%.4f / %.3f", quantile(e.pts, 0.5), e.pts.empty() ? NAN : *std::max_element(e.pts.begin(), e.pts.end()));
    return std::string(b);
  };
  std::printf("| %-12s | %4d | %4d/%-4d | %3d | %-17s | %-17s | %-17s | %.4f |\n", r.name.c_str(), r.scenes, r.complete,
              r.expected_complete, r.false_ok, cell(r.eq4).c_str(), cell(r.ml).c_str(), cell(r.rigid).c_str(),
              quantile(r.rigid.rot_deg, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of eq. 4, ML triangulation and the rigid fit on unseen rendered scenes"};
  int count = 40;
  std::uint64_t seed = 2026;
  app.add_option("--count", count, "scenes per condition")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "scene seed (tests use 7 and 4242; the default is used nowhere else)");
  std::string centre = "disc_fit";
  app.add_option("--centre", centre, "blob centre: mean or disc_fit (detector.centre)")
      ->check(CLI::IsMember({"mean", "disc_fit"}));
  CLI11_PARSE(app, argc, argv);

  const PsvsModel model{PsvsParams{}};
  const TobLayout layout{};
  DetectorParams dp;
  dp.threshold_mode = ThresholdMode::Adaptive;  // as configs/psvs_example.yaml
  dp.centre = centre == "disc_fit" ? CentreMethod::DiscFit : CentreMethod::Mean;
  TobDetector detector(model, layout, dp);
  RigidFitEstimator rigid(model, layout, PoseParams{});
  const auto model_g = layout.sources_in_g();

  std::vector<Row> rows;
  Row total;
  total.name = "all (no partial)";
  const int n_total = count * static_cast<int>(all_conditions().size());
  int done = 0;
  cv::Mat img;
  for (auto cond : all_conditions()) {
    Row row;
    row.name = to_string(cond);
    for (int i = 0; i < count; ++i) {
      const Scene s = make_scene(cond, model, layout, RenderOptions{}, seed, i);
      PsvsRenderer(model, s.render).render(s.discs, img, 0);
      detector.reset_tracking();
      const Detection d = detector.detect(img);
      const PoseResult pose = rigid.estimate(d);
      const bool all_lit = s.lit[0] && s.lit[1] && s.lit[2];
      ++row.scenes;
      row.expected_complete += all_lit;
      if (!all_lit) {
        row.false_ok += pose.ok;
        const int lit = int(s.lit[0]) + int(s.lit[1]) + int(s.lit[2]);
        row.partial_right += static_cast<int>(d.pairs.size()) == lit;
      } else if (d.complete()) {
        ++row.complete;
        for (std::size_t k = 0; k < 3; ++k) {
          const Vec3& truth = s.discs[k].centre_mm;
          const StereoPoint sp{d.pairs[k].right_px, d.pairs[k].left_px};
          row.eq4.pts.push_back((*model.triangulate_eq4(sp) - truth).norm());
          row.ml.pts.push_back((*model.triangulate_ml(sp) - truth).norm());
          if (pose.ok) row.rigid.pts.push_back((pose.cTg * model_g[k] - truth).norm());
        }
        if (pose.ok) row.rigid.rot_deg.push_back(rotation_angle_deg(pose.cTg.linear(), s.cTg.linear()));
      }
      if (++done % 20 == 0 || done == n_total) std::cerr << "\rscenes " << done << "/" << n_total << std::flush;
    }
    if (cond != SceneCondition::Partial) {
      total.scenes += row.scenes, total.complete += row.complete, total.expected_complete += row.expected_complete;
      total.eq4.add(row.eq4), total.ml.add(row.ml), total.rigid.add(row.rigid);
    }
    rows.push_back(row);
  }
  std::cerr << "\n";
  std::printf("3D point error (mm) against ground truth, median / max; seed %llu, %d scenes per condition, "
              "blob centre: %s,\n",
              static_cast<unsigned long long>(seed), count, centre.c_str());
  std::printf("sigma = 2 grey noise, 550-750 mm, tilts up to 45 deg (see plugins/psvs_camera/src/scenes.cpp).\n\n");
  std::printf("| condition    | n    | complete  | ok! | eq. 4             | ML triangulation  | rigid fit         | rot. median deg |\n");
  std::printf("|--------------|------|-----------|-----|-------------------|-------------------|-------------------|--------|\n");
  for (const auto& r : rows) print_row(r);
  print_row(total);
  const Row& partial = rows.back();
  std::printf("\nPartial views: %d/%d report exactly the lit sources; %d reported ok (must be 0).\n",
              partial.partial_right, partial.scenes, partial.false_ok);
  return 0;
}
