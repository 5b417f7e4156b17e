#include "session_loop.hpp"

#include <humanpt/report/csv_sidecar.hpp>

#include <humanpt/robot_link.hpp>
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/path_follower.hpp>

#include <cstdio>
#include <filesystem>

namespace humanpt {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

Session::Loop::Loop(Session& session, Mode m) : s(session), mode(m), wall0(Clock::now()), cpu0(std::clock()) {}

void Session::Loop::end(EndReason r, std::string detail) {
  if (ended) return;
  ended = true;
  sum.end = r;
  sum.end_detail = std::move(detail);
}

void Session::Loop::open_record(const std::string& dir, const std::string& name, bool tip, const std::string& metadata,
                                const report::ColumnPrefixes& prefixes) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder (" + ec.message() + ")");
  sum.csv_path = (std::filesystem::path(dir) / name).string();
  recorder = std::make_unique<report::StateRecorder>(sum.csv_path, tip, metadata, prefixes);
}

bool Session::Loop::start(RobotState& state) {
  guard.emplace(*s.parts_.robot);  // armed before start(): a start that half-succeeded is stopped too
  RobotStatus st = RobotStatus::Fault;
  const std::string who = s.parts_.robot_name;
  if (!call(who + " start()", sum.time_robot_s, [&] { st = s.parts_.robot->start(); })) return false;
  if (st == RobotStatus::Fault) {
    std::string why;
    call(who + " last_error()", sum.time_robot_s, [&] { why = s.parts_.robot->last_error(); });
    end(EndReason::StartFailed, who + ": cannot start: " + why);
    return false;
  }
  call(who + " period_s()", sum.time_robot_s, [&] { period_s = s.parts_.robot->period_s(); });
  if (!ended && !(period_s > 0 && std::isfinite(period_s)))
    end(EndReason::StartFailed, who + ": period_s() is " + format_number(period_s) + " (expected > 0 s)");
  return !ended && read(state);
}

bool Session::Loop::read(RobotState& state) {
  RobotStatus st = RobotStatus::Fault;
  const std::string who = s.parts_.robot_name;
  if (!call(who + " read()", sum.time_robot_s, [&] { st = s.parts_.robot->read(state); })) return false;
  std::string why;
  if (st != RobotStatus::Ok) call(who + " last_error()", sum.time_robot_s, [&] { why = s.parts_.robot->last_error(); });
  if (st == RobotStatus::Fault) {
    end(EndReason::RobotFault, who + " read(): fault: " + why);
    return false;
  }
  if (st == RobotStatus::Warning) {
    ++sum.robot_warnings;
    sum.last_robot_warning = why;
  }
  if (!is_finite_rigid(state.wTf)) {
    end(EndReason::InvalidOutput, who + " read(): a non-finite or non-rigid flange pose ^W T_F");
    return false;
  }
  if (prev_wTf && period_s > 0) {  // measured flange speed over the last period
    const Pose d = prev_wTf->inverse() * state.wTf;
    flange_linear_mm_s = d.translation().norm() / period_s;
    flange_angular_deg_s = rad2deg(Eigen::AngleAxisd(d.linear()).angle()) / period_s;
    sum.max_flange_linear_mm_s = std::max(sum.max_flange_linear_mm_s, flange_linear_mm_s);
    sum.max_flange_angular_deg_s = std::max(sum.max_flange_angular_deg_s, flange_angular_deg_s);
  } else {
    flange_linear_mm_s = flange_angular_deg_s = 0;
  }
  robot_flag_bits = state.flags;
  prev_wTf = state.wTf;
  return true;
}

const RobotLink* Session::Loop::window_link() {
  const RobotLink* link = nullptr;
  if (!ended && s.options_.view &&
      !call(s.parts_.robot_name + " link()", sum.time_robot_s, [&] { link = s.parts_.robot->link(); }))
    link = nullptr;
  return link;
}

bool Session::Loop::command(const FlangeTwist& fV, double max_linear_mm_s, double max_angular_rad_s) {
  // Last guard before the robot: the servo and the follower saturate, so this never fires unless one
  // of them is broken; then nothing is sent.
  if (!fV.v_mm_s.allFinite() || !fV.w_rad_s.allFinite()) {
    end(EndReason::InvalidOutput, "the control law produced a non-finite twist: not sent");
    return false;
  }
  if (s.stop_now()) {  // the stop button came while this cycle ran: its command is not sent
    end(EndReason::StopRequested, "stop requested by the operator");
    return false;
  }
  const double v = fV.v_mm_s.norm(), w = fV.w_rad_s.norm();
  cmd_linear_mm_s = v, cmd_angular_deg_s = rad2deg(w);
  sum.max_cmd_linear_mm_s = std::max(sum.max_cmd_linear_mm_s, v);
  sum.max_cmd_angular_deg_s = std::max(sum.max_cmd_angular_deg_s, rad2deg(w));
  if (v > max_linear_mm_s * (1 + 1e-9) || w > max_angular_rad_s * (1 + 1e-9)) ++sum.limit_violations;
  RobotStatus st = RobotStatus::Fault;
  const std::string who = s.parts_.robot_name;
  const bool called = call(who + " command()", sum.time_robot_s, [&] { st = s.parts_.robot->command(fV); });
  if (s.options_.live) s.options_.live->note_command_sent();  // sent, whatever the robot answered
  if (!called) return false;
  if (st == RobotStatus::Ok) return true;
  std::string why;
  call(who + " last_error()", sum.time_robot_s, [&] { why = s.parts_.robot->last_error(); });
  if (st == RobotStatus::Fault) {
    end(EndReason::RobotFault, who + " command(): fault: " + why);
    return false;
  }
  ++sum.robot_warnings;
  sum.last_robot_warning = why;
  return true;
}

