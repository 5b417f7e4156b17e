#pragma once
// Runs a config's teach session in-process, quietly, into out_dir (integration tests).
#include <humanpt/session/session.hpp>

#include <string>

namespace humanpt::test {

inline SessionSummary run_session(const std::string& config, const std::string& out_dir) {
  SessionOptions o;
  o.out_dir = out_dir;
  o.handle_signals = false;
  return run_config(config, o);
}

}  // namespace humanpt::test
