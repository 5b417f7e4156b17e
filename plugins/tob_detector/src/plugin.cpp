// tob_detector plugin: the paper's seed-cross detector with scan-line pairing and a tracking mode.
#include <humanpt/config.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/plugin_api.hpp>

namespace {

humanpt::FeatureDetector* create(const humanpt::ComponentContext& ctx) {
  return new humanpt::TobDetector(*ctx.config);
}
void* create_erased(const humanpt::ComponentContext& ctx) { return create(ctx); }

const humanpt::ComponentDescriptor kComponents[] = {
    {"seed_cross", humanpt::Role::FeatureDetector, &create_erased},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("tob_detector", kComponents)
