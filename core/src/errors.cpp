#include <humanpt/errors.hpp>

namespace humanpt {

// Key functions: they pin each class's vtable and type information into humanpt_core.
ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
InputError::~InputError() = default;
RunError::~RunError() = default;

}  // namespace humanpt
