// The strict YAML config loader on arbitrary text, through every section reader of core and the
// vision plugins: any input is either accepted or refused with a ConfigError; nothing else may
// escape (a yaml-cpp exception, a crash, a sanitizer report).
#include <humanpt/config.hpp>
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/servo.hpp>
#include <humanpt/session/params.hpp>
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
  } catch (const humanpt::ConfigError&) {
  }
  return 0;
}
