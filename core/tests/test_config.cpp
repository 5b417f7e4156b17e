// Strict config reading: types, unknown keys, missing keys, and the location in every message.
#include <humanpt/config.hpp>
#include <humanpt/pipeline.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace humanpt;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Config, ReadsTypedValuesWithDefaults) {
  const Config c = Config::from_string("a:\n  n: 3\n  x: 2.5\n  s: hi\n  v: [1, 2, 3]\n  f: true\n", "t.yaml");
  const ConfigNode a = c.section("a");
  EXPECT_EQ(a.get<int>("n", 0), 3);
  EXPECT_DOUBLE_EQ(a.get<double>("x", 0), 2.5);
  EXPECT_EQ(a.get<std::string>("s", ""), "hi");
  EXPECT_EQ(a.get<Vec3>("v", Vec3::Zero()), Vec3(1, 2, 3));
  EXPECT_TRUE(a.get<bool>("f", false));
  EXPECT_EQ(a.get<int>("absent", 7), 7);
}

TEST(Config, WrongTypeNamesFileLineKeyAndExpectation) {
  const Config c = Config::from_string("psvs:\n  au: abc\n", "cam.yaml");
  const std::string e = error_of([&] { c.section("psvs").require<double>("au"); });
  EXPECT_TRUE(contains(e, "cam.yaml:2")) << e;
  EXPECT_TRUE(contains(e, "psvs.au")) << e;
  EXPECT_TRUE(contains(e, "expected a number")) << e;
  EXPECT_TRUE(contains(e, "\"abc\"")) << e;
}

TEST(Config, IntegerKeyRefusesAFraction) {
  const Config c = Config::from_string("d:\n  threshold: 60.5\n", "x.yaml");
  EXPECT_TRUE(contains(error_of([&] { c.section("d").require<int>("threshold"); }), "expected an integer"));
}

TEST(Config, UnknownKeyIsAnErrorListingTheValidOnes) {
  const Config c = Config::from_string("detector:\n  treshold: 60\n", "x.yaml");
  const std::string e = error_of([&] { c.section("detector").check_keys({"threshold", "invert"}); });
  EXPECT_TRUE(contains(e, "detector.treshold")) << e;
  EXPECT_TRUE(contains(e, "unknown key")) << e;
  EXPECT_TRUE(contains(e, "threshold, invert")) << e;
}

TEST(Config, MissingRequiredKeyIsNamed) {
  const Config c = Config::from_string("psvs:\n  av: 1.0\n", "x.yaml");
  const std::string e = error_of([&] { c.section("psvs").require<double>("au"); });
  EXPECT_TRUE(contains(e, "psvs.au")) << e;
  EXPECT_TRUE(contains(e, "missing required key")) << e;
}

TEST(Config, VectorOfWrongLength) {
  const Config c = Config::from_string("tob:\n  p: [1, 2]\n", "x.yaml");
  EXPECT_TRUE(contains(error_of([&] { c.section("tob").require<Vec3>("p"); }), "expected [x, y, z]"));
}

