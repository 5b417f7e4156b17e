#pragma once
// A straight tip path for replay tests: n + 1 samples from `from` to `to` (mm), the torch pointing down
// (x_T along -z_W: pitch 90 deg), keyed 0..n.
#include <humanpt/calibration/path_file.hpp>

#include <vector>

namespace humanpt::test {

inline std::vector<calibration::PathSample> line_path(const Vec3& from, const Vec3& to, int n) {
  std::vector<calibration::PathSample> out;
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = from + (to - from) * (double(i) / n);
    out.push_back({double(i), {p.x(), p.y(), p.z(), 0, 90, 0}});
  }
  return out;
}

}  // namespace humanpt::test
