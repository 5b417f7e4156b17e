#include <humanpt/features.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/robot_link.hpp>

namespace humanpt {

const char* to_string(SourceLabel label) {
  switch (label) {
    case SourceLabel::A: return "A";
    case SourceLabel::B: return "B";
    case SourceLabel::C: return "C";
    default: return "?";
  }
}

const char* to_string(Role role) {
  switch (role) {
    case Role::ImageSource: return "image_source";
    case Role::FeatureDetector: return "feature_detector";
    case Role::PoseEstimator: return "pose_estimator";
    case Role::Robot: return "robot";
  }
  return "unknown role";
}

const char* to_string(LinkKind k) {
  switch (k) {
    case LinkKind::Serial: return "serial";
    case LinkKind::Network: return "network";
  }
  return "unknown link";
}

}  // namespace humanpt
