#include <humanpt/cell_calibration/campaign.hpp>

namespace humanpt::cellcal {

Campaign campaign_from(const AcquisitionResult& a) {
  Campaign c;
  for (const StationCapture& s : a.captures) {
    if (!s.complete()) {
      c.skipped.push_back("station " + std::to_string(s.index) + ": " +
                          (s.problem.empty() ? std::string("incomplete") : s.problem));
      continue;
    }
    for (const Detection& d : s.detections) c.observations.push_back({s.index, s.wTf, d.pairs});
    c.station_wTf.push_back(s.wTf);
    c.station_cTg.push_back(s.poses.front().cTg);
    c.station_index.push_back(s.index);
  }
  return c;
}

}  // namespace humanpt::cellcal
