// humanpt: teaching robot paths by showing them. The host loads the plugins named in a config file.
#include "commands.hpp"

#include <humanpt/errors.hpp>
#include <humanpt/log.hpp>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

// Edit distance (insertions, deletions, substitutions, adjacent swaps), for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// A first word that is no subcommand: name it, suggest the nearest, list them all. False if it is one.
bool refuse_unknown_command(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  if (std::find(names.begin(), names.end(), word) != names.end()) return false;
  std::string best;
  std::size_t best_d = 4;  // farther than 3 edits is no suggestion
  for (const auto& n : names)
    if (const std::size_t d = edit_distance(word, n); d < best_d) best_d = d, best = n;
  std::string msg = "humanpt: unknown command '" + word + "'";
  if (!best.empty()) msg += " (did you mean '" + best + "'?)";
  msg += "\ncommands:";
  for (const auto& n : names) msg += " " + n;
  humanpt::logging::error(msg + "\n(humanpt --help for what each does)");
  return true;
}

// Each --word on the command line that the command (or humanpt itself) does not have: the nearest option
// it does have, if one is within 3 edits. Printed before the usage error itself.
void suggest_options(const CLI::App& app, int argc, char** argv) {
  const CLI::App* cmd = nullptr;
  for (int i = 1; i < argc && !cmd; ++i)
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == argv[i]) cmd = sub;
  std::vector<std::string> known;
  for (const CLI::App* a : {&app, cmd})
    if (a)
      for (const CLI::Option* o : a->get_options())
        for (const auto& n : o->get_lnames()) known.push_back("--" + n);
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    if (word.rfind("--", 0) != 0 || word.size() < 3) continue;
    word = word.substr(0, word.find('='));
    if (std::find(known.begin(), known.end(), word) != known.end()) continue;
    std::string best;
    std::size_t best_d = 4;
    for (const auto& k : known)
      if (const std::size_t d = edit_distance(word, k); d < best_d) best_d = d, best = k;
    humanpt::logging::error("humanpt: unknown option " + word + (best.empty() ? "" : " (did you mean " + best + "?)"));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HumanPT: robot paths taught by demonstration with a pseudo stereovision system"};
  app.require_subcommand(1);
  // Every option of every subcommand (they inherit these) shows its default in --help.
  app.option_defaults()->always_capture_default();
  // --log-level and --log-file apply as soon as they are parsed, before any command runs; they may
  // come before or after the command's name.
  app.fallthrough();
  app.add_option("--log-level", "diagnostics shown on stderr: trace, debug, info, warn, error, off")
      ->default_str("info")
      ->each([](const std::string& level) { humanpt::logging::set_level(level); });
  app.add_option("--log-file", "also append the diagnostics to FILE, with UTC timestamps and levels")
      ->each([](const std::string& file) { humanpt::logging::add_file(file); });
  app.set_version_flag("--version", std::string("humanpt ") + HUMANPT_VERSION + " (git " + HUMANPT_GIT_REVISION + ")");
  int exit_code = 0;
  humanpt::cli::add_detect_command(app, exit_code);
  humanpt::cli::add_run_command(app, exit_code);
  humanpt::cli::add_robot_server_command(app, exit_code);
  humanpt::cli::add_keygen_command(app, exit_code);
  humanpt::cli::add_path_command(app, exit_code);
  humanpt::cli::add_calibrate_command(app, exit_code);
  humanpt::cli::add_replay_command(app, exit_code);
  humanpt::cli::add_calibrate_camera_command(app, exit_code);
  humanpt::cli::add_calibrate_psvs_command(app, exit_code);
  humanpt::cli::add_check_mirrors_command(app, exit_code);
  humanpt::cli::add_calibrate_handeye_command(app, exit_code);
  humanpt::cli::add_calibrate_cell_command(app, exit_code);
  humanpt::cli::add_check_cell_command(app, exit_code);
  humanpt::cli::add_gui_command(app, exit_code);
  if (argc > 1 && argv[1][0] != '-' && refuse_unknown_command(app, argv[1])) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with 0; every usage error is exit 2 (CLI11's own codes are not used).
    if (e.get_exit_code() != 0) suggest_options(app, argc, argv);
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const humanpt::ConfigError& e) {
    humanpt::logging::error(std::string("humanpt: config error: ") + e.what());
    return 2;
  } catch (const humanpt::PluginError& e) {
    humanpt::logging::error(std::string("humanpt: ") + e.what());
    return 2;
  } catch (const humanpt::InputError& e) {
    // The commands that take extras say "unknown argument" themselves.
    if (std::strstr(e.what(), "unknown argument")) suggest_options(app, argc, argv);
    humanpt::logging::error(std::string("humanpt: ") + e.what());
    return 2;
  } catch (const std::exception& e) {
    humanpt::logging::error(std::string("humanpt: error: ") + e.what());
    return 3;
  }
  return exit_code;
}
