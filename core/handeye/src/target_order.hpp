#pragma once
// A planar target's detection order is defined only up to the turns about its centre that map its points
// onto themselves: a chessboard's half turn (a detector cannot tell the board from itself turned and reports
// either order), and the quarter turns of a square pattern. A station whose order is turned against the
// others puts its target 180 (or 90) deg from where the robot's motion says, and every closed form and the
// refinement fit that. The order is put back with a test that does not need fTc: the flange's rotation
// angle between two stations equals the camera's (A X = X B: A and B are similar), which a turned station
// breaks by up to the turn.
#include <humanpt/handeye/solver.hpp>

#include <string>
#include <vector>

namespace humanpt::handeye::detail {

struct TurnedStation {
  std::size_t index;  ///< into the stations
  int turn_deg;       ///< 90, 180 or 270: the turn its points were found in, now undone
};

/// The planar target's symmetric turns (of the first station's target points; every station must have the
/// same points) and, for each station whose cTo (the target's pose from its observations, `cTo`, valid where
/// `usable`) fits the robot's motion much better turned, its target points relabelled in place so that the
/// station's order is the others'. Returns the stations changed; none when the target has no symmetric turn,
/// the stations differ in their points, or no assignment is clearly better than the orders as found.
std::vector<TurnedStation> align_target_orders(std::vector<Station>& stations, const std::vector<Pose>& cTo,
                                               const std::vector<bool>& usable);

}  // namespace humanpt::handeye::detail
