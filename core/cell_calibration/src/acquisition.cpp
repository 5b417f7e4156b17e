// The acquisition loop. It mirrors the session's skeleton (core/session/src/session_loop.cpp): every
// plugin call guarded and timed, the robot's status checked, one command per period, the stop guard
// armed before start(). It is its own small loop because it moves between set poses instead of servoing.
#include <humanpt/cell_calibration/acquisition.hpp>

#include <humanpt/build_speed.hpp>
#include <humanpt/config.hpp>
#include <humanpt/session/safety.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace humanpt::cellcal {

AcquisitionOptions AcquisitionOptions::from_config(const ConfigNode& s) {
  AcquisitionOptions o;
  if (!s.defined()) return o;
  o.max_linear_mm_s = s.get_number("max_linear_mm_s", o.max_linear_mm_s, NumberRange::positive(100));
  o.max_angular_deg_s = s.get_number("max_angular_deg_s", o.max_angular_deg_s, NumberRange::positive(60));
  o.gain_per_s = s.get_number("gain_per_s", o.gain_per_s, NumberRange::positive(20));
  o.arrive_mm = s.get_number("arrive_mm", o.arrive_mm, NumberRange::positive(10));
  o.arrive_deg = s.get_number("arrive_deg", o.arrive_deg, NumberRange::positive(2));
  o.settle_s = s.get_number("settle_s", o.settle_s, NumberRange::non_negative(30));
  o.max_move_s = s.get_number("max_move_s", o.max_move_s, NumberRange::positive(600));
  o.frames = s.get<int>("frames", o.frames);
  if (o.frames < 1 || o.frames > 100) s.child("frames").fail("expected an integer in [1, 100]");
  return o;
}

bool StationCapture::complete() const {
  if (frames.empty() || detections.size() != frames.size() || poses.size() != frames.size()) return false;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (!detections[i].complete() || !poses[i].ok) return false;
  return true;
}

