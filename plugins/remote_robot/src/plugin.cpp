// remote_robot plugin: a robot served by `humanpt robot-server` over ZeroMQ ("remote").
#include "remote_robot.hpp"

#include <humanpt/plugin_api.hpp>

namespace {

const humanpt::ComponentDescriptor kComponents[] = {
    {"remote", humanpt::Role::Robot,
     &humanpt::make_component<humanpt::RobotInterface, humanpt::remote::RemoteRobot>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("remote_robot", kComponents)