bool Session::Loop::prologue(double t, std::uint64_t cycle) {
  if (const int sig = s.options_.handle_signals ? SignalScope::received() : 0) {
    sum.signal_number = sig;
    end(EndReason::Signal, "interrupted by " + SignalScope::name(sig));
  } else if (s.stop_now()) {
    end(EndReason::StopRequested, "stop requested by the operator");
  } else if (t > s.run_.max_duration_s) {
    end(EndReason::MaxDuration, "run.max_duration_s = " + format_number(s.run_.max_duration_s) + " s reached");
  } else if (mode == Mode::Teach && s.run_.samples > 0 && sum.samples >= static_cast<std::uint64_t>(s.run_.samples)) {
    end(EndReason::SampleLimit, std::to_string(s.run_.samples) + " state vectors recorded (run.samples)");
  }
  (void)cycle;
  return !ended;
}

void Session::Loop::robot_flags(std::uint32_t f, std::string& text) {
  if (f & kNearJointLimit) text += "|joint_limit", ++sum.joint_limit_cycles;
  if (f & kNearSingularity) text += "|singular", ++sum.singular_cycles;
  if (f & kSpeedClamped) ++sum.speed_clamped_cycles;
}

bool Session::Loop::record(const report::RecordRow& row) {
  try {
    recorder->append(row);
  } catch (const std::exception& e) {
    end(EndReason::RecordingFailed, e.what());
    return false;
  }
  rows.push_back(row);
  ++sum.samples;
  return true;
}

bool Session::Loop::hook(const CycleView& view) {
  if (!s.options_.on_cycle) return true;
  bool go_on = true;
  try {
    go_on = s.options_.on_cycle(view);
  } catch (const std::exception& e) {
    end(EndReason::PluginException, std::string("the session's client threw: ") + e.what());
    return false;
  }
  if (!go_on) end(EndReason::ClientStopped, "the client ended the run");
  return go_on;
}

void Session::Loop::progress(double t, std::uint64_t cycle, double err_mm, double err_deg, double duration_s,
                             double tip_mm) {
  if (!s.options_.on_progress || s.options_.progress_every <= 0 ||
      cycle % static_cast<std::uint64_t>(s.options_.progress_every) != 0)
    return;
  SessionProgress p;
  p.t_s = t;
  p.cycle = cycle;
  p.samples = sum.samples;
  p.lost_cycles = s.supervisor_->counts().lost_cycles;
  p.servo_error_mm = err_mm;
  p.servo_error_deg = err_deg;
  p.duration_s = duration_s;
  p.tip_error_mm = tip_mm;
  s.options_.on_progress(p);
}

void Session::Loop::prepare_follow(const PathFollower& follower, const FollowOptions& fo, RobotState& state) {
  RobotInterface& robot = *s.parts_.robot;
  const std::string who = s.parts_.robot_name;
  if (fo.dry_run) {
    const ArmKinematics* arm = nullptr;
    if (!call(who + " arm_kinematics()", sum.time_robot_s, [&] { arm = robot.arm_kinematics(); })) return;
    if (!arm) {
      end(EndReason::Refused, who + " offers no arm kinematics, so the path's reachability cannot be checked "
                                    "before moving (replay.dry_run: false skips the check)");
      return;
    }
    ArmKinematics::JointVector seed = ArmKinematics::JointVector::Zero(arm->joint_count());
    if (state.q_rad.size() == static_cast<std::size_t>(arm->joint_count()))
      seed = Eigen::Map<const Eigen::VectorXd>(state.q_rad.data(), arm->joint_count());
    std::optional<calibration::ReachFailure> bad;
    if (!call(who + " kinematics (dry run)", sum.time_robot_s,
              [&] { bad = calibration::dry_run(follower.path(), follower.fTt(), *arm, seed, fo.reach); }))
      return;
    if (bad) {
      end(EndReason::Refused, "the path is not reachable: " + calibration::describe(*bad));
      return;
    }
  }
  const Pose wTf0 = follower.flange_start();
  if (SimulatedRobot* sim = robot.simulated_robot()) {
    bool placed = false;
    if (!call(who + " place_flange()", sum.time_robot_s, [&] { placed = sim->place_flange(wTf0); })) return;
    if (!placed) {
      end(EndReason::Refused, "the path's start is not reachable by the arm");
      return;
    }
    prev_wTf.reset();  // a placement is no motion: the speeds are measured from here
    read(state);
  } else if ((state.wTf.translation() - wTf0.translation()).norm() > fo.start_tolerance_mm ||
             rotation_angle_deg(state.wTf.linear(), wTf0.linear()) > fo.start_tolerance_deg) {
    end(EndReason::Refused, "the robot is not at the path's start (more than " + format_number(fo.start_tolerance_mm) +
                                " mm / " + format_number(fo.start_tolerance_deg) + " deg away): move it there first");
  }
}

void Session::Loop::stop_robot() {
  if (guard) {
    sum.stop_error = guard->stop();
    sum.robot_stopped = guard->stopped();
  }
  if (recorder) {
    try {
      recorder->close();
    } catch (const std::exception& e) {
      sum.write_errors.push_back(e.what());
      if (!is_fault(sum.end)) sum.end = EndReason::RecordingFailed, sum.end_detail = e.what();
    }
    // Refused or never started: nothing was recorded, so no record file is left behind.
    if (rows.empty() && (sum.end == EndReason::Refused || sum.end == EndReason::StartFailed)) {
      std::error_code ec;
      std::filesystem::remove(sum.csv_path, ec);
      std::filesystem::remove(report::sidecar_path(sum.csv_path), ec);  // and what its columns meant
      sum.csv_path.clear();
    }
  }
}

}  // namespace humanpt
