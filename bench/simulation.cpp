// Speed of the simulated cell: simulated seconds per wall second and the per-cycle split (image, detect,
// pose, servo, robot physics, recording), for each shipped experiment. Prints a markdown table.
#include "run_loop.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  const std::string configs = argc > 1 ? argv[1] : "configs";
  std::printf("| experiment | cycles | simulated s | wall s | x real time | image us | detect us | pose us | servo us | robot us | record us |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* e : {"static", "circle", "trapezium"}) {
    humanpt::cli::RunOptions o;
    o.config = configs + "/sim_" + e + ".yaml";
    o.out_dir = (std::filesystem::temp_directory_path() / ("humanpt_bench_sim_" + std::string(e))).string();
    o.quiet = true;
    std::fprintf(stderr, "running %s ...\n", o.config.c_str());
    const auto s = humanpt::cli::run_loop(o);
    const double n = s.cycles ? double(s.cycles) : 1.0;
    std::printf("| %s | %llu | %.1f | %.2f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", e,
                static_cast<unsigned long long>(s.cycles), s.simulated_s, s.wall_s, s.simulated_s / s.wall_s,
                1e6 * s.time_image_s / n, 1e6 * s.time_detect_s / n, 1e6 * s.time_pose_s / n, 1e6 * s.time_servo_s / n,
                1e6 * s.time_robot_s / n, 1e6 * s.time_record_s / n);
  }
  return 0;
}
