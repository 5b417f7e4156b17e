#pragma once
// The hand-eye calibration's outputs: hand_eye.yaml (the run config's cell.fTc), eMc.yaml (ViSP), the
// report as text and JSON, and the station plot. Every file is written atomically
// (humanpt/atomic_file.hpp): @throws InputError naming the file when a write fails.
#include <humanpt/handeye/solver.hpp>

#include <string>
#include <vector>

namespace humanpt::handeye {

/// A station given on the command line that never reached the solver, and why (image unreadable, board not
/// found, pose file refused).
struct RefusedInput {
  std::string name;
  std::string reason;
};

/// `cell: {fTc: [x_mm, y_mm, z_mm, yaw_deg, pitch_deg, roll_deg]}` with a comment giving the SDs.
std::string hand_eye_yaml(const HandEyeResult& r);
/// The report: the result with SDs, every closed form beside it, the stations, stability, warnings.
std::string report_text(const HandEyeResult& r, const std::vector<RefusedInput>& refused, const std::string& header);
/// The same as JSON.
std::string report_json(const HandEyeResult& r, const std::vector<RefusedInput>& refused);
/// Per station: residual RMS, the target's position offset (mm) and angle (deg) in the base, leave-one-out
/// change of fTc, as panels of one PNG.
void plot_stations(const std::string& path, const HandEyeResult& r);

}  // namespace humanpt::handeye
