#pragma once
// The plugin ABI. A plugin is a shared library exporting exactly one C symbol, HUMANPT_PLUGIN_ENTRY,
// that returns a static descriptor. The host checks api_version, descriptor_size and component_size
// before touching anything else, and refuses a mismatch naming the file and the reason.
#include <humanpt/interfaces.hpp>

#include <cstddef>
#include <cstdint>

namespace humanpt {

class Config;

/// Bumped whenever an interface, the descriptor or Config changes in a way old plugins cannot follow.
constexpr std::uint32_t kPluginApiVersion = 5;  // 2: RobotState, SimulatedScene; 3: ArmKinematics; 4: DetectorTuning; 5: RobotLink

enum class Role : std::uint32_t { ImageSource = 1, FeatureDetector = 2, PoseEstimator = 3, Robot = 4 };
const char* to_string(Role role);

/// What a factory gets: the whole config (each component reads its own sections, strictly).
struct ComponentContext {
  const Config* config = nullptr;
};

// Factories return a new object owned by the host, or throw (ConfigError, InputError, ...).
using ImageSourceFactory = ImageSource* (*)(const ComponentContext&);
using FeatureDetectorFactory = FeatureDetector* (*)(const ComponentContext&);
using PoseEstimatorFactory = PoseEstimator* (*)(const ComponentContext&);
using RobotFactory = RobotInterface* (*)(const ComponentContext&);

struct ComponentDescriptor {
  const char* name;  ///< unique within the plugin, e.g. "files"
  Role role;
  void* (*create)(const ComponentContext&);  ///< returns the role's interface pointer, cast to void*
};

struct PluginDescriptor {
  std::uint32_t api_version;     ///< kPluginApiVersion the plugin was built with
  std::uint32_t descriptor_size; ///< sizeof(PluginDescriptor)
  std::uint32_t component_size;  ///< sizeof(ComponentDescriptor)
  const char* name;
  std::uint32_t component_count;
  const ComponentDescriptor* components;
};

}  // namespace humanpt

#define HUMANPT_PLUGIN_ENTRY humanpt_plugin_descriptor
#define HUMANPT_PLUGIN_ENTRY_NAME "humanpt_plugin_descriptor"

/// Use once per plugin library: HUMANPT_EXPORT_PLUGIN("name", kComponents)
#define HUMANPT_EXPORT_PLUGIN(plugin_name, components_array)                                         \
  extern "C" __attribute__((visibility("default"))) const ::humanpt::PluginDescriptor*               \
  HUMANPT_PLUGIN_ENTRY() {                                                                           \
    static const ::humanpt::PluginDescriptor d{                                                      \
        ::humanpt::kPluginApiVersion, sizeof(::humanpt::PluginDescriptor),                           \
        sizeof(::humanpt::ComponentDescriptor), plugin_name,                                         \
        static_cast<std::uint32_t>(sizeof(components_array) / sizeof(components_array[0])),          \
        components_array};                                                                           \
    return &d;                                                                                       \
  }

namespace humanpt {
/// Adapts a typed constructor `T(const ComponentContext&)` into a descriptor factory.
template <class Interface, class Impl>
void* make_component(const ComponentContext& ctx) {
  return static_cast<Interface*>(new Impl(ctx));
}
}  // namespace humanpt
