#include <humanpt/cell_calibration/cell_config.hpp>

#include <humanpt/pipeline.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace humanpt::cellcal {

CellCalibrationConfig CellCalibrationConfig::from_config(const Config& config) {
  CellCalibrationConfig c;
  const ConfigNode s = config.section("cell_calibration");
  if (!s.defined()) return c;
  s.check_keys({"stations", "check_stations", "target", "huber_px", "truth", "board", "max_linear_mm_s", "max_angular_deg_s",
                "gain_per_s", "arrive_mm", "arrive_deg", "settle_s", "max_move_s", "frames"});
  c.stations = StationSpec::from_config(s.child("stations"));
  c.check_stations = s.get<int>("check_stations", c.check_stations);
  if (c.check_stations < 3 || c.check_stations > 100) s.child("check_stations").fail("expected an integer in [3, 100]");
  if (s.has("target")) c.target = from_state(s.require<StateVector>("target"));
  c.acquisition = AcquisitionOptions::from_config(s);
  if (s.has("huber_px") && !(s.child("huber_px").yaml().IsScalar() && s.child("huber_px").yaml().Scalar() == "auto"))
    c.huber_px = s.get_number("huber_px", c.huber_px, NumberRange::non_negative(100));
  const ConfigNode t = s.child("truth");
  if (t.defined()) {
    t.check_keys({"psvs", "tob", "fTc"});
    if (t.has("fTc")) c.truth_fTc = from_state(t.require<StateVector>("fTc"));
    c.has_truth_sections = t.has("psvs") || t.has("tob");
    for (const char* k : {"psvs", "tob"})
      if (t.has(k) && !t.child(k).yaml().IsMap()) t.child(k).fail("expected a map of keys replacing those of the section");
    // Checked here, where the line numbers are the file's (the merged config is re-emitted text).
    if (t.has("psvs"))
      t.child("psvs").check_keys({"image_width", "image_height", "au", "av", "u0R", "v0R", "u0L", "v0L", "b",
                                  "mirror_thickness", "refraction_index", "omega1_deg", "au_left", "av_left",
                                  "distortion", "u0", "v0"});
    if (t.has("tob")) t.child("tob").check_keys({"sources", "source_diameter", "tip"});
  }
  return c;
}

std::optional<BoardPsvsSd> board_psvs_sd(const Config& config) {
  const std::optional<Config> file = load_section_from(config.section("psvs"));
  if (!file) return std::nullopt;
  const Config& c = *file;
  const ConfigNode s = c.section("psvs_sd");
  if (!s.defined()) return std::nullopt;
  s.check_keys({"au", "av", "au_left", "av_left", "u0R", "v0R", "u0L", "v0L", "b", "left_rotation_deg"});
  const NumberRange sd = NumberRange::positive(1e6);
  BoardPsvsSd b;
  b.file = c.file();
  b.au = s.require_number("au", sd), b.av = s.require_number("av", sd);
  b.u0R = s.require_number("u0R", sd), b.v0R = s.require_number("v0R", sd);
  b.u0L = s.require_number("u0L", sd), b.v0L = s.require_number("v0L", sd);
  b.b_mm = s.require_number("b", sd);
  return b;
}

std::optional<HandEyeSd> hand_eye_sd(const Config& config) {
  const std::optional<Config> file = load_section_from(config.section("cell"));
  if (!file) return std::nullopt;
  const Config& c = *file;
  const ConfigNode s = c.section("cell_sd");
  if (!s.defined()) return std::nullopt;
  s.check_keys({"fTc_flange"});
  const ConfigNode v = s.require_child("fTc_flange", "6 SDs: along F's x y z (mm), about them (deg)");
  const auto sd = s.require<std::vector<double>>("fTc_flange");
  if (sd.size() != 6) v.fail("expected 6 SDs (x y z mm, about x y z deg), got " + std::to_string(sd.size()));
  for (double x : sd)
    if (!(std::isfinite(x) && x > 0)) v.fail("expected positive numbers");
  HandEyeSd h;
  h.file = c.file();
  h.t_mm = Vec3(sd[0], sd[1], sd[2]), h.r_deg = Vec3(sd[3], sd[4], sd[5]);
  return h;
}

Config truth_config(const Config& config) {
  const ConfigNode t = config.section("cell_calibration").child("truth");
  if (!t.defined() || !(t.has("psvs") || t.has("tob"))) return config;
  YAML::Node root = YAML::Clone(config.root().yaml());
  if (t.has("psvs")) {
    // The as-built rig differs from the calibrated one by the truth's keys: take the file's numbers first.
    if (const std::optional<Config> c = load_section_from(config.section("psvs"))) root["psvs"] = YAML::Clone(c->section("psvs").yaml());
  }
  for (const char* sec : {"psvs", "tob"}) {
    if (!t.has(sec)) continue;
    YAML::Node target = root[sec];
    if (target["from"]) t.child(sec).fail("a section given by `from` cannot be replaced key by key");
    // The child named, not a temporary: yaml() is a reference into it, and a range-for over a temporary's
    // member reads freed stack (ASan: stack-use-after-scope).
    const ConfigNode replacement = t.child(sec);
    for (const auto& kv : replacement.yaml()) target[kv.first.as<std::string>()] = kv.second;
  }
  root["cell_calibration"].remove("truth");
  YAML::Emitter out;
  out << root;
  // Same name as the original, so that relative paths resolve the same way.
  return Config::from_string(out.c_str(), config.file());
}

SessionParts make_parts(const Config& config) {
  SessionParts parts = SessionParts::teach(config);
  const ConfigNode t = config.section("cell_calibration").child("truth");
  if (t.defined() && (t.has("psvs") || t.has("tob"))) {
    const PluginSet plugins(config);
    parts.source = plugins.image_source(truth_config(config));
  }
  return parts;
}

Pose nominal_target(const Config& config, const CellCalibrationConfig& cc, SessionParts& parts) {
  if (cc.target) return *cc.target;
  if (SimulatedScene* scene = parts.source ? parts.source->simulated_scene() : nullptr) return scene->initial_tob();
  config.section("cell_calibration").require_child("target", "the TOB's rough pose in W [x, y, z, yaw, pitch, roll] (mm, deg)");
  return Pose::Identity();
}

}  // namespace humanpt::cellcal
