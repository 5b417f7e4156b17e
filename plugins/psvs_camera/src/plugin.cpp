// The psvs_camera plugin: four image sources behind one entry point.
#include <humanpt/plugin_api.hpp>
#include <humanpt/psvs/image_sources.hpp>

namespace {

using humanpt::ImageSource;
using humanpt::make_component;
using humanpt::Role;

const humanpt::ComponentDescriptor kComponents[] = {
    {"files", Role::ImageSource, &make_component<ImageSource, humanpt::FileImageSource>},
    {"video", Role::ImageSource, &make_component<ImageSource, humanpt::VideoImageSource>},
    {"camera", Role::ImageSource, &make_component<ImageSource, humanpt::CameraImageSource>},
    {"synthetic", Role::ImageSource, &make_component<ImageSource, humanpt::SyntheticImageSource>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("psvs_camera", kComponents)
