#include <humanpt/config.hpp>

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace humanpt {
namespace {

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "\"" + n.Scalar() + "\"";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  return "a map";
}

// yaml-cpp 0.7 keeps one value of a key given twice in a map, silently. This pass over the parser's
// events finds the second one: each open map remembers its scalar keys and where each was first given.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  explicit DuplicateKeyFinder(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { value(); }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { value(); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& text) override {
    if (!stack_.empty() && stack_.back().is_map && stack_.back().expect_key) {
      Open& m = stack_.back();
      const auto [it, fresh] = m.keys.emplace(text, mark.line + 1);
      if (!fresh)
        throw ConfigError(file_ + ":" + std::to_string(mark.line + 1) + ": " + join_path(m.path, text) +
                          ": key given twice in one map (first at line " + std::to_string(it->second) +
                          "); remove one");
      m.expect_key = false;
      m.last_key = text;
      return;
    }
    value();
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    bool is_map = false;
    bool expect_key = true;
    std::string path, last_key;
    std::map<std::string, int> keys;  // key -> line first given
  };
  // A value (or a non-scalar key, which the config never uses) completes a key: value pair.
  void value() {
    if (!stack_.empty() && stack_.back().is_map) stack_.back().expect_key = !stack_.back().expect_key;
  }
  void open(bool is_map) {
    std::string path;
    if (!stack_.empty()) {
      const Open& parent = stack_.back();
      path = parent.is_map ? join_path(parent.path, parent.last_key) : parent.path + "[]";
    }
    stack_.push_back({is_map, true, path, "", {}});
  }
  void close() {
    stack_.pop_back();
    value();  // the closed node was a value (or a key) of its parent
  }
  std::string file_;
  std::vector<Open> stack_;
};

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

void ConfigNode::fail(const std::string& what) const {
  std::ostringstream os;
  os << file_;
  if (node_.IsDefined() && node_.Mark().line >= 0) os << ":" << node_.Mark().line + 1;
  os << ": " << (path_.empty() ? "(top level)" : path_) << ": " << what;
  throw ConfigError(os.str());
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

ConfigNode ConfigNode::child(const std::string& key) const {
  if (!defined()) return ConfigNode(YAML::Node(YAML::NodeType::Undefined), file_, join_path(path_, key));
  if (!node_.IsMap()) fail("expected a map of keys, got " + describe(node_));
  const YAML::Node c = node_[key];
  return ConfigNode(c ? c : YAML::Node(YAML::NodeType::Undefined), file_, join_path(path_, key));
}

ConfigNode ConfigNode::require_child(const std::string& key, std::string_view expected) const {
  ConfigNode c = child(key);
  if (!c.defined()) {
    ConfigNode located = *this;
    located.path_ = join_path(path_, key);
    located.fail("missing required key (expected " + std::string(expected) + ")");
  }
  return c;
}

void ConfigNode::check_keys(const std::vector<std::string>& allowed) const {
  if (!defined()) return;
  if (!node_.IsMap()) fail("expected a map of keys, got " + describe(node_));
  for (const auto& kv : node_) {
    // A key written as a list or a map ("[a, b]: 1", "? {x: 1}") is valid YAML but names nothing here
    // (found by fuzz_config: as<std::string>() threw YAML's own exception past every catch).
    if (!kv.first.IsScalar())
      ConfigNode(kv.first, file_, path_).fail("expected a key name, got " + describe(kv.first) + " as a key");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ConfigNode at(kv.first, file_, join_path(path_, key));
      at.fail("unknown key (expected one of: " + list + ")");
    }
  }
}

void ConfigNode::check_keys(std::initializer_list<std::string_view> allowed) const {
  check_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

template <>
bool ConfigNode::as<bool>() const {
  bool v{};
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v))
    fail("expected true or false, got " + describe(node_));
  return v;
}

template <>
int ConfigNode::as<int>() const {
  int v{};
  if (!node_.IsScalar() || !YAML::convert<int>::decode(node_, v))
    fail("expected an integer, got " + describe(node_));
  return v;
}

