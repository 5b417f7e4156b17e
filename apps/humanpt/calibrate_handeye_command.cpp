// humanpt calibrate-handeye: the camera on the flange (^F T_C) from board images and the robot's flange poses.
//   humanpt calibrate-handeye --camera CAM --board chessboard --cols 9 --rows 6 --square-mm 23.6
//                             --images IMAGES... --poses POSES... --out DIR
// POSES: ViSP pose files (pose_fPe_N.yaml, one per image, in the images' order) or one CSV naming each image.
//   humanpt calibrate-handeye --config F [--stations N] --out DIR
// Live: the arm (simulated, or the PUMA through ALTER) moves the PSVS through generated stations around the TOB
// (core/cell_calibration's generator and acquisition), the TOB's pose at each is the observation (3D-3D), and
// the same solver runs; with a `cell_calibration.board` section, a plain flange camera's frames of a fixed board
// (pixel stations, as offline).
// Exit 0 calibrated, 3 degenerate input (too few stations, parallel axes, ...), 2 bad arguments or files;
// live: the acquisition's codes (3 fault, 4 refused, 128 + signal).
#include "board_options.hpp"
#include "commands.hpp"
#include "number_option.hpp"

#include <humanpt/log.hpp>
#include <humanpt/atomic_file.hpp>
#include <humanpt/cell_calibration/board_run.hpp>
#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/cell_calibration/calibrate.hpp>
#include <humanpt/config.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/tob_layout.hpp>
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/board_views.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/handeye/report.hpp>
#include <humanpt/handeye/solver.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>

namespace humanpt::cli {
namespace {

struct HandEyeArgs {
  std::string camera, out_dir;
  BoardWords board;
  std::vector<std::string> images, poses;
  bool free_scale = false;
  double min_rotation_deg = 3.0;
  int shuffles = 5;
  double robot_sd_mm = 0, robot_sd_deg = 0;
  // The arm's pose errors: estimated (the default: every real arm has them; an exact one's fall to the floor),
  // given (--robot-sd-mm/--robot-sd-deg, estimated only with --estimate-sd), or none (--exact-poses).
  bool estimate_sd = false, exact_poses = false;
  std::string refine_intrinsics = "auto";  // auto | off | pinhole | all (intrinsics.hpp; auto: handeye::auto_intrinsics_mode)
  std::string config;  // live mode
  int stations = 0;    // live: 0 = the config's cell_calibration.stations.count
};

// The last number in a file's name ("image-12.png" -> 12), or -1.
long trailing_number(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  std::smatch m;
  if (!std::regex_search(stem, m, std::regex("([0-9]+)[^0-9]*$"))) return -1;
  return std::stol(m[1]);
}

struct Pairing {
  std::vector<std::string> images;
  std::vector<std::string> pose_names;            // file (or file:line) each pose came from
  std::vector<std::optional<Pose>> bTf;           // empty: the pose was refused
  std::vector<std::string> pose_problem;
};

Pairing pair_inputs(const HandEyeArgs& a) {
  Pairing p;
  if (a.poses.empty()) throw InputError("calibrate-handeye: --poses is required (ViSP pose_fPe_N.yaml files or one CSV)");
  const bool csv = a.poses.size() == 1 && std::filesystem::path(a.poses[0]).extension() == ".csv";
  if (csv) {
    const auto rows = handeye::read_pose_csv(a.poses[0]);  // a CSV that does not parse is refused whole: InputError
    if (a.images.empty()) {
      for (const auto& r : rows) {
        p.images.push_back(r.image_path), p.pose_names.push_back(a.poses[0] + ":" + std::to_string(r.line));
        p.bTf.push_back(r.bTf), p.pose_problem.push_back("");
      }
      return p;
    }
    for (const auto& img : a.images) {
      const std::string name = std::filesystem::path(img).filename().string();
      const handeye::CsvPose* hit = nullptr;
      for (const auto& r : rows)
        if (std::filesystem::path(r.image).filename().string() == name) hit = &r;
      if (!hit) throw InputError("calibrate-handeye: " + img + ": no row of " + a.poses[0] + " names this image");
      p.images.push_back(img), p.pose_names.push_back(a.poses[0] + ":" + std::to_string(hit->line));
      p.bTf.push_back(hit->bTf), p.pose_problem.push_back("");
    }
    return p;
  }
  if (a.images.size() != a.poses.size())
    throw InputError("calibrate-handeye: " + std::to_string(a.images.size()) + " images but " + std::to_string(a.poses.size()) +
                     " pose files: give one pose file per image, in the same order (or one CSV naming the images)");
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    const long ni = trailing_number(a.images[i]), np = trailing_number(a.poses[i]);
    if (ni >= 0 && np >= 0 && ni != np)
      throw InputError("calibrate-handeye: " + a.images[i] + " is paired with " + a.poses[i] +
                       " (their numbers differ): list the images and the pose files in the same order");
  }
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    p.images.push_back(a.images[i]), p.pose_names.push_back(a.poses[i]);
    try {
      p.bTf.push_back(handeye::read_visp_pose(a.poses[i]));
      p.pose_problem.push_back("");
    } catch (const InputError& e) {
      p.bTf.push_back(std::nullopt), p.pose_problem.push_back(e.what());
    }
  }
  return p;
}

