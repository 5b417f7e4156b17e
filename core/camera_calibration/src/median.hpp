#pragma once
// The median of a list (the upper one of an even count), shared by the library's sources; 0 for none.
#include <algorithm>
#include <vector>

namespace humanpt::calib {

inline double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace humanpt::calib
