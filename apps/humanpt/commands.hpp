#pragma once
#include <CLI/CLI.hpp>

namespace humanpt::cli {
/// Registers `humanpt detect`; the callback sets `exit_code`.
void add_detect_command(CLI::App& app, int& exit_code);
/// Registers `humanpt run`.
void add_run_command(CLI::App& app, int& exit_code);
/// Registers `humanpt robot-server` (serves a robot plugin over ZeroMQ).
void add_robot_server_command(CLI::App& app, int& exit_code);
/// Registers `humanpt keygen` (CURVE key pair files).
void add_keygen_command(CLI::App& app, int& exit_code);
/// Registers `humanpt path` (clean-up, lines/arcs segmentation, VAL II and URScript export).
void add_path_command(CLI::App& app, int& exit_code);
/// Registers `humanpt calibrate-tip` (pivot calibration of the TOB tip in simulation).
void add_calibrate_command(CLI::App& app, int& exit_code);
/// Registers `humanpt replay` (the tool tip follows a path CSV).
void add_replay_command(CLI::App& app, int& exit_code);
/// Registers `humanpt calibrate-camera` (Zhang calibration from board images).
void add_calibrate_camera_command(CLI::App& app, int& exit_code);
/// Registers `humanpt calibrate-psvs` and `humanpt check-mirrors` (the two virtual cameras, the mirror check).
void add_calibrate_psvs_command(CLI::App& app, int& exit_code);
void add_check_mirrors_command(CLI::App& app, int& exit_code);
/// Registers `humanpt calibrate-handeye` (the camera on the flange from board images and robot poses).
void add_calibrate_handeye_command(CLI::App& app, int& exit_code);
/// Registers `humanpt calibrate-cell` and `humanpt check-cell` (the cell from the TOB and the robot alone).
void add_calibrate_cell_command(CLI::App& app, int& exit_code);
void add_check_cell_command(CLI::App& app, int& exit_code);
/// Registers `humanpt gui` (runs the sibling program humanpt-gui, the operator's window).
void add_gui_command(CLI::App& app, int& exit_code);
}  // namespace humanpt::cli
