#pragma once
// The simulated cell of the tests: configs/sim_static.yaml's TOB, arm and PSVS, with the plugins found in
// the build tree (loaded at run time, as the host does).
#include <humanpt/config.hpp>
#include <humanpt/session/params.hpp>
#include <humanpt/session/session.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace humanpt::test {

inline std::string read_source_file(const std::string& rel) {
  std::ifstream in(std::string(HUMANPT_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// configs/sim_static.yaml with the plugins' search path set to the build tree, plus `extra` YAML
/// (top-level sections appended; a section already in the file must not be repeated).
inline Config sim_config(const std::string& extra = "") {
  std::string text = read_source_file("configs/sim_static.yaml");
  const std::string key = "plugins:\n";
  text.replace(text.find(key), key.size(), key + "  search_path: [" + std::string(HUMANPT_PLUGIN_DIR) + "]\n");
  return Config::from_string(text + "\n" + extra, "sim_static.yaml");
}

/// The TOB of sim_static.yaml in W.
inline Pose sim_tob(const Config& c) { return from_state(c.section("world").require<StateVector>("state")); }

}  // namespace humanpt::test

#include <humanpt/cell_calibration/campaign.hpp>
#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/tob_layout.hpp>

namespace humanpt::test {

/// A simulated cell that differs from its nominal config: baseline, scale, image centres, the TOB's
/// layout and the camera mount, as an as-built cell would.
inline const char* kTruthSection = R"(
cell_calibration:
  truth:
    psvs: {b: 100.3, au: 1403.5, av: 1398.0, u0R: 634.9, v0R: 510.3, u0L: 647.2, v0L: 512.6}
    tob: {sources: {A: [10.06, 0.04, 0.0], B: [-0.05, 30.03, 0.0], C: [20.04, 29.95, 0.0]}}
    fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]
)";

/// The truth of kTruthSection, for the assertions.
struct CellTruth {
  PsvsParams psvs;
  TobLayout layout;
  Pose fTc;
};
inline CellTruth truth_of(const Config& c) {
  const Config t = cellcal::truth_config(c);
  return {PsvsParams::from_config(t.section("psvs")), TobLayout::from_config(t.section("tob")),
          *cellcal::CellCalibrationConfig::from_config(c).truth_fTc};
}

/// Acquires `count` generated stations of the config's cell (its truth if any).
inline cellcal::AcquisitionResult acquire_stations(const Config& c, int count, std::optional<Pose> scene_fTc = {}) {
  const auto cc = cellcal::CellCalibrationConfig::from_config(c);
  SessionParts parts = cellcal::make_parts(c);
  cellcal::StationSpec spec = cc.stations;
  spec.count = count;
  const Pose fTc = CellParams::from_config(c).fTc;
  const auto set = cellcal::generate_stations(spec, cellcal::nominal_target(c, cc, parts), fTc,
                                              *parts.robot->arm_kinematics(), ArmKinematics::JointVector::Zero(6));
  std::vector<Pose> goals;
  for (const auto& s : set.stations) goals.push_back(s.wTf);
  cellcal::AcquisitionOptions o = cc.acquisition;
  o.handle_signals = false;
  o.scene_fTc = scene_fTc ? scene_fTc : cc.truth_fTc;
  return cellcal::acquire(parts, goals, fTc, o);
}

}  // namespace humanpt::test