TEST(Config, InvalidYamlGivesTheLine) {
  const std::string e = error_of([] { Config::from_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_TRUE(contains(e, "bad.yaml:")) << e;
  EXPECT_TRUE(contains(e, "not valid YAML")) << e;
}

TEST(Config, MissingFileIsNamed) {
  const std::string e = error_of([] { Config::load("no/such/config.yaml"); });
  EXPECT_TRUE(contains(e, "no/such/config.yaml")) << e;
}

TEST(Config, RelativePathsResolveAgainstTheConfigFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "humanpt_cfg_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "c.yaml";
  std::ofstream(file) << "a: 1\n";
  const Config c = Config::load(file.string());
  EXPECT_EQ(c.resolve_path("masks/m.png"), (dir / "masks/m.png").string());
  EXPECT_EQ(c.resolve_path("/abs/m.png"), "/abs/m.png");
}

TEST(PluginsConfig, ParsesChoicesAndRefusesABadOne) {
  const Config ok = Config::from_string("plugins:\n  feature_detector: tob_detector:seed_cross\n", "x.yaml");
  const auto p = PluginsConfig::from_config(ok);
  ASSERT_TRUE(p.feature_detector);
  EXPECT_EQ(p.feature_detector->plugin, "tob_detector");
  EXPECT_EQ(p.feature_detector->component, "seed_cross");
  const Config bad = Config::from_string("plugins:\n  feature_detector: tob_detector\n", "x.yaml");
  const std::string e = error_of([&] { PluginsConfig::from_config(bad); });
  EXPECT_TRUE(contains(e, "plugins.feature_detector")) << e;
  EXPECT_TRUE(contains(e, "plugin:component")) << e;
}

TEST(PluginSet, UnknownTopLevelSectionIsAnError) {
  const Config c = Config::from_string("detectr:\n  threshold: 60\n", "x.yaml");
  const std::string e = error_of([&] { PluginSet s(c); });
  EXPECT_TRUE(contains(e, "detectr")) << e;
}

TEST(PluginSet, RoleWithoutAChoiceNamesTheKey) {
  const Config c = Config::from_string("plugins:\n  search_path: []\n", "x.yaml");
  const PluginSet s(c);
  const std::string e = error_of([&] { s.feature_detector(); });
  EXPECT_TRUE(contains(e, "plugins.feature_detector")) << e;
}

// yaml-cpp keeps one value of a key given twice, silently; the config refuses it with both lines.
TEST(Config, KeyGivenTwiceInOneMapIsAnError) {
  const std::string e = error_of([] {
    Config::from_string("run:\n  period_s: 0.028\n  gain: 1\n  period_s: 0.5\n", "twice.yaml");
  });
  EXPECT_EQ(e, "twice.yaml:4: run.period_s: key given twice in one map (first at line 2); remove one");
  const std::string top = error_of([] { Config::from_string("psvs: {au: 1}\ntob: {}\npsvs: {au: 2}\n", "t.yaml"); });
  EXPECT_EQ(top, "t.yaml:3: psvs: key given twice in one map (first at line 1); remove one");
  const std::string flow = error_of([] { Config::from_string("world:\n  occlusions:\n    - {from_s: 1, from_s: 2}\n", "f.yaml"); });
  EXPECT_EQ(flow, "f.yaml:3: world.occlusions[].from_s: key given twice in one map (first at line 3); remove one");
  // The same key in different maps, in a list of maps, and as a value is fine.
  EXPECT_EQ(error_of([] {
              Config::from_string("a: {x: 1, y: {x: 2}}\nb: {x: x}\nl: [{k: 1}, {k: 2}]\nm:\n  k:\n  j: k\n", "ok.yaml");
            }),
            "");
}

TEST(PluginsConfig, PluginFileIsRelativeToTheConfigFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "humanpt_cfg_plugins" / "configs";
  std::filesystem::create_directories(dir);
  const auto file = dir / "c.yaml";
  std::ofstream(file) << "plugins:\n  robot: ../x/humanpt_y.so:comp\n  pose_estimator: tob_pose:rigid_fit\n"
                         "  feature_detector: humanpt_d.so:seed_cross\n";
  const auto p = PluginsConfig::from_config(Config::load(file.string()));
  ASSERT_TRUE(p.robot && p.pose_estimator && p.feature_detector);
  EXPECT_EQ(p.robot->plugin, (dir.parent_path() / "x" / "humanpt_y.so").string());
  EXPECT_EQ(p.robot->component, "comp");
  EXPECT_EQ(p.feature_detector->plugin, (dir / "humanpt_d.so").string());
  EXPECT_EQ(p.pose_estimator->plugin, "tob_pose");  // a name is searched for, not resolved
  std::filesystem::remove_all(dir.parent_path());
}

// fuzz/inputs/fuzz_config found a config on which the loader never returned: a ',' before the first
// key makes yaml-cpp 0.7 report a new document on every call. Now it is refused, as is a second document.
TEST(Config, AStrayCommaOrASecondDocumentIsRefused) {
  for (const char* text : {",\nrun: {samples: 1}\n", ",# a comment\nrun: {}\n", "run: {}\n---\nrun: {samples: 2}\n"}) {
    try {
      Config::from_string(text, "x.yaml");
      FAIL() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("x.yaml: more than one YAML document"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(Config::from_string("run: {samples: 1}\n", "x.yaml"));
}

// fuzz_config: a key that is a list or a map threw yaml-cpp's own exception out of check_keys.
TEST(Config, AKeyThatIsNotANameIsAConfigError) {
  for (const char* text : {"[run, servo]: 1\n", "run: {[a]: 1}\n", "? {x: 1}\n: 2\n"}) {
    const Config c = Config::from_string(text, "k.yaml");
    try {
      check_sections(c);
      c.section("run").check_keys({"samples"});
      FAIL() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("expected a key name"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("k.yaml:", 0), 0u) << e.what();
    }
  }
}
