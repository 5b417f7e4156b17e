// psvs_render: renders complex images of random TOB scenes and writes their ground truth, so that
// `humanpt detect` can be scored on images it has never seen.
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"Render synthetic PSVS complex images with ground truth"};
  app.option_defaults()->always_capture_default();  // defaults in --help (docs/cli.md)
  std::string config_file, out_dir, conditions = "all";
  int count = 4;
  std::uint64_t seed = 1;
  app.add_option("--config", config_file, "config with psvs, tob and optional render sections")->required();
  app.add_option("--out", out_dir, "output folder (created)")->required();
  app.add_option("--count", count, "images per condition")->check(CLI::Range(1, 10000));
  app.add_option("--seed", seed, "scene seed; other seeds give other, unseen scenes");
  app.add_option("--conditions", conditions, "comma-separated conditions, or all");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; every usage error is 2 (docs/cli.md), not CLI11's codes
  }
  try {
    const auto config = humanpt::Config::load(config_file);
    const humanpt::PsvsModel model(humanpt::PsvsParams::from_config(config.section("psvs")));
    const auto layout = humanpt::TobLayout::from_config(config.section("tob"));
    const auto base = humanpt::RenderOptions::from_config(config.section("render"));
    std::vector<humanpt::SceneCondition> list;
    if (conditions == "all") {
      list = humanpt::all_conditions();
    } else {
      std::stringstream ss(conditions);
      std::string item;
      while (std::getline(ss, item, ',')) list.push_back(humanpt::condition_from_string(item));
    }
    std::filesystem::create_directories(out_dir);
    std::ofstream truth(out_dir + "/truth.jsonl");
    if (!truth) throw humanpt::InputError(out_dir + "/truth.jsonl: cannot write");
    cv::Mat image;
    int done = 0;
    const int total = count * static_cast<int>(list.size());
    for (auto cond : list)
      for (int i = 0; i < count; ++i) {
        const auto scene = humanpt::make_scene(cond, model, layout, base, seed, i);
        const humanpt::PsvsRenderer renderer(model, scene.render);
        renderer.render(scene.discs, image, 0);
        char name[128];
        std::snprintf(name, sizeof name, "%s_%03d.png", humanpt::to_string(cond), i);
        const std::string path = out_dir + "/" + name;
        if (!cv::imwrite(path, image)) throw humanpt::InputError(path + ": cannot write image");
        nlohmann::json j;
        j["image"] = path;
        j["condition"] = humanpt::to_string(cond);
        nlohmann::json pts = nlohmann::json::object();
        const char* labels[3] = {"A", "B", "C"};
        for (int k = 0; k < 3; ++k) {
          const auto& c = scene.discs[static_cast<std::size_t>(k)].centre_mm;
          if (scene.lit[static_cast<std::size_t>(k)]) pts[labels[k]] = {c.x(), c.y(), c.z()};
        }
        j["points_mm"] = pts;
        nlohmann::json m = nlohmann::json::array();
        for (int r = 0; r < 4; ++r) {
          nlohmann::json row = nlohmann::json::array();
          for (int c = 0; c < 4; ++c) row.push_back(scene.cTg.matrix()(r, c));
          m.push_back(row);
        }
        j["cTg"] = m;
        truth << j.dump() << "\n";
        if (++done % 10 == 0 || done == total) std::cerr << "\rrendered " << done << "/" << total << std::flush;
      }
    std::cerr << "\n";
  } catch (const std::exception& e) {
    std::cerr << "psvs_render: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
