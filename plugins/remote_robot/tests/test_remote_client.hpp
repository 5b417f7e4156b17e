#pragma once
// Helpers of the plugin's own client tests: RemoteRobot is private to remote_robot (src/), so this
// header is only for the tests in this folder, which get src/ as a private include folder.
#include <remote_robot.hpp>

#include <string>

namespace humanpt::test {

inline remote::RemoteParams client_params(const std::string& endpoint, int timeout_ms = 1000) {
  remote::RemoteParams p;
  p.endpoint = endpoint;
  p.timeout_ms = timeout_ms;
  p.slow_timeout_ms = timeout_ms;
  return p;
}

}  // namespace humanpt::test