int AcquisitionResult::complete_count() const {
  int n = 0;
  for (const auto& c : captures) n += c.complete();
  return n;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

struct Loop {
  SessionParts& parts;
  const AcquisitionOptions& o;
  AcquisitionResult res;
  std::optional<RobotStopGuard> guard;
  bool ended = false;
  double period_s = 0;
  double t_s = 0;
  std::optional<Pose> prev_wTf;

  void end(EndReason r, std::string why) {
    if (ended) return;
    ended = true;
    res.end = r;
    res.end_detail = std::move(why);
  }

  template <class F>
  bool call(const std::string& what, F&& f) {
    const auto t0 = Clock::now();
    try {
      f();
    } catch (const std::exception& e) {
      end(EndReason::PluginException, what + " threw: " + e.what());
      return false;
    } catch (...) {
      end(EndReason::PluginException, what + " threw an unknown exception");
      return false;
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt > o.max_call_s * kBuildSlowdown) {
      end(EndReason::Stall, what + " took " + num(dt) + " s (max_call_s = " + num(o.max_call_s) + " s)");
      return false;
    }
    return true;
  }

  std::string robot_error() {
    std::string why;
    call(parts.robot_name + " last_error()", [&] { why = parts.robot->last_error(); });
    return why;
  }

  bool interrupted() {
    if (const int sig = o.handle_signals ? SignalScope::received() : 0) {
      res.signal_number = sig;
      end(EndReason::Signal, "interrupted by " + SignalScope::name(sig));
    } else if (o.stop_flag && o.stop_flag->load()) {
      end(EndReason::StopRequested, "stop requested by the operator");
    }
    return ended;
  }

  bool read(RobotState& state) {
    RobotStatus st = RobotStatus::Fault;
    if (!call(parts.robot_name + " read()", [&] { st = parts.robot->read(state); })) return false;
    if (st == RobotStatus::Fault) {
      end(EndReason::RobotFault, parts.robot_name + " read(): fault: " + robot_error());
      return false;
    }
    if (!is_finite_rigid(state.wTf)) {
      end(EndReason::InvalidOutput, parts.robot_name + " read(): a non-finite or non-rigid flange pose ^W T_F");
      return false;
    }
    if (prev_wTf && period_s > 0) {
      const Pose d = prev_wTf->inverse() * state.wTf;
      res.max_flange_linear_mm_s = std::max(res.max_flange_linear_mm_s, d.translation().norm() / period_s);
      res.max_flange_angular_deg_s =
          std::max(res.max_flange_angular_deg_s, rad2deg(Eigen::AngleAxisd(d.linear()).angle()) / period_s);
    }
    prev_wTf = state.wTf;
    return true;
  }

  bool command(const FlangeTwist& fV) {
    if (!fV.v_mm_s.allFinite() || !fV.w_rad_s.allFinite()) {  // never reaches the robot
      end(EndReason::InvalidOutput, "the station move produced a non-finite twist: not sent");
      return false;
    }
    res.max_cmd_linear_mm_s = std::max(res.max_cmd_linear_mm_s, fV.v_mm_s.norm());
    res.max_cmd_angular_deg_s = std::max(res.max_cmd_angular_deg_s, rad2deg(fV.w_rad_s.norm()));
    RobotStatus st = RobotStatus::Fault;
    if (!call(parts.robot_name + " command()", [&] { st = parts.robot->command(fV); })) return false;
    if (st == RobotStatus::Fault) {
      end(EndReason::RobotFault, parts.robot_name + " command(): fault: " + robot_error());
      return false;
    }
    ++res.periods;
    t_s += period_s;
    return true;
  }

  // The twist that brings the flange from wTf towards the goal: proportional, both parts scaled by the
  // same factor when one is over its cap, so the flange origin moves on a straight line.
  FlangeTwist approach(const Pose& wTf, const Pose& goal) const {
    const Pose fTg = wTf.inverse() * goal;
    const Eigen::AngleAxisd aa(fTg.linear());
    FlangeTwist fV;
    fV.v_mm_s = o.gain_per_s * fTg.translation();
    fV.w_rad_s = o.gain_per_s * aa.angle() * aa.axis();
    const double v = fV.v_mm_s.norm(), w = fV.w_rad_s.norm();
    const double scale = std::min({1.0, v > 0 ? o.max_linear_mm_s / v : 1.0,
                                   w > 0 ? deg2rad(o.max_angular_deg_s) / w : 1.0});
    fV.v_mm_s *= scale;
    fV.w_rad_s *= scale;
    return fV;
  }

  // Moves to the goal; false when the acquisition ended. `reached` says whether it arrived in time.
  bool move_to(const Pose& goal, RobotState& state, bool& reached) {
    reached = false;
    const double t_end = t_s + o.max_move_s;
    while (!interrupted()) {
      if (!read(state)) return false;
      const Pose d = state.wTf.inverse() * goal;
      if (d.translation().norm() <= o.arrive_mm && rad2deg(Eigen::AngleAxisd(d.linear()).angle()) <= o.arrive_deg) {
        reached = true;
        return true;
      }
      if (t_s >= t_end) return true;
      if (!command(approach(state.wTf, goal))) return false;
    }
    return false;
  }

  bool hold(double duration_s, RobotState& state) {
    for (double t0 = t_s; t_s - t0 < duration_s - 1e-9;) {
      if (interrupted() || !read(state) || !command(FlangeTwist{})) return false;
    }
    return !interrupted() && read(state);
  }

  // One frame at the current (still) pose: the scene told where the camera is, grab, detect, estimate.
  bool capture(StationCapture& c, const RobotState& state, const Pose& scene_fTc) {
    Frame frame;
    if (SimulatedScene* scene = parts.source->simulated_scene()) {
      if (!call(parts.source_name + " set_camera()", [&] { scene->set_camera(state.wTf * scene_fTc, t_s); }))
        return false;
    }
    GrabStatus gs = GrabStatus::Error;
    if (!call(parts.source_name + " grab()", [&] { gs = parts.source->grab(frame); })) return false;
    if (gs != GrabStatus::Ok) {
      std::string why;
      call(parts.source_name + " last_error()", [&] { why = parts.source->last_error(); });
      if (gs == GrabStatus::EndOfStream) {
        end(EndReason::EndOfStream, parts.source_name + ": no more frames");
        return false;
      }
      c.problem = "frame " + std::to_string(c.frames.size()) + " could not be read: " + why;
      return true;
    }
    SceneTruth truth;
    if (SimulatedScene* scene = parts.source->simulated_scene())
      if (!call(parts.source_name + " truth()", [&] { truth = scene->truth(); })) return false;
    if (!parts.detector) {  // a board acquisition: the frames alone, the caller detects
      c.frames.push_back(std::move(frame));
      c.truths.push_back(truth);
      c.captured = true;
      return true;
    }
    Detection det;
    PoseResult pose;
    if (!parts.estimator) pose.error = "no pose estimator";
    if (!call(parts.detector_name + " detect()", [&] { det = parts.detector->detect(frame.image); })) return false;
    if (!det.all_finite()) {
      end(EndReason::InvalidOutput, parts.detector_name + ": a non-finite point or blob centre");
      return false;
    }
    if (parts.estimator && !call(parts.estimator_name + " estimate()", [&] { pose = parts.estimator->estimate(det); }))
      return false;
    if (pose.ok && !is_finite_rigid(pose.cTg)) {
      end(EndReason::InvalidOutput, parts.estimator_name + ": a non-finite or non-rigid pose ^C T_G");
      return false;
    }
    if (c.problem.empty() && !det.complete())
      c.problem = "frame " + std::to_string(c.frames.size()) + ": " + std::to_string(det.pairs.size()) +
                  " of 3 sources (" + (det.error.empty() ? "not all paired" : det.error) + ")";
    else if (c.problem.empty() && !pose.ok)
      c.problem = "frame " + std::to_string(c.frames.size()) + ": no TOB pose (" + pose.error + ")";
    c.frames.push_back(std::move(frame));
    c.detections.push_back(std::move(det));
    c.poses.push_back(std::move(pose));
    c.truths.push_back(truth);
    c.captured = true;
    return true;
  }

  // Before anything moves: every station finite, and reachable when the robot offers its kinematics.
  bool check_stations(const std::vector<Pose>& wTf, const RobotState& state) {
    for (std::size_t i = 0; i < wTf.size(); ++i)
      if (!is_finite_rigid(wTf[i])) {
        end(EndReason::Refused, "station " + std::to_string(i) + ": a non-finite or non-rigid flange pose");
        return false;
      }
    const ArmKinematics* arm = nullptr;
    if (!call(parts.robot_name + " arm_kinematics()", [&] { arm = parts.robot->arm_kinematics(); })) return false;
    if (!arm) return true;
    ArmKinematics::JointVector seed = ArmKinematics::JointVector::Zero(arm->joint_count());
    if (state.q_rad.size() == static_cast<std::size_t>(arm->joint_count()))
      seed = Eigen::Map<const Eigen::VectorXd>(state.q_rad.data(), arm->joint_count());
    for (std::size_t i = 0; i < wTf.size(); ++i) {
      std::optional<ArmKinematics::JointVector> q;
      if (!call(parts.robot_name + " kinematics", [&] { q = arm->inverse(wTf[i], seed); })) return false;
      if (!q) {
        end(EndReason::Refused, "station " + std::to_string(i) + " is out of reach of the arm (or only outside its joint limits)");
        return false;
      }
      seed = *q;
    }
    return true;
  }
};

}  // namespace

