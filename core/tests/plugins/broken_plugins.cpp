// Deliberately broken plugins, each built as its own shared library (BROKEN_KIND selects the defect).
#include <humanpt/plugin_api.hpp>

#if BROKEN_KIND == 1  // no entry point at all
extern "C" __attribute__((visibility("default"))) int humanpt_something_else() { return 42; }
#else
namespace {
void* create_nothing(const humanpt::ComponentContext&) { return nullptr; }
const humanpt::ComponentDescriptor kComponents[] = {{"nothing", humanpt::Role::ImageSource, &create_nothing}};
}  // namespace

extern "C" __attribute__((visibility("default"))) const humanpt::PluginDescriptor* humanpt_plugin_descriptor() {
  static humanpt::PluginDescriptor d{humanpt::kPluginApiVersion, sizeof(humanpt::PluginDescriptor),
                                     sizeof(humanpt::ComponentDescriptor), "broken", 1, kComponents};
#if BROKEN_KIND == 2  // built for another API version
  d.api_version = humanpt::kPluginApiVersion + 7;
#elif BROKEN_KIND == 3  // built against other headers (descriptor size)
  d.descriptor_size = sizeof(humanpt::PluginDescriptor) + 8;
#elif BROKEN_KIND == 4  // no components
  d.component_count = 0;
#elif BROKEN_KIND == 5  // a factory that returns nothing
#endif
  return &d;
}
#endif
