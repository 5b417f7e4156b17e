#pragma once
// Finds plugin libraries by name on a search path, checks their descriptor, and creates components.
#include <humanpt/plugin_api.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace humanpt {

/// A component owned by the host; it keeps its library loaded for as long as it lives.
template <class T>
using Owned = std::unique_ptr<T, std::function<void(T*)>>;

/// One loaded plugin library.
class LoadedPlugin {
 public:
  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }
  struct Component { std::string name; Role role; };
  const std::vector<Component>& components() const { return components_; }

  /// @throws PluginError when the plugin has no component of that name and role (lists what it has).
  Owned<ImageSource> create_image_source(const std::string& component, const ComponentContext& ctx) const;
  Owned<FeatureDetector> create_detector(const std::string& component, const ComponentContext& ctx) const;
  Owned<PoseEstimator> create_pose_estimator(const std::string& component, const ComponentContext& ctx) const;
  Owned<RobotInterface> create_robot(const std::string& component, const ComponentContext& ctx) const;

 private:
  friend class PluginLoader;
  void* create(const std::string& component, Role role, const ComponentContext& ctx) const;
  std::shared_ptr<void> handle_;
  const PluginDescriptor* descriptor_ = nullptr;
  std::string path_, name_;
  std::vector<Component> components_;
};

class PluginLoader {
 public:
  /// Search order: `dirs` as given, then $HUMANPT_PLUGIN_PATH (colon separated), then the folders
  /// next to the running executable (<exe>/../plugins in the build tree, <exe>/../lib/humanpt/plugins
  /// when installed).
  explicit PluginLoader(std::vector<std::string> dirs = {});

  const std::vector<std::string>& search_path() const { return dirs_; }

  /// Loads `name` (a plugin name such as "tob_detector", or a path to a .so file).
  /// @throws PluginError naming the file and the reason: not found (with the folders searched), not a
  /// loadable library (dlerror), no entry point, API version or descriptor size mismatch, bad descriptor.
  std::shared_ptr<const LoadedPlugin> load(const std::string& name) const;

  /// File name a plugin is looked up as: humanpt_<name>.so
  static std::string file_name(const std::string& name);

 private:
  std::vector<std::string> dirs_;
};

}  // namespace humanpt
