// The CSV readers on arbitrary bytes (states.csv, path.csv, the operator's path of the simulated world,
// the hand-eye's station poses): a file is read or refused with an InputError naming it; every number
// that comes out is finite.
#include <humanpt/calibration/path_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/report/recorder.hpp>
#include <humanpt/sim_world/operator_path.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace {
void must_be_finite(const humanpt::StateVector& s) {
  for (double v : s.as_array())
    if (!std::isfinite(v)) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/humanpt_fuzz_csv_" + std::to_string(::getpid()) + ".csv";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    for (const auto& r : humanpt::report::read_records(path)) {
      if (!std::isfinite(r.t_s)) std::abort();
      for (const auto* s : {&r.X_WG, &r.X_WP, &r.true_X_WG, &r.true_X_WP})
        if (*s) must_be_finite(**s);
    }
  } catch (const humanpt::InputError&) {
  }
  try {
    for (const auto& s : humanpt::calibration::read_path_csv(path)) must_be_finite(s.X_WP);
  } catch (const humanpt::InputError&) {
  }
  try {
    humanpt::OperatorParams op;
    op.kind = humanpt::PathKind::Csv;
    op.csv_file = path;
    const humanpt::OperatorPath operator_path(op);
    for (double t_s : {0.0, 0.5, 1.0, 1e3}) {
      must_be_finite(humanpt::to_state(operator_path.wTg(t_s)));
      must_be_finite(humanpt::to_state(operator_path.wTp(t_s)));
    }
  } catch (const humanpt::InputError&) {
  }
  try {
    for (const auto& p : humanpt::handeye::read_pose_csv(path)) must_be_finite(humanpt::to_state(p.bTf));
  } catch (const humanpt::InputError&) {
  }
  return 0;
}
