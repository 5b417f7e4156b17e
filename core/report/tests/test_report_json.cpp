#include <humanpt/report/report.hpp>

#include "temp_dir.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

using namespace humanpt;
using namespace humanpt::report;

namespace {

using MetricsJson = TempDir;

// An error table with recognisable values: row r, axis i -> (r + 1) * 0.01 * (i + 1).
ErrorTable sample_table() {
  ErrorTable t;
  t.samples = 812;
  for (std::size_t i = 0; i < 6; ++i) {
    t.me[i] = 0.01 * (i + 1);
    t.mae[i] = 0.02 * (i + 1);
    t.max_e[i] = 0.03 * (i + 1);
    t.sd[i] = 0.04 * (i + 1);
  }
  return t;
}

nlohmann::json load(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_F(MetricsJson, HasTheDocumentedKeysAndValues) {
  const ErrorTable ours = sample_table();
  write_metrics_json(file("m.json"), "circle", ours, DistanceSummary{0.5, 2.0, 0.75, 812},
                     {{"losses", 3}, {"mean_speed_mm_s", 12.5}});
  const auto j = load(file("m.json"));
  EXPECT_EQ(j["experiment"], "circle");
  EXPECT_EQ(j["samples"], 812);
  for (const char* row : {"ME", "MAE", "MaxE", "SD"})
    for (const char* axis : {"x", "y", "z", "yaw", "pitch", "roll"})
      EXPECT_TRUE(j["table"][row][axis].is_number()) << row << "." << axis;
  EXPECT_DOUBLE_EQ(j["table"]["MAE"]["y"].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(j["table"]["SD"]["roll"].get<double>(), 0.24);
  EXPECT_DOUBLE_EQ(j["paper"]["ME"]["z"].get<double>(), -0.294);
  EXPECT_DOUBLE_EQ(j["paper"]["MaxE"]["x"].get<double>(), 1.1477);
  EXPECT_FALSE(j["paper"].contains("SD"));  // Table 2 has no SD row
  EXPECT_EQ(j["paper"]["table_number"], 2);
  EXPECT_DOUBLE_EQ(j["improvement"]["MAE"]["x"].get<double>(), 0.2466 / 0.02);
  EXPECT_DOUBLE_EQ(j["improvement"]["MaxE"]["roll"].get<double>(), 0.8604 / 0.18);
  EXPECT_FALSE(j["improvement"].contains("ME"));
  EXPECT_DOUBLE_EQ(j["path_deviation"]["mean_mm"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["path_deviation"]["max_mm"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["path_deviation"]["rms_mm"].get<double>(), 0.75);
  EXPECT_TRUE(j["extra"]["losses"].is_number_integer());
  EXPECT_EQ(j["extra"]["losses"], 3);
  EXPECT_DOUBLE_EQ(j["extra"]["mean_speed_mm_s"].get<double>(), 12.5);
}

TEST_F(MetricsJson, StaticPaperIncludesSd) {
  write_metrics_json(file("m.json"), "static", sample_table());
  const auto j = load(file("m.json"));
  EXPECT_DOUBLE_EQ(j["paper"]["SD"]["z"].get<double>(), 0.1170);
  EXPECT_FALSE(j.contains("path_deviation"));
  EXPECT_TRUE(j["extra"].is_object());
}

TEST_F(MetricsJson, UnknownExperimentHasNoPaperOrImprovement) {
  write_metrics_json(file("m.json"), "spiral", sample_table());
  const auto j = load(file("m.json"));
  EXPECT_FALSE(j.contains("paper"));
  EXPECT_FALSE(j.contains("improvement"));
  EXPECT_TRUE(j.contains("table"));
}

TEST_F(MetricsJson, ZeroErrorGivesNullImprovement) {
  ErrorTable t = sample_table();
  t.mae[0] = 0;
  write_metrics_json(file("m.json"), "circle", t);
  EXPECT_TRUE(load(file("m.json"))["improvement"]["MAE"]["x"].is_null());
}

TEST_F(MetricsJson, UnwritablePathThrowsInputErrorNamingIt) {
  const std::string path = file("missing/dir/m.json");
  try {
    write_metrics_json(path, "circle", sample_table());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(TextTable, ShowsOursPaperAndRatio) {
  ErrorTable t = sample_table();
  t.mae[0] = 0.2466 / 3.2;  // paper's MAE x is 3.2x ours
  t.max_e[0] = 1.1477 * 2;  // ours is 2x the paper's MaxE x
  const std::string s = format_error_table("circle", t);
  EXPECT_NE(s.find("Table 2"), std::string::npos);
  for (const char* word : {"ME ", "MAE", "MaxE", "SD ", "ours", "paper", "ratio", "yaw", "pitch", "roll"})
    EXPECT_NE(s.find(word), std::string::npos) << word << "\n" << s;
  EXPECT_NE(s.find("3.2x better"), std::string::npos) << s;
  EXPECT_NE(s.find("2.0x worse"), std::string::npos) << s;
  EXPECT_NE(s.find("0.4843"), std::string::npos) << s;   // paper MAE y
  EXPECT_NE(s.find("-0.2940"), std::string::npos) << s;  // paper ME z
}

TEST(TextTable, UnknownExperimentShowsOnlyOurs) {
  const std::string s = format_error_table("spiral", sample_table(), DistanceSummary{0.5, 2, 0.75, 10});
  EXPECT_EQ(s.find("paper"), std::string::npos) << s;
  EXPECT_NE(s.find("path deviation: mean 0.5000 mm"), std::string::npos) << s;
}

TEST(TextTable, RatioOfZeroErrors) {
  EXPECT_TRUE(std::isinf(improvement_ratio(0.1, 0)));
  EXPECT_TRUE(std::isnan(improvement_ratio(0, 0)));
  EXPECT_DOUBLE_EQ(improvement_ratio(0.3, 0.1), 3.0);
}
