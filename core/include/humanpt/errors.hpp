#pragma once
// Exceptions thrown at the boundary (config files, images, plugins, devices). Inside the loop: plain results.
#include <stdexcept>
#include <string>

namespace humanpt {

/// A config file is wrong: the message names the file, the key path and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plugin library could not be used: the message names the file and the reason.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An input (image file, video, camera) could not be read or has the wrong format.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace humanpt
