#pragma once
#include <CLI/CLI.hpp>

namespace humanpt::cli {
/// Registers `humanpt detect`; the callback sets `exit_code`.
void add_detect_command(CLI::App& app, int& exit_code);
/// Registers `humanpt run`.
void add_run_command(CLI::App& app, int& exit_code);
}  // namespace humanpt::cli
