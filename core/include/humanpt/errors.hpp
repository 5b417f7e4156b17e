#pragma once
// Exceptions thrown at the boundary (config files, images, plugins, devices). Inside the loop: plain results.
//
// Each class has its destructor defined in humanpt_core (errors.cpp), so that its vtable and type
// information live in the core library, never in a plugin: an exception thrown inside a plugin stays
// valid for as long as the host holds it (plugins are also never unmapped, see PluginLoader).
#include <stdexcept>
#include <string>

namespace humanpt {

/// A config file is wrong: the message names the file, the key path and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~ConfigError() override;
};

/// A plugin library could not be used: the message names the file and the reason.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;
};

/// An input (image file, video, camera, serial device) could not be opened or read, or has the wrong
/// format: the message names it and the reason.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~InputError() override;
};

/// A running session could not finish (robot fault, plugin exception, recording failed): the message
/// says why; the robot has been stopped.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~RunError() override;
};

}  // namespace humanpt
