// psvs_render: renders complex images of random TOB scenes and writes their ground truth, so that
// `humanpt detect` can be scored on images it has never seen; with --board, calibration boards through the
// PSVS's virtual cameras one light path at a time (board_views.hpp), for calibrate-camera / calibrate-psvs.
#include "board_options.hpp"
#include "board_views.hpp"

#include <humanpt/atomic_file.hpp>
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>
#include <humanpt/psvs/scenes.hpp>
#include <humanpt/report/png_file.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string_view>
#include <vector>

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
  auto* conditions_opt = app.add_option("--conditions", conditions, "comma-separated conditions, or all");
  // Board mode (board_views.hpp): the board as calibrate-camera takes it.
  humanpt::cli::BoardWords board{"", "9", "6", "25", ""};  // no --board: the TOB scenes
  std::string views = "pairs", distance_mm = "600", blur_px = "0.8", noise_sigma = "2";
  humanpt::cli::add_board_options(app, board, "board mode: chessboard | circles | squares, rendered through the virtual cameras");
  app.add_option("--views", views, "board: pairs (right_NNN.png and left_NNN.png at one pose), right or left");
  app.add_option("--distance-mm", distance_mm, "board: the board's depth, +-15 %, mm");
  app.add_option("--blur-px", blur_px, "board: Gaussian blur sigma, px");
  app.add_option("--noise-sigma", noise_sigma, "board: image noise, grey levels");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; every usage error is 2 (docs/cli.md), not CLI11's codes
  }
  humanpt::render_tool::BoardRun board_run;
  if (!board.kind.empty()) {
    try {
      if (conditions_opt->count() > 0) throw std::invalid_argument("--conditions: not with --board (the TOB scenes' option)");
      const auto spec = humanpt::cli::board_spec(board, "");  // named below
      board_run.pattern.kind = spec.kind == humanpt::calib::BoardKind::chessboard ? humanpt::BoardPattern::Kind::chessboard
                               : spec.kind == humanpt::calib::BoardKind::circles  ? humanpt::BoardPattern::Kind::circles
                                                                                  : humanpt::BoardPattern::Kind::squares;
      board_run.pattern.cols = spec.cols, board_run.pattern.rows = spec.rows;
      board_run.pattern.square_mm = spec.square_mm, board_run.pattern.pitch_mm = spec.pitch_mm;
      board_run.views = humanpt::render_tool::board_views_from_string(views);
      board_run.count = count, board_run.seed = seed;
      board_run.distance_mm = humanpt::parse_number(distance_mm, humanpt::NumberRange::closed(50, 1e5), "--distance-mm");
      board_run.blur_px = humanpt::parse_number(blur_px, humanpt::NumberRange::closed(0, 20), "--blur-px");
      board_run.noise_sigma = humanpt::parse_number(noise_sigma, humanpt::NumberRange::closed(0, 100), "--noise-sigma");
    } catch (const std::exception& e) {
      std::cerr << "psvs_render: " << e.what() << "\n";
      return 2;
    }
  }
  bool writing = false;  // a failure from here on is a write (exit 3: a full disk), not a bad argument (2)
  try {
    const auto config = humanpt::Config::load(config_file);
    const humanpt::PsvsModel model(humanpt::PsvsParams::from_config(config.section("psvs")));
    if (!board.kind.empty()) {
      std::filesystem::create_directories(out_dir);
      writing = true;
      humanpt::render_tool::render_board_views(model, board_run, out_dir);
      std::cout << "wrote " << out_dir << "/boards_truth.json and " << board_run.count << " "
                << (board_run.views == humanpt::render_tool::BoardViews::pairs ? "pairs of images" : "images") << "\n";
      return 0;
    }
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
    writing = true;
    std::ostringstream truth;  // written whole at the end (humanpt/atomic_file.hpp)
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
        humanpt::report::write_png_atomic(path, image);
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
    humanpt::write_file_atomic(out_dir + "/truth.jsonl", truth.str());
  } catch (const std::invalid_argument& e) {  // a value that cannot be rendered (a board too large, ...)
    std::cerr << "psvs_render: " << e.what() << "\n";
    return 2;
  } catch (const humanpt::ConfigError& e) {
    std::cerr << "psvs_render: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "psvs_render: " << e.what() << "\n";
    return writing ? 3 : 2;
  }
  return 0;
}
