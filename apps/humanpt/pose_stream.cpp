#include "pose_stream.hpp"

#include <humanpt/errors.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/supervisor.hpp>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include <cmath>

namespace humanpt::cli {
namespace {

// A pose as the state vector of the CSV files: the same names and units.
nlohmann::json state_json(const Pose& pose) {
  const StateVector s = to_state(pose);
  const auto a = s.as_array();
  for (double v : a)
    if (!std::isfinite(v)) return nullptr;  // JSON has no NaN; a subscriber gets null, never garbage
  return {{"x_mm", s.x_mm}, {"y_mm", s.y_mm}, {"z_mm", s.z_mm},
          {"yaw_deg", s.yaw_deg}, {"pitch_deg", s.pitch_deg}, {"roll_deg", s.roll_deg}};
}

}  // namespace

std::string cycle_message(const CycleView& v, bool recording) {
  nlohmann::json j;
  j["schema"] = kPoseStreamSchema;
  j["t_s"] = v.t_s;
  j["cycle"] = v.cycle;
  j["tob"] = {{"tracking", to_string(v.tracking)},
              {"sources", v.detection.pairs.size()},
              {"X_WG", v.pose.ok ? state_json(v.wTc * v.pose.cTg) : nlohmann::json(nullptr)}};
  j["robot"] = {{"X_WF", state_json(v.wTf)}, {"X_WC", state_json(v.wTc)}};
  j["recording"] = {{"active", recording}};
  j["truth"] = v.truth.valid ? nlohmann::json{{"X_WG", state_json(v.truth.wTg)}} : nlohmann::json(nullptr);
  return j.dump();
}

struct PoseStream::Impl {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::pub};
};

PoseStream::PoseStream(const std::string& endpoint) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->socket.set(zmq::sockopt::linger, 0);
    impl_->socket.set(zmq::sockopt::sndhwm, 100);  // about 3 s of cycles queued per subscriber, then drops
    impl_->socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw InputError("--publish-endpoint " + endpoint + ": cannot bind: " + e.what());
  }
}

PoseStream::~PoseStream() = default;

bool PoseStream::publish(const std::string& body) {
  try {
    const auto topic = impl_->socket.send(zmq::buffer(std::string(kPoseStreamTopic)),
                                          zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    if (!topic) return ++dropped_, false;
    impl_->socket.send(zmq::buffer(body), zmq::send_flags::none);  // second part: queued with the first
    return true;
  } catch (const zmq::error_t&) {
    ++dropped_;
    return false;
  }
}

}  // namespace humanpt::cli
