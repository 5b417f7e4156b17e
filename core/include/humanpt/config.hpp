#pragma once
// Strict, typed YAML config. Every read names the file and the key path on error; every section lists
// the keys it accepts so that a misspelt key is an error, not a silently ignored default.
#include <humanpt/errors.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/numbers.hpp>

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace humanpt {

/// A node of a config file, with the file name and the key path it was reached by.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool has(const std::string& key) const;

  /// Child map or value; absent children come back undefined (check with defined()).
  ConfigNode child(const std::string& key) const;
  /// Child that must exist. @throws ConfigError "file: path.key: missing required key (expected ...)"
  ConfigNode require_child(const std::string& key, std::string_view expected) const;

  /// @throws ConfigError when this node is not a map or has a key outside `allowed` (named in the message).
  void check_keys(std::initializer_list<std::string_view> allowed) const;
  void check_keys(const std::vector<std::string>& allowed) const;

  /// Typed reads. `get` returns `fallback` when the key is absent; both throw ConfigError on a wrong type.
  template <class T> T get(const std::string& key, const T& fallback) const;
  template <class T> T require(const std::string& key) const;
  /// This node's own value.
  template <class T> T as() const;

  /// Numbers with their allowed range (every double read is finite; these also check the range).
  /// @throws ConfigError "file:line: path: expected <range.describe()>, got <value>".
  double as_number(const NumberRange& range) const;
  double get_number(const std::string& key, double fallback, const NumberRange& range) const;
  double require_number(const std::string& key, const NumberRange& range) const;

  /// Error with this node's location: "file:line: path: what".
  [[noreturn]] void fail(const std::string& what) const;
  const YAML::Node& yaml() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// A loaded config file.
class Config {
 public:
  /// @throws ConfigError when the file cannot be read or is not valid YAML (with the line).
  static Config load(const std::string& file);
  static Config from_string(const std::string& yaml_text, const std::string& name = "<string>");

  ConfigNode root() const { return ConfigNode(root_, file_, ""); }
  ConfigNode section(const std::string& key) const { return root().child(key); }
  const std::string& file() const { return file_; }
  /// Directory of the config file, for resolving relative paths in it ("" for an in-memory config).
  std::string directory() const;
  /// Resolves a path written in the config relative to the config file's directory.
  std::string resolve_path(const std::string& path) const;

 private:
  YAML::Node root_;
  std::string file_;
};

/// A section given by reference, `section: {from: FILE}` (FILE relative to the folder of the config that holds
/// the section): FILE loaded, so that the calibration that wrote it stays the one source of the numbers; nullopt
/// when the section holds its keys itself. `from` stands alone, and FILE's same-named section must hold the
/// numbers (no `from` of its own). @throws ConfigError naming the key or FILE.
std::optional<Config> load_section_from(const ConfigNode& section);

// Supported T: bool, int, double, std::string, std::vector<double>, std::vector<std::string>, Vec2, Vec3,
// StateVector.
template <> bool ConfigNode::as<bool>() const;
template <> int ConfigNode::as<int>() const;
template <> double ConfigNode::as<double>() const;
template <> std::string ConfigNode::as<std::string>() const;
template <> std::vector<double> ConfigNode::as<std::vector<double>>() const;
template <> std::vector<std::string> ConfigNode::as<std::vector<std::string>>() const;
template <> Vec2 ConfigNode::as<Vec2>() const;
template <> Vec3 ConfigNode::as<Vec3>() const;
/// A state vector [x, y, z, yaw, pitch, roll] in mm and degrees.
template <> StateVector ConfigNode::as<StateVector>() const;

template <class T>
T ConfigNode::get(const std::string& key, const T& fallback) const {
  ConfigNode c = child(key);
  return c.defined() ? c.as<T>() : fallback;
}

template <class T>
T ConfigNode::require(const std::string& key) const {
  return require_child(key, "a value").as<T>();
}

}  // namespace humanpt
