// tob_pose plugin: eq. 7-8 ("eq78") and the rigid-model fit ("rigid_fit").
#include <humanpt/config.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/pose/tob_pose.hpp>

namespace {

template <class T>
void* create(const humanpt::ComponentContext& ctx) {
  return static_cast<humanpt::PoseEstimator*>(new T(*ctx.config));
}

const humanpt::ComponentDescriptor kComponents[] = {
    {"eq78", humanpt::Role::PoseEstimator, &create<humanpt::Eq78Estimator>},
    {"rigid_fit", humanpt::Role::PoseEstimator, &create<humanpt::RigidFitEstimator>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("tob_pose", kComponents)
