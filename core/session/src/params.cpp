#include <humanpt/session/params.hpp>

#include <humanpt/config.hpp>

namespace humanpt {

RunParams RunParams::from_config(const Config& c) {
  RunParams p;
  const ConfigNode s = c.section("run");
  if (!s.defined()) return p;
  s.check_keys({"experiment", "record_every", "samples", "max_duration_s", "settle_s", "initial_offset", "out",
                "average", "max_source_errors", "max_call_s"});
  p.average = s.get<bool>("average", p.average);
  p.experiment = s.get<std::string>("experiment", p.experiment);
  if (p.experiment != "static" && p.experiment != "circle" && p.experiment != "trapezium" && p.experiment != "none")
    s.child("experiment").fail("expected static, circle, trapezium or none, got \"" + p.experiment + "\"");
  p.record_every = s.get<int>("record_every", p.record_every);
  if (p.record_every < 1) s.child("record_every").fail("expected >= 1 cycle");
  p.samples = s.get<int>("samples", p.samples);
  if (p.samples < 0) s.child("samples").fail("expected >= 0");
  p.max_duration_s = s.get<double>("max_duration_s", p.max_duration_s);
  if (!(p.max_duration_s > 0)) s.child("max_duration_s").fail("expected > 0 s");
  p.settle_s = s.get<double>("settle_s", p.settle_s);
  if (!(p.settle_s >= 0)) s.child("settle_s").fail("expected >= 0 s");
  p.initial_offset = s.get<StateVector>("initial_offset", p.initial_offset);
  p.max_source_errors = s.get<int>("max_source_errors", p.max_source_errors);
  if (p.max_source_errors < 1) s.child("max_source_errors").fail("expected >= 1 consecutive error");
  p.max_call_s = s.get<double>("max_call_s", p.max_call_s);
  if (!(p.max_call_s > 0)) s.child("max_call_s").fail("expected > 0 s");
  if (s.has("out")) p.out_dir = c.resolve_path(s.require<std::string>("out"));
  return p;
}

CellParams CellParams::from_config(const Config& c) {
  CellParams p;
  const ConfigNode s = c.section("cell");
  if (!s.defined()) return p;
  // cell.from: FILE, the cell section of calibrate-handeye's hand_eye.yaml or calibrate-cell's cell.yaml.
  if (const std::optional<Config> file = load_section_from(s)) return from_config(*file);
  s.check_keys({"fTc"});
  if (s.has("fTc")) p.fTc = from_state(s.require<StateVector>("fTc"));
  return p;
}

}  // namespace humanpt