void write_outputs(const std::string& out_dir, const handeye::HandEyeResult& r, const std::vector<handeye::RefusedInput>& refused,
                   const std::string& header);
std::string figures(const char* format, double x, double y);

int run_calibrate_handeye(const HandEyeArgs& a) {
  const calib::BoardSpec board = board_spec(a.board, "calibrate-handeye");
  if (a.camera.empty()) throw InputError("calibrate-handeye: --camera CAM is required (camera.yaml or camera.xml)");
  if (a.out_dir.empty()) throw InputError("calibrate-handeye: --out DIR is required");
  const calib::CameraModel camera = handeye::read_camera(a.camera);
  const handeye::IntrinsicsCovariance camera_cov = handeye::read_camera_covariance(a.camera);
  const bool auto_mode = a.refine_intrinsics == "auto";
  const handeye::IntrinsicsMode intrinsics_mode =
      auto_mode ? handeye::auto_intrinsics_mode(camera_cov) : handeye::parse_intrinsics_mode(a.refine_intrinsics);  // checked by the option
  if (auto_mode)
    std::printf("calibrate-handeye: --refine-intrinsics auto: %s (%s)\n", handeye::to_string(intrinsics_mode),
                intrinsics_mode == handeye::IntrinsicsMode::all
                    ? "the camera file gives the intrinsics' covariance: refined with ^F T_C, the file's values as the prior"
                    : "the camera file gives no full covariance of the intrinsics: held at its values");
  if (!camera_cov.known())
    logging::writef(logging::Level::Warn, "calibrate-handeye: %s gives no uncertainty of its intrinsics: %s", a.camera.c_str(),
                    intrinsics_mode == handeye::IntrinsicsMode::fixed
                        ? "fTc's SDs exclude it (optimistic for calibrated intrinsics; calibrate-camera's camera.yaml carries it)"
                        : "the intrinsics are refined from the stations alone, without a prior");
  const Pairing pairing = pair_inputs(a);

  std::vector<handeye::RefusedInput> refused;
  std::vector<std::string> to_detect;
  std::vector<int> index;
  for (std::size_t i = 0; i < pairing.images.size(); ++i) {
    if (!pairing.bTf[i]) {
      refused.push_back({pairing.images[i], "pose refused: " + pairing.pose_problem[i]});
      logging::writef(logging::Level::Warn, "calibrate-handeye: %s (station %s skipped)", pairing.pose_problem[i].c_str(), pairing.images[i].c_str());
      continue;
    }
    to_detect.push_back(pairing.images[i]), index.push_back(static_cast<int>(i));
  }
  // Through the camera's lens: the detectors' straight-edge fits are biased on curved edges (board_views.hpp).
  const std::vector<calib::ViewObservation> views = handeye::detect_in_images_through_lens(to_detect, board, camera);
  const bool every_size_wrong = !views.empty() && std::all_of(views.begin(), views.end(), [](const calib::ViewObservation& v) {
    return v.problem.rfind("size ", 0) == 0;
  });
  if (every_size_wrong)
    throw InputError("calibrate-handeye: every image is of another size than " + a.camera + "'s " + std::to_string(camera.width) + " x " +
                     std::to_string(camera.height) + " (" + views.front().name + ": " + views.front().problem + ")");
  std::vector<handeye::Station> stations;
  const std::vector<cv::Point3f> object = board.object_points();
  for (std::size_t k = 0; k < views.size(); ++k) {
    const auto& v = views[k];
    if (!v.problem.empty()) {
      refused.push_back({v.name, v.problem});
      logging::writef(logging::Level::Warn, "calibrate-handeye: %s: %s (station skipped)", v.name.c_str(), v.problem.c_str());
      continue;
    }
    handeye::Station s;
    s.name = v.name;
    s.bTf = *pairing.bTf[index[k]];
    for (std::size_t j = 0; j < v.image_px.size(); ++j) {
      s.target_mm.emplace_back(v.object_mm[j].x, v.object_mm[j].y, v.object_mm[j].z);
      s.image_px.emplace_back(v.image_px[j].x, v.image_px[j].y);
    }
    stations.push_back(std::move(s));
  }
  std::printf("calibrate-handeye: %zu stations with the board and a pose, %zu refused\n", stations.size(), refused.size());

  handeye::SolverOptions o;
  o.free_scale = a.free_scale, o.min_pair_rotation_deg = a.min_rotation_deg, o.shuffles = a.shuffles;
  o.stated_size_mm = board.square_mm;
  o.robot_sd_mm = a.robot_sd_mm, o.robot_sd_deg = a.robot_sd_deg, o.estimate_variances = a.estimate_sd;
  o.refine_intrinsics = intrinsics_mode, o.intrinsics_covariance = camera_cov;
  handeye::HandEyeResult r;
  std::string auto_note;
  try {
    r = handeye::calibrate_hand_eye(stations, &camera, o);
    if (auto_mode && intrinsics_mode != handeye::IntrinsicsMode::fixed) {
      // auto refines only what the stations agree on with the camera file: a change far outside the file's
      // own uncertainty is another error absorbed (on ViSP's Franka set, a board 11 % off its stated size moved
      // fx by 30 SD), so the intrinsics are then held at the file's values.
      const double chi2 = handeye::intrinsics_change_chi2(camera, r.intrinsics.used, camera_cov);
      if (chi2 > handeye::kIntrinsicsChangeChi2Limit) {
        o.refine_intrinsics = handeye::IntrinsicsMode::fixed;
        r = handeye::calibrate_hand_eye(stations, &camera, o);
        auto_note = figures("--refine-intrinsics auto: the refined intrinsics were %.0f (chi-square of 9) from the camera file's, "
                            "beyond its uncertainty (%.1f): held at the file's values instead\n", chi2,
                            handeye::kIntrinsicsChangeChi2Limit);
        r.warnings.push_back({auto_note.substr(0, auto_note.size() - 1),
                              "check the board's stated size and the arm's poses (the other warnings), or recalibrate the "
                              "camera; --refine-intrinsics all refines them anyway"});
        std::printf("calibrate-handeye: %s", auto_note.c_str());
      }
    }
  } catch (const handeye::DegenerateInput& e) {
    logging::writef(logging::Level::Error, "calibrate-handeye: refused: %s", e.what());
    return 3;
  }
  std::string header = "humanpt calibrate-handeye: camera " + a.camera + ", board " + calib::to_string(board.kind) + " " +
                       std::to_string(board.cols) + " x " + std::to_string(board.rows) + ", square " + a.board.square_mm + " mm\n";
  if (auto_mode)
    header += std::string("intrinsics: --refine-intrinsics auto chose ") + handeye::to_string(o.refine_intrinsics) +
              (o.refine_intrinsics == handeye::IntrinsicsMode::all ? " (the camera file carries their full covariance)\n"
               : auto_note.empty()                                 ? " (the camera file carries no full covariance of them)\n"
                                                                   : " (the stations disagree with the camera file's; see the warning)\n");
  write_outputs(a.out_dir, r, refused, header);
  return 0;
}

