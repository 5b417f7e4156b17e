// alter_emulator: plays the PUMA controller's side of ALTER on a pty (see docs/alter.md).
#include "emulator.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace humanpt::alter;
  EmulatorOptions o;
  CLI::App app{"ALTER controller emulator: a simulated PUMA 762 behind a pseudo-terminal"};
  app.option_defaults()->always_capture_default();  // defaults in --help (docs/cli.md)
  app.add_option("--config", o.config, "HumanPT config; its robot: section builds the simulated arm")->required();
  app.add_option("--pty-link", o.pty_link, "also write the pty slave path to this file");
  app.add_option("--time-scale", o.time_scale, "wall s per simulated s (0: as fast as the host answers)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--answer-timeout-ms", o.answer_timeout_ms, "with --time-scale 0: wall deadline for an answer");
  app.add_option("--connect-timeout-ms", o.connect_timeout_ms, "wait this long for the host's Start frame");
  app.add_option("--max-cycles", o.max_cycles, "stop after this many cycles (0: until the host hangs up)");
  app.add_option("--stats-file", o.stats_file, "write the counters and the last cycle's flange speed here at exit");
  auto& f = o.faults;
  app.add_option("--drop-byte-every", f.drop_byte_every, "drop one byte of every Nth report");
  app.add_option("--corrupt-byte-every", f.corrupt_byte_every, "flip one byte of every Nth report");
  app.add_option("--bad-checksum-every", f.bad_checksum_every, "send a wrong checksum on every Nth report");
  app.add_option("--late-every", f.late_every, "delay every Nth report by --late-ms");
  app.add_option("--late-ms", f.late_ms, "report delay, wall ms");
  app.add_option("--unplug-at-cycle", f.unplug_at_cycle, "stop talking at this cycle for --unplug-s");
  app.add_option("--unplug-s", f.unplug_s, "how long the line stays silent, wall s");
  app.add_option("--close-at-cycle", f.close_at_cycle, "close the pty and exit at this cycle");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; every usage error is 2 (docs/cli.md), not CLI11's codes
  }
  std::signal(SIGPIPE, SIG_IGN);  // the host may close our stdout after reading the pty path
  try {
    const EmulatorStats s = run_emulator(o);
    std::fprintf(stderr, "alter_emulator: %llu cycles, %llu answers, %llu late (zero applied), %llu stale, "
                 "%llu bad frames, %llu places; last cycle %.3g mm/s %.3g deg/s\n",
                 static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.answers),
                 static_cast<unsigned long long>(s.late_answers), static_cast<unsigned long long>(s.stale_answers),
                 static_cast<unsigned long long>(s.bad_frames), static_cast<unsigned long long>(s.places),
                 s.last_speed_mm_s, s.last_speed_deg_s);
    if (!o.stats_file.empty()) write_stats(s, o.stats_file);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "alter_emulator: %s\n", e.what());
    return 1;
  }
}
