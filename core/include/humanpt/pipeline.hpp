#pragma once
// The host side of plugin selection: which plugin provides each role, from the config's `plugins` section.
#include <humanpt/config.hpp>
#include <humanpt/plugin_loader.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {

/// "plugin:component", e.g. "tob_detector:seed_cross".
struct PluginChoice {
  std::string plugin;
  std::string component;
  static PluginChoice parse(const ConfigNode& node);
};

/// The `plugins` section.
struct PluginsConfig {
  std::vector<std::string> search_path;  ///< resolved relative to the config file
  std::optional<PluginChoice> image_source, feature_detector, pose_estimator, robot;
  static PluginsConfig from_config(const Config& config);
};

/// Top-level sections a config may have; anything else is an error naming the key.
const std::vector<std::string>& known_sections();
/// @throws ConfigError on an unknown top-level section.
void check_sections(const Config& config);

/// The components a command needs, created from the config. Each role is created only on request, so
/// `detect` does not need a robot. @throws ConfigError / PluginError with the file and the reason.
class PluginSet {
 public:
  explicit PluginSet(const Config& config);
  const Config& config() const { return config_; }
  const PluginLoader& loader() const { return loader_; }

  Owned<ImageSource> image_source() const;
  Owned<ImageSource> image_source(const Config& override_config) const;  ///< same choice, other config
  Owned<FeatureDetector> feature_detector() const;
  Owned<PoseEstimator> pose_estimator() const;
  Owned<RobotInterface> robot() const;

 private:
  const PluginChoice& need(const std::optional<PluginChoice>& choice, const char* key) const;
  Config config_;
  PluginsConfig plugins_;
  PluginLoader loader_;
};

}  // namespace humanpt