void write_outputs(const std::string& out_dir, const handeye::HandEyeResult& r, const std::vector<handeye::RefusedInput>& refused,
                   const std::string& header) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::string dir = out_dir + "/";
  auto wrote = [](const std::string& f) { std::printf("wrote %s\n", f.c_str()); };
  write_file_atomic(dir + "hand_eye.yaml", handeye::hand_eye_yaml(r)), wrote(dir + "hand_eye.yaml");
  write_file_atomic(dir + "eMc.yaml", handeye::visp_pose_yaml(r.fTc)), wrote(dir + "eMc.yaml");
  const std::string report = handeye::report_text(r, refused, header);
  write_file_atomic(dir + "report.txt", report), wrote(dir + "report.txt");
  write_file_atomic(dir + "report.json", handeye::report_json(r, refused)), wrote(dir + "report.json");
  handeye::plot_stations(dir + "stations.png", r), wrote(dir + "stations.png");
  std::fputs(report.c_str(), stdout);
}

std::string figures(const char* format, double x, double y) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, x, y);
  return buf;
}

// Live on a board (cell_calibration.board): the flange camera's frame at each station, the board found in it
// through the camera's lens (cell_calibration's board_run), the pixel stations to the same solver as offline.
int run_live_board(const HandEyeArgs& a, const Config& cfg) {
  cellcal::RunOptions ro;
  if (a.stations > 0) ro.stations = a.stations;
  ro.on_station = [](const cellcal::StationCapture& c) {
    std::printf("  station %2d: %s\n", c.index + 1, c.captured ? "frame captured" : c.problem.c_str());
    std::fflush(stdout);
  };
  // The board, its camera file and the plugins checked before the arm is said to move.
  const std::optional<cellcal::BoardTarget> target = cellcal::BoardTarget::from_config(cfg);
  SessionParts parts = cellcal::make_board_parts(cfg);
  cellcal::board_target_pose(cfg, parts);
  if (target && target->psvs)
    std::printf("calibrate-handeye: the board through the PSVS's right view: cover the left light path (a cap over its mirror) now\n");
  std::printf("calibrate-handeye: moving the arm through the stations around the board (the robot is stopped at the end or on any fault)\n");
  std::fflush(stdout);
  const cellcal::BoardRun run = cellcal::run_board_acquisition(cfg, std::move(parts), ro);
  if (run.exit_code != 0) {
    logging::writef(logging::Level::Error, "calibrate-handeye: %s", run.refusal.c_str());
    return run.exit_code;
  }
  for (const auto& r : run.observed.refused)
    logging::writef(logging::Level::Warn, "calibrate-handeye: %s: %s (station skipped)", r.name.c_str(), r.reason.c_str());
  std::printf("calibrate-handeye: %zu stations with the board, %zu refused\n", run.observed.stations.size(), run.observed.refused.size());
  const calib::BoardSpec& board = run.target.board;
  handeye::SolverOptions o;
  o.free_scale = a.free_scale, o.min_pair_rotation_deg = a.min_rotation_deg, o.shuffles = a.shuffles;
  o.stated_size_mm = board.square_mm;
  o.robot_sd_mm = a.robot_sd_mm, o.robot_sd_deg = a.robot_sd_deg, o.estimate_variances = a.estimate_sd;
  o.view_centre_mm = run.target.view_centre_mm;  // a PSVS view: solved for C, not for the view's own centre
  // The intrinsics held at their values, their uncertainty propagated into fTc's SDs where it is known: the
  // camera file's covariance, or for the PSVS's view psvs.yaml's psvs_sd (au av u0R v0R; the lens, removed
  // before the view's pinhole, is not in it).
  if (run.target.psvs) {
    if (const auto sd = cellcal::board_psvs_sd(cfg)) {
      o.intrinsics_covariance.cov(0, 0) = sd->au * sd->au, o.intrinsics_covariance.cov(1, 1) = sd->av * sd->av;
      o.intrinsics_covariance.cov(2, 2) = sd->u0R * sd->u0R, o.intrinsics_covariance.cov(3, 3) = sd->v0R * sd->v0R;
    }
  } else {
    o.intrinsics_covariance = handeye::read_camera_covariance(run.target.camera_file);
  }
  handeye::HandEyeResult r;
  try {
    r = handeye::calibrate_hand_eye(run.observed.stations, &run.target.camera, o);
  } catch (const handeye::DegenerateInput& e) {
    logging::writef(logging::Level::Error, "calibrate-handeye: refused: %s", e.what());
    return 3;
  }
  const auto& acq = run.acquisition;
  std::string header = "humanpt calibrate-handeye (live, board): config " + a.config + ", camera " + run.target.camera_file + ", board " +
                       calib::to_string(board.kind) + " " + std::to_string(board.cols) + " x " + std::to_string(board.rows) + ", square " +
                       figures("%g mm", board.square_mm, 0) + "\n" + std::to_string(acq.captures.size()) + " stations visited, " +
                       std::to_string(run.observed.stations.size()) + " with the board; the fastest flange motion measured " +
                       figures("%.1f mm/s, %.1f deg/s", acq.max_flange_linear_mm_s, acq.max_flange_angular_deg_s) + "; the robot " +
                       (acq.robot_stopped ? "stopped" : "NOT stopped: " + acq.stop_error) + "\n";
  if (run.observed.turned > 0)
    header += std::to_string(run.observed.turned) + " detection(s) came turned (the detectors' ambiguity) and were put back in the board's order\n";
  if (run.truth_fTc) {
    const auto [mm, deg] = handeye::pose_difference(r.fTc, *run.truth_fTc);
    header += figures("simulated cell: fTc is %.4f mm and %.5f deg from the truth (cell_calibration.truth.fTc)\n", mm, deg);
  }
  const auto files = cellcal::write_station_files(a.out_dir + "/stations", run.acquisition);
  std::printf("wrote %s/stations/: %zu frames and flange poses (station-K.png, pose_fPe_K.yaml%s)\n", a.out_dir.c_str(), files.size() / 2,
              run.target.psvs ? "; the offline mode has no PSVS view to re-run them with" : ": offline input");
  write_outputs(a.out_dir, r, run.observed.refused, header);
  return 0;
}

