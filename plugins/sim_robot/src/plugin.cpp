// sim_robot plugin: the ODE-simulated PUMA 762 ("puma762").
#include <humanpt/sim_robot/sim_robot.hpp>

#include <humanpt/plugin_api.hpp>

namespace {

const humanpt::ComponentDescriptor kComponents[] = {
    {"puma762", humanpt::Role::Robot, &humanpt::make_component<humanpt::RobotInterface, humanpt::SimRobot>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("sim_robot", kComponents)
