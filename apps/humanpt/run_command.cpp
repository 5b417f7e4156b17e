// humanpt run: the closed loop. Each cycle: robot state -> camera view -> detect -> pose -> servo ->
// one command of the robot; every N cycles a state vector is recorded. At the end (or on Ctrl-C) the
// error table against the simulator's ground truth, next to the paper's, plus CSV, metrics and plots.
#include "commands.hpp"
#include "run_loop.hpp"

#include <humanpt/config.hpp>

#include <memory>

namespace humanpt::cli {

void add_run_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the servo loop and record the TOB path (simulator or robot)");
  cmd->add_option("--config", opts->config, "YAML config (plugins, psvs, tob, detector, servo, cell, world, run)")
      ->required();
  cmd->add_option("--out", opts->out_dir, "output folder (default: results/<experiment>)");
  cmd->add_flag("--quiet", opts->quiet, "no progress line");
  cmd->callback([opts, &exit_code] { exit_code = run_experiment(*opts); });
}

}  // namespace humanpt::cli