template <>
double ConfigNode::as<double>() const {
  double v{};
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v) || !std::isfinite(v))
    fail("expected a number, got " + describe(node_));
  return v;
}

double ConfigNode::as_number(const NumberRange& range) const {
  const double v = as<double>();
  const std::string problem = number_problem(v, range);
  if (!problem.empty()) fail(problem);
  return v;
}

double ConfigNode::get_number(const std::string& key, double fallback, const NumberRange& range) const {
  const ConfigNode c = child(key);
  return c.defined() ? c.as_number(range) : fallback;
}

double ConfigNode::require_number(const std::string& key, const NumberRange& range) const {
  return require_child(key, range.describe()).as_number(range);
}

template <>
std::string ConfigNode::as<std::string>() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe(node_));
  return node_.Scalar();
}

template <>
std::vector<double> ConfigNode::as<std::vector<double>>() const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + describe(node_));
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(ConfigNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]").as<double>());
  return out;
}

template <>
std::vector<std::string> ConfigNode::as<std::vector<std::string>>() const {
  if (node_.IsScalar()) return {node_.Scalar()};
  if (!node_.IsSequence()) fail("expected a list of strings, got " + describe(node_));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(ConfigNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]").as<std::string>());
  return out;
}

template <>
Vec2 ConfigNode::as<Vec2>() const {
  if (!node_.IsSequence() || node_.size() != 2) fail("expected [x, y], got " + describe(node_));
  const auto v = as<std::vector<double>>();
  return Vec2(v[0], v[1]);
}

template <>
Vec3 ConfigNode::as<Vec3>() const {
  if (!node_.IsSequence() || node_.size() != 3) fail("expected [x, y, z], got " + describe(node_));
  const auto v = as<std::vector<double>>();
  return Vec3(v[0], v[1], v[2]);
}

template <>
StateVector ConfigNode::as<StateVector>() const {
  if (!node_.IsSequence()) fail("expected [x, y, z, yaw, pitch, roll] (mm, deg), got " + describe(node_));
  const auto v = as<std::vector<double>>();
  if (v.size() != 6)
    fail("expected [x, y, z, yaw, pitch, roll] (mm, deg), got " + std::to_string(v.size()) + " values");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

Config Config::load(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open config file (" + std::strerror(errno) + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), file);
}

Config Config::from_string(const std::string& text, const std::string& name) {
  Config c;
  c.file_ = name;
  try {
    c.root_ = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    DuplicateKeyFinder finder(name);
    // One document only, as YAML::Load reads. Not a loop: on some malformed input (a ',' before the
    // first key) yaml-cpp 0.7 reports a new document on every call without consuming anything
    // (found by fuzz/inputs/fuzz_config: `humanpt run` hung on a 2-byte change of a shipped config).
    parser.HandleNextDocument(finder);
    if (parser.HandleNextDocument(finder))
      throw ConfigError(name + ": more than one YAML document (a second one after '---', or a stray ',' or "
                               "']' at the top level): a config is one map of sections");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) throw ConfigError(name + ": expected a map of sections at the top level");
  return c;
}

std::string Config::directory() const {
  if (file_.empty() || file_.front() == '<') return "";
  return std::filesystem::path(file_).parent_path().string();
}

std::optional<Config> load_section_from(const ConfigNode& s) {
  if (!s.defined() || !s.has("from")) return std::nullopt;
  s.check_keys({"from"});
  std::filesystem::path file = s.require<std::string>("from");
  if (file.is_relative()) file = std::filesystem::path(s.file()).parent_path() / file;
  Config c = Config::load(file.string());
  // The section's own name is the last part of its path ("psvs", "cell").
  const std::string& path = s.path();
  const std::string name = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  const ConfigNode inner = c.section(name);
  if (!inner.defined()) c.root().fail("no " + name + " section (expected the numbers a calibration wrote)");
  if (inner.has("from")) inner.child("from").fail("a " + name + ".from file must hold the numbers, not another from");
  return c;
}

std::string Config::resolve_path(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute() || directory().empty()) return path;
  return (std::filesystem::path(directory()) / p).lexically_normal().string();
}

}  // namespace humanpt