// Live: stations generated around the TOB, the arm moved through them (cell_calibration's acquisition, the
// robot stopped on every exit), the pose estimator's ^C T_G at each as a camera-frame target observation; or,
// with cell_calibration.board, the board seen by a plain flange camera (run_live_board).
int run_live(const HandEyeArgs& a) {
  if (!a.images.empty() || !a.poses.empty() || !a.camera.empty())
    throw InputError("calibrate-handeye: --config (live) takes no --images, --poses or --camera (those are the offline mode)");
  if (a.refine_intrinsics != "off" && a.refine_intrinsics != "auto")
    throw InputError("calibrate-handeye: --refine-intrinsics needs board images (the live mode's observations are the TOB's 3D points)");
  if (a.out_dir.empty()) throw InputError("calibrate-handeye: --out DIR is required");
  const Config cfg = Config::load(a.config);
  if (cfg.section("cell_calibration").has("board")) return run_live_board(a, cfg);
  const TobLayout layout = TobLayout::from_config(cfg.section("tob"));
  const auto src = layout.sources_in_g();
  const std::vector<Vec3> tob_g(src.begin(), src.end());
  cellcal::RunOptions ro;
  if (a.stations > 0) ro.stations = a.stations;
  ro.on_station = [](const cellcal::StationCapture& c) {
    std::printf("  station %2d: %s\n", c.index, c.complete() ? "three sources" : c.problem.c_str());
    std::fflush(stdout);
  };
  std::printf("calibrate-handeye: moving the arm through the stations (the robot is stopped at the end or on any fault)\n");
  std::fflush(stdout);
  const cellcal::CalibrationRun run = cellcal::run_calibration(cfg, ro);
  if (!run.acquisition.completed()) {
    logging::writef(logging::Level::Error, "calibrate-handeye: the acquisition ended early: %s", run.acquisition.end_detail.c_str());
    return run.acquisition.exit_code() ? run.acquisition.exit_code() : 3;
  }
  std::vector<handeye::RefusedInput> refused;
  for (const auto& s : run.campaign.skipped) refused.push_back({s, "incomplete"});
  std::vector<handeye::Station> stations;
  // Each source weighted as the PSVS measures it: its depth several times less precise than its lateral
  // position (the triangulation's covariance for equal pixel noise; only the shape counts, the scale is fitted).
  const PsvsModel psvs(PsvsParams::from_config(cfg.section("psvs")));
  for (std::size_t i = 0; i < run.campaign.station_wTf.size(); ++i) {
    handeye::Station s = handeye::station_from_target_pose("station-" + std::to_string(run.campaign.station_index[i] + 1),
                                                           run.campaign.station_wTf[i], run.campaign.station_cTg[i], tob_g);
    for (const Vec3& p : s.camera_mm) {
      const std::optional<Mat3> cov = psvs.triangulation_covariance(p, 1.0);
      if (!cov) {  // not in front of both virtual cameras: this station's points alike in every direction
        s.camera_sqrt_info.clear();
        break;
      }
      s.camera_sqrt_info.push_back(handeye::shape_sqrt_information(*cov));
    }
    stations.push_back(std::move(s));
  }
  handeye::SolverOptions o;
  o.min_pair_rotation_deg = a.min_rotation_deg, o.shuffles = a.shuffles;
  o.robot_sd_mm = a.robot_sd_mm, o.robot_sd_deg = a.robot_sd_deg, o.estimate_variances = a.estimate_sd;
  handeye::HandEyeResult r;
  try {
    r = handeye::calibrate_hand_eye(stations, nullptr, o);
  } catch (const handeye::DegenerateInput& e) {
    logging::writef(logging::Level::Error, "calibrate-handeye: refused: %s", e.what());
    return 3;
  }
  std::string header = "humanpt calibrate-handeye (live): config " + a.config + ", " + std::to_string(stations.size()) +
                       " stations, the TOB's pose from the PSVS at each (3D-3D: its three sources in the camera frame)\n";
  if (run.truth) {
    const auto [mm, deg] = handeye::pose_difference(r.fTc, run.truth->fTc);
    char buf[256];
    std::snprintf(buf, sizeof buf, "simulated cell: fTc is %.3f mm and %.4f deg from the truth (cell_calibration.truth.fTc)\n", mm, deg);
    header += buf;
  }
  if (run.fitted) {
    const auto [mm, deg] = handeye::pose_difference(r.fTc, run.fit.estimate.fTc);
    char buf[256];
    std::snprintf(buf, sizeof buf, "cross-check: the TOB-only bundle adjustment (calibrate-cell) puts fTc %.3f mm and %.4f deg from this\n", mm, deg);
    header += buf;
  }
  write_outputs(a.out_dir, r, refused, header);
  return 0;
}

}  // namespace

