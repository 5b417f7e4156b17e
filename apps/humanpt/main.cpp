// humanpt: teaching robot paths by showing them. The host loads the plugins named in a config file.
#include "commands.hpp"

#include <humanpt/errors.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"HumanPT: robot paths taught by demonstration with a pseudo stereovision system"};
  app.require_subcommand(1);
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const humanpt::ConfigError& e) {
    std::cerr << "humanpt: config error: " << e.what() << "\n";
    return 2;
  } catch (const humanpt::PluginError& e) {
    std::cerr << "humanpt: " << e.what() << "\n";
    return 2;
  } catch (const humanpt::InputError& e) {
    std::cerr << "humanpt: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "humanpt: error: " << e.what() << "\n";
    return 3;
  }
  return exit_code;
}
