// humanpt gui: runs the operator's window, the sibling program humanpt-gui, with the same arguments.
// The window is its own executable so that the CLI never loads Qt: it starts on a server without a
// display or Qt libraries, and a GUI library cannot break `run`, `replay` or the robot server.
#include "commands.hpp"
#include <humanpt/log.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

namespace humanpt::cli {
namespace {

int exec_gui(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    logging::error("humanpt gui: cannot find this program's folder (/proc/self/exe: " + ec.message() + ")");
    return 2;
  }
  const std::string gui = (self.parent_path() / "humanpt-gui").string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(gui.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(gui.c_str(), argv.data());
  logging::error("humanpt gui: cannot run " + gui + ": " + std::strerror(errno) +
                 (errno == ENOENT ? " (built without Qt 6? apt-get install qt6-base-dev, then rebuild)" : ""));
  return 2;
}

}  // namespace

void add_gui_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "gui", "The operator's window (humanpt gui --config F [--out DIR --start --screenshot F.png --quit-after S])");
  cmd->prefix_command();  // every argument goes to humanpt-gui, which parses them
  cmd->fallthrough(false);  // (main() makes subcommands fall through to --log-level; not this one)
  cmd->set_help_flag();   // so does --help
  cmd->callback([cmd, &exit_code] { exit_code = exec_gui(cmd->remaining()); });
}

}  // namespace humanpt::cli
