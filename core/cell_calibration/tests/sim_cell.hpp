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