void add_calibrate_handeye_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<HandEyeArgs>();
  CLI::App* sub = app.add_subcommand("calibrate-handeye", "Hand-eye calibration (camera on the flange, fTc) from board images and robot poses");
  sub->add_option("--camera", args->camera, "the camera: camera.yaml (OpenCV) or camera.xml (ViSP)");
  add_board_options(*sub, args->board);
  sub->add_option("--images", args->images, "board images, one per station");
  sub->add_option("--poses", args->poses, "flange poses in the base: ViSP pose_fPe_N.yaml files (one per image) or one CSV");
  sub->add_option("--out", args->out_dir, "output folder: hand_eye.yaml, eMc.yaml, report.txt, report.json, stations.png");
  sub->add_flag("--free-scale", args->free_scale, "also estimate the board's scale (a print of unknown size)");
  sub->add_option("--min-rotation-deg", args->min_rotation_deg, "closed forms: leave out stations closer in rotation than this")
      ->check(NumberIn(NumberRange::closed(0, 90)));
  sub->add_option("--robot-sd-mm", args->robot_sd_mm, "the arm's pose accuracy, translation (with --robot-sd-deg: modelled per station)")
      ->check(NumberIn(NumberRange::non_negative(100)));
  sub->add_option("--robot-sd-deg", args->robot_sd_deg, "the arm's pose accuracy, rotation")->check(NumberIn(NumberRange::non_negative(10)));
  sub->add_flag("--estimate-sd", args->estimate_sd,
                "estimate the corners' and the arm's SDs from the residuals (variance components), also when --robot-sd-mm and "
                "--robot-sd-deg are given (they then only start it); the default without them");
  sub->add_flag("--exact-poses", args->exact_poses, "take the robot's flange poses as exact: no arm pose errors modelled")
      ->excludes("--estimate-sd")->excludes("--robot-sd-mm")->excludes("--robot-sd-deg");
  sub->add_option("--refine-intrinsics", args->refine_intrinsics,
                  "refine the camera's intrinsics with fTc, the camera file's values and covariance as the prior: auto (all when the"
                  " file gives their full covariance, as calibrate-camera's camera.yaml does, else off), off, pinhole (fx fy cx cy),"
                  " all (and the lens distortion)")
      ->check(CLI::IsMember({"auto", "off", "pinhole", "all"}));
  sub->add_option("--shuffles", args->shuffles, "shuffled-order stability runs")->check(CLI::Range(0, 100));
  sub->add_option("--config", args->config, "live: move the arm through generated stations around the TOB, or the board of cell_calibration.board (cell_calibration section)");
  sub->add_option("--stations", args->stations, "live: number of stations (default: cell_calibration.stations.count)")->check(CLI::Range(3, 200));
  sub->allow_extras();
  sub->callback([args, sub, &exit_code] {
    const auto extra = sub->remaining();
    if (!extra.empty()) throw InputError("calibrate-handeye: unknown argument '" + extra.front() + "'");
    // Default: the arm modelled with its SDs estimated, unless the user gave them or asked for exact poses.
    if (!args->exact_poses && sub->count("--robot-sd-mm") == 0 && sub->count("--robot-sd-deg") == 0) args->estimate_sd = true;
    exit_code = args->config.empty() ? run_calibrate_handeye(*args) : run_live(*args);
  });
}

}  // namespace humanpt::cli
