// The real recorded trapezium: runs `humanpt run --config configs/sim_trapezium.yaml` (about 2 s) and
// cleans its states.csv. Paths come from CMake (HUMANPT_BIN, HUMANPT_SOURCE_DIR).
#include <humanpt/path/path_io.hpp>

#include "synthetic.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace humanpt;
using namespace humanpt::path;

TEST(RecordedTrapezium, CleansIntoFourLinesWithCornerErrorBelowOneMm) {
  if (!std::filesystem::exists(HUMANPT_BIN)) GTEST_SKIP() << "SKIPPED: " << HUMANPT_BIN << " not built";
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "humanpt_path_recorded";
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(HUMANPT_BIN) + " run --config " + HUMANPT_SOURCE_DIR +
                          "/configs/sim_trapezium.yaml --out " + out.string() + " > " + out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << out.string() << ".log";
  const LoadedPath loaded = load_path((out / "states.csv").string());
  EXPECT_TRUE(loaded.tip);
  const CleanResult r = clean_path(loaded.raw);
  ASSERT_EQ(r.segments.size(), 4u);
  // configs/sim_trapezium.yaml: origin (-40, 1378, 448), b1 451, b2 361, h 45, in the x-z plane.
  const std::vector<Vec3> v = test::trapezium_vertices();
  double worst = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(r.segments[k].kind, SegmentKind::kLine);
    EXPECT_LT(r.segments[k].max_error_mm, 0.5);
    worst = std::max(worst, (r.path[r.segments[k].first].p_mm - v[k]).norm());
  }
  worst = std::max(worst, (r.path.back().p_mm - v.back()).norm());
  EXPECT_LT(worst, 1.0);
  std::printf("recorded trapezium (%zu tip states): max corner error %.3f mm\n", loaded.raw.p_mm.size(), worst);
  std::filesystem::remove_all(out);
}
