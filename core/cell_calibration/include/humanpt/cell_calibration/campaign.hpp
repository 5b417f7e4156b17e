#pragma once
// From an acquisition to the bundle adjustment's input: the complete captures' labelled blob pairs (one
// observation per frame, with the flange pose of its station) and one TOB pose per station for the
// closed-form start; incomplete stations are listed with the reason and left out.
#include <humanpt/cell_calibration/acquisition.hpp>
#include <humanpt/cell_calibration/bundle.hpp>

#include <string>
#include <vector>

namespace humanpt::cellcal {

struct Campaign {
  std::vector<StationObservation> observations;  ///< every frame of every complete station
  std::vector<Pose> station_wTf;                 ///< per complete station
  std::vector<Pose> station_cTg;                 ///< per complete station: the pose estimator's, first frame
  std::vector<int> station_index;                ///< in the station list
  std::vector<std::string> skipped;              ///< "station 4: 2 of 3 sources (...)"
};

Campaign campaign_from(const AcquisitionResult& acquisition);

}  // namespace humanpt::cellcal
