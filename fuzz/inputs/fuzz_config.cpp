// The strict YAML config loader on arbitrary text, through every section reader of core and the
// plugins (run, cell, servo, tob, psvs, detector, pose, replay, calibration, cell_calibration with its
// stations, board and reference, render, world, robot: sim, ALTER, remote; server): any input is either
// accepted or refused with a ConfigError; nothing else may escape (a yaml-cpp exception, a crash, a
// sanitizer report).
#include "alter_robot.hpp"    // plugins/puma_alter/src: AlterParams (the plugin's own reader)
#include "remote_robot.hpp"   // plugins/remote_robot/src: RemoteParams
#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/cell_calibration/board_target.hpp>
#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/cell_calibration/cell_files.hpp>
#include <humanpt/config.hpp>
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/remote/robot_server.hpp>
#include <humanpt/servo.hpp>
#include <humanpt/session/params.hpp>
#include <humanpt/session/replay_params.hpp>
#include <humanpt/sim_robot/sim_robot.hpp>
#include <humanpt/sim_world/operator_path.hpp>
#include <humanpt/tob_layout.hpp>

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const humanpt::Config c = humanpt::Config::from_string(text, "fuzz.yaml");
    auto each = [](auto&& read) {
      try {
        read();
      } catch (const humanpt::ConfigError&) {
      } catch (const humanpt::InputError&) {  // a file the config names (psvs.from, a reference folder)
      }
    };
    each([&] { humanpt::check_sections(c); });
    each([&] { humanpt::PluginsConfig::from_config(c); });
    each([&] { humanpt::RunParams::from_config(c); });
    each([&] { humanpt::CellParams::from_config(c); });
    each([&] { humanpt::ServoParams::from_config(c); });
    each([&] { humanpt::TobLayout::from_config(c.section("tob")); });
    each([&] { humanpt::PsvsParams::from_config(c.section("psvs")); });
    each([&] { humanpt::DetectorParams::from_config(c); });
    each([&] { humanpt::PoseParams::from_config(c); });
    each([&] { humanpt::ReplayParams::from_config(c); });
    each([&] { humanpt::calibration::TipCalibrationParams::from_config(c); });
    each([&] { humanpt::cellcal::CellCalibrationConfig::from_config(c); });
    each([&] { humanpt::cellcal::truth_config(c); });
    each([&] { humanpt::cellcal::board_psvs_sd(c); });
    each([&] { humanpt::cellcal::BoardTarget::from_config(c); });
    each([&] { humanpt::cellcal::reference_from_config(c); });
    each([&] { humanpt::RenderOptions::from_config(c.section("render")); });
    each([&] { humanpt::OperatorParams::from_config(c); });
    each([&] { humanpt::SimRobotParams::from_config(c); });
    each([&] { humanpt::alter::AlterParams::from_config(c); });
    each([&] { humanpt::remote::RemoteParams::from_config(c); });
    each([&] { humanpt::remote::ServerParams::from_config(c); });
  } catch (const humanpt::ConfigError&) {
  }
  return 0;
}
