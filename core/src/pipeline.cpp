#include <humanpt/pipeline.hpp>

#include <algorithm>
#include <filesystem>

namespace humanpt {

PluginChoice PluginChoice::parse(const ConfigNode& node) {
  const std::string s = node.as<std::string>();
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == s.size())
    node.fail("expected \"plugin:component\" (e.g. tob_detector:seed_cross), got \"" + s + "\"");
  return {s.substr(0, colon), s.substr(colon + 1)};
}

PluginsConfig PluginsConfig::from_config(const Config& config) {
  PluginsConfig p;
  const ConfigNode s = config.section("plugins");
  if (!s.defined()) return p;
  s.check_keys({"search_path", "image_source", "feature_detector", "pose_estimator", "robot"});
  for (const auto& d : s.get<std::vector<std::string>>("search_path", {}))
    p.search_path.push_back(config.resolve_path(d));
  auto choice = [&](const char* key, std::optional<PluginChoice>& out) {
    if (!s.has(key)) return;
    out = PluginChoice::parse(s.child(key));
    // A plugin given as a file ("../x/humanpt_y.so:comp") is relative to the config file, like every
    // path in it; made absolute so that dlopen never searches the system folders for a bare name.
    const std::string& plugin = out->plugin;
    if (plugin.find('/') != std::string::npos || std::filesystem::path(plugin).extension() == ".so")
      out->plugin = std::filesystem::absolute(config.resolve_path(plugin)).lexically_normal().string();
  };
  choice("image_source", p.image_source);
  choice("feature_detector", p.feature_detector);
  choice("pose_estimator", p.pose_estimator);
  choice("robot", p.robot);
  return p;
}

const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> k{"plugins", "psvs", "tob", "detector", "pose",
                                          "image_source", "render", "robot", "servo", "cell", "world", "run",
                                          "server", "remote", "calibration", "replay", "cell_calibration",
                                          // The SDs calibrate-psvs and calibrate-handeye write beside their
                                          // numbers: a whole psvs.yaml or hand_eye.yaml pasted in stays valid.
                                          "psvs_sd", "cell_sd"};
  return k;
}

void check_sections(const Config& config) { config.root().check_keys(known_sections()); }

PluginSet::PluginSet(const Config& config)
    : config_(config), plugins_(PluginsConfig::from_config(config)), loader_(plugins_.search_path) {
  check_sections(config_);
}

const PluginChoice& PluginSet::need(const std::optional<PluginChoice>& choice, const char* key) const {
  if (!choice)
    config_.section("plugins")
        .require_child(key, "\"plugin:component\" naming the component for this role");
  return *choice;
}

Owned<ImageSource> PluginSet::image_source() const { return image_source(config_); }

Owned<ImageSource> PluginSet::image_source(const Config& cfg) const {
  const auto& c = need(plugins_.image_source, "image_source");
  ComponentContext ctx{&cfg};
  return loader_.load(c.plugin)->create_image_source(c.component, ctx);
}

Owned<FeatureDetector> PluginSet::feature_detector() const {
  const auto& c = need(plugins_.feature_detector, "feature_detector");
  ComponentContext ctx{&config_};
  return loader_.load(c.plugin)->create_detector(c.component, ctx);
}

Owned<PoseEstimator> PluginSet::pose_estimator() const {
  const auto& c = need(plugins_.pose_estimator, "pose_estimator");
  ComponentContext ctx{&config_};
  return loader_.load(c.plugin)->create_pose_estimator(c.component, ctx);
}

Owned<RobotInterface> PluginSet::robot() const {
  const auto& c = need(plugins_.robot, "robot");
  ComponentContext ctx{&config_};
  return loader_.load(c.plugin)->create_robot(c.component, ctx);
}

}  // namespace humanpt
