// The intrinsics' modes (intrinsics.hpp).
#include <humanpt/handeye/intrinsics.hpp>

#include <stdexcept>

namespace humanpt::handeye {

IntrinsicsMode parse_intrinsics_mode(const std::string& s) {
  if (s == "off") return IntrinsicsMode::fixed;
  if (s == "pinhole") return IntrinsicsMode::pinhole;
  if (s == "all") return IntrinsicsMode::all;
  throw std::invalid_argument("'" + s + "': expected off, pinhole (fx fy cx cy) or all (and the lens distortion)");
}

const char* to_string(IntrinsicsMode m) {
  switch (m) {
    case IntrinsicsMode::pinhole: return "pinhole";
    case IntrinsicsMode::all: return "all";
    case IntrinsicsMode::fixed: break;
  }
  return "off";
}

}  // namespace humanpt::handeye