AcquisitionResult acquire(SessionParts& parts, const std::vector<Pose>& wTf_stations, const Pose& fTc,
                          const AcquisitionOptions& o, const std::function<void(const StationCapture&)>& on_station) {
  if (!parts.robot || !parts.source || (parts.estimator && !parts.detector))
    throw std::logic_error("acquire: needs a robot, an image source, and a detector for the pose estimator");
  if (!(o.max_linear_mm_s > 0 && o.max_angular_deg_s > 0 && o.gain_per_s > 0 && o.arrive_mm > 0 && o.arrive_deg > 0 &&
        o.settle_s >= 0 && o.max_move_s > 0 && o.frames >= 1 && o.max_call_s > 0) ||
      !std::isfinite(o.max_linear_mm_s + o.max_angular_deg_s + o.gain_per_s + o.settle_s + o.max_move_s))
    throw std::invalid_argument("acquire: the options must be finite and positive (frames >= 1)");
  const Pose scene_fTc = o.scene_fTc ? *o.scene_fTc : fTc;

  Loop L{parts, o, {}, {}, false, 0, 0, {}};
  std::optional<SignalScope> signals;
  if (o.handle_signals) signals.emplace();
  RobotState state;
  L.guard.emplace(*parts.robot);  // armed before start(): a start that half-succeeded is stopped too
  RobotStatus st = RobotStatus::Fault;
  bool ok = L.call(parts.robot_name + " start()", [&] { st = parts.robot->start(); });
  if (ok && st == RobotStatus::Fault) {
    L.end(EndReason::StartFailed, parts.robot_name + ": cannot start: " + L.robot_error());
    ok = false;
  }
  if (ok) ok = L.call(parts.robot_name + " period_s()", [&] { L.period_s = parts.robot->period_s(); });
  if (ok && !(L.period_s > 0 && std::isfinite(L.period_s))) {
    L.end(EndReason::StartFailed, parts.robot_name + ": period_s() is " + num(L.period_s) + " (expected > 0 s)");
    ok = false;
  }
  ok = ok && L.read(state) && L.check_stations(wTf_stations, state);
  if (ok && o.place_simulated_start && !wTf_stations.empty()) {
    if (SimulatedRobot* sim = parts.robot->simulated_robot()) {
      bool placed = false;
      ok = L.call(parts.robot_name + " place_flange()", [&] { placed = sim->place_flange(wTf_stations.front()); });
      if (ok && !placed) {
        L.end(EndReason::Refused, "station 0 is out of reach of the simulated arm");
        ok = false;
      }
      L.prev_wTf.reset();  // a placement is no motion: speeds are measured from here
    }
  }
  for (std::size_t i = 0; ok && i < wTf_stations.size(); ++i) {
    StationCapture c;
    c.index = static_cast<int>(i);
    c.wTf_goal = wTf_stations[i];
    bool reached = false;
    if (!L.move_to(c.wTf_goal, state, reached)) break;
    c.reached = reached;
    if (!reached) {
      const Pose d = state.wTf.inverse() * c.wTf_goal;
      c.problem = "did not reach the station in " + num(o.max_move_s) + " s (" + num(d.translation().norm()) +
                  " mm, " + num(rad2deg(Eigen::AngleAxisd(d.linear()).angle())) + " deg away): not captured";
    } else {
      if (!L.hold(o.settle_s, state)) break;
      if (parts.detector) L.call(parts.detector_name + " reset_tracking()", [&] { parts.detector->reset_tracking(); });
      c.wTf = state.wTf;
      for (int f = 0; !L.ended && f < o.frames; ++f) {
        if (f > 0 && !L.hold(L.period_s, state)) break;
        if (!L.capture(c, state, scene_fTc)) break;
      }
      if (L.ended) break;
      const Pose d = c.wTf.inverse() * c.wTf_goal;
      c.reach_error_mm = d.translation().norm();
      c.reach_error_deg = rad2deg(Eigen::AngleAxisd(d.linear()).angle());
    }
    L.res.captures.push_back(std::move(c));
    if (on_station) {
      try {
        on_station(L.res.captures.back());
      } catch (const std::exception& e) {
        L.end(EndReason::ClientStopped, std::string("the acquisition's client threw: ") + e.what());
      }
    }
    ok = !L.ended;
  }
  if (!L.ended) L.end(EndReason::Completed, std::to_string(L.res.captures.size()) + " stations visited");
  L.res.stop_error = L.guard->stop();
  L.res.robot_stopped = L.guard->stopped();
  L.res.robot_time_s = L.t_s;
  signals.reset();
  return L.res;
}

}  // namespace humanpt::cellcal
