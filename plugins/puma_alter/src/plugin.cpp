// puma_alter plugin: the PUMA 762 on its ALTER serial port ("puma762_alter").
#include "alter_robot.hpp"

#include <humanpt/plugin_api.hpp>

namespace {

const humanpt::ComponentDescriptor kComponents[] = {
    {"puma762_alter", humanpt::Role::Robot,
     &humanpt::make_component<humanpt::RobotInterface, humanpt::alter::AlterRobot>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("puma_alter", kComponents)
