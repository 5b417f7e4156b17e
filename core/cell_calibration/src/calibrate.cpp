#include <humanpt/cell_calibration/calibrate.hpp>

#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/session/params.hpp>

namespace humanpt::cellcal {

namespace {

struct Prepared {
  SessionParts parts;
  CellCalibrationConfig cc;
  Pose fTc;
  StationSet stations;
  std::vector<Pose> goals;
};

Prepared prepare(const Config& config, int count) {
  if (config.section("cell_calibration").has("board"))
    config.section("cell_calibration").child("board").fail(
        "calibrate-cell and check-cell observe the TOB; a board is calibrate-handeye's live target (remove `board`, or run calibrate-handeye --config)");
  Prepared p{make_parts(config), CellCalibrationConfig::from_config(config), CellParams::from_config(config).fTc, {}, {}};
  StationSpec spec = p.cc.stations;
  spec.count = count;
  const ArmKinematics* arm = p.parts.robot->arm_kinematics();
  if (!arm)
    throw InputError(p.parts.robot_name + " offers no arm kinematics: the stations' reach cannot be checked before "
                                          "moving, so calibrate-cell and check-cell refuse to move it");
  // Seeded from zero joints: the robot is not started yet, so its joints are not read (its lifecycle);
  // acquire() checks every station's reach again from the joints it reports once started.
  p.stations = generate_stations(spec, nominal_target(config, p.cc, p.parts), p.fTc, *arm,
                                 ArmKinematics::JointVector::Zero(arm->joint_count()));
  for (const auto& s : p.stations.stations) p.goals.push_back(s.wTf);
  return p;
}

AcquisitionOptions acquisition_options(const Prepared& p, const RunOptions& o) {
  AcquisitionOptions a = p.cc.acquisition;
  a.handle_signals = o.handle_signals;
  a.scene_fTc = p.cc.truth_fTc;
  return a;
}

}  // namespace

CalibrationRun run_calibration(const Config& config, const RunOptions& o) {
  CalibrationRun run;
  Prepared p = prepare(config, o.stations.value_or(CellCalibrationConfig::from_config(config).stations.count));
  run.spec = p.cc.stations;
  run.spec.count = static_cast<int>(p.goals.size());
  run.stations = p.stations;
  const PsvsParams nominal_psvs = PsvsParams::from_config(config.section("psvs"));
  run.board_psvs_sd = board_psvs_sd(config);  // read before anything moves: a bad psvs_sd is refused here
  run.hand_eye_sd = hand_eye_sd(config);
  const TobLayout nominal_layout = TobLayout::from_config(config.section("tob"));
  run.nominal_layout = nominal_layout;
  if (SimulatedScene* scene = p.parts.source->simulated_scene()) {
    const Config t = truth_config(config);
    run.truth = SimTruth{PsvsParams::from_config(t.section("psvs")), TobLayout::from_config(t.section("tob")),
                         p.cc.truth_fTc.value_or(p.fTc), scene->initial_tob()};
  }
  run.acquisition = acquire(p.parts, p.goals, p.fTc, acquisition_options(p, o), o.on_station);
  run.campaign = campaign_from(run.acquisition);
  if (!run.acquisition.completed()) {
    run.refusal = "the acquisition ended early: " + run.acquisition.end_detail;
    run.exit_code = run.acquisition.exit_code() ? run.acquisition.exit_code() : 3;
    return run;
  }
  run.refusal = check_spread(run.campaign.station_wTf, &run.spread);
  if (!run.refusal.empty()) {
    run.refusal = std::to_string(run.campaign.station_wTf.size()) + " complete station(s) of " +
                  std::to_string(run.acquisition.captures.size()) + ": " + run.refusal;
    run.exit_code = 3;
    return run;
  }
  run.nominal.psvs = nominal_psvs;
  run.nominal.fTc = p.fTc;
  const Pose wTg0 = nominal_target(config, p.cc, p.parts);
  const auto lg = nominal_layout.sources_in_g();
  for (int i = 0; i < 3; ++i) run.nominal.wP_mm[i] = wTg0 * lg[i];
  try {
    run.start = initial_estimate(run.campaign.observations, run.campaign.station_wTf, run.campaign.station_cTg, nominal_psvs);
    BundleOptions bo;
    bo.huber_px = p.cc.huber_px;
    run.fit = adjust_cell(run.campaign.observations, run.start, bo);
  } catch (const std::invalid_argument& e) {
    run.refusal = e.what();
    run.exit_code = 3;
    return run;
  }
  run.fitted = run.fit.converged;
  if (!run.fitted) {
    run.refusal = "the bundle adjustment did not converge: " + run.fit.message;
    run.exit_code = 3;
  } else if (!run.fit.sd) {
    run.refusal = run.fit.message;
    run.exit_code = 3;
  }
  return run;
}

CheckRun run_check(const Config& config, const CellReference& ref, const CheckThresholds& t, const RunOptions& o) {
  CheckRun run;
  Prepared p = prepare(config, o.stations.value_or(CellCalibrationConfig::from_config(config).check_stations));
  run.stations = p.stations;
  run.acquisition = acquire(p.parts, p.goals, p.fTc, acquisition_options(p, o), o.on_station);
  run.campaign = campaign_from(run.acquisition);
  if (!run.acquisition.completed()) {
    run.refusal = "the acquisition ended early: " + run.acquisition.end_detail;
    run.exit_code = run.acquisition.exit_code() ? run.acquisition.exit_code() : 3;
    return run;
  }
  try {
    run.check = check_cell(run.campaign.observations, ref.cell, ref.sigma_px, t, ref.tob_known);
  } catch (const std::invalid_argument& e) {
    run.refusal = e.what();
    run.exit_code = 3;
    return run;
  }
  run.exit_code = run.check->drifted ? 1 : 0;
  return run;
}

}  // namespace humanpt::cellcal
