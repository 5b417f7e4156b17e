// The plugin loader against real shared libraries: a valid mock and deliberately broken ones.
#include <humanpt/errors.hpp>
#include <humanpt/plugin_loader.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>

using namespace humanpt;

namespace {

const std::string kDir = TEST_PLUGIN_DIR;

std::string load_error(const std::string& name) {
  try {
    PluginLoader({kDir}).load(name);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(PluginLoader, LoadsAValidPluginAndCreatesItsComponent) {
  const auto plugin = PluginLoader({kDir}).load("mock");
  EXPECT_EQ(plugin->name(), "mock");
  ASSERT_EQ(plugin->components().size(), 4u);  // blank and the three throwing factories
  EXPECT_EQ(plugin->components()[0].role, Role::ImageSource);
  auto source = plugin->create_image_source("blank", ComponentContext{});
  Frame f;
  ASSERT_EQ(source->grab(f), GrabStatus::Ok);
  EXPECT_EQ(f.image.rows, 4);
  ASSERT_EQ(source->grab(f), GrabStatus::Ok);
  EXPECT_EQ(source->grab(f), GrabStatus::EndOfStream);
}

TEST(PluginLoader, ComponentOutlivesTheLoaderAndThePluginHandle) {
  Owned<ImageSource> source;
  {
    const auto plugin = PluginLoader({kDir}).load("mock");
    source = plugin->create_image_source("blank", ComponentContext{});
  }
  Frame f;
  EXPECT_EQ(source->grab(f), GrabStatus::Ok);  // the library is still mapped
}

TEST(PluginLoader, MissingPluginListsTheSearchPath) {
  const std::string e = load_error("does_not_exist");
  EXPECT_TRUE(contains(e, "humanpt_does_not_exist.so")) << e;
  EXPECT_TRUE(contains(e, kDir)) << e;
}

TEST(PluginLoader, MissingFileByPath) {
  const std::string e = load_error(kDir + "/nope.so");
  EXPECT_TRUE(contains(e, kDir + "/nope.so")) << e;
  EXPECT_TRUE(contains(e, "file not found")) << e;
}

TEST(PluginLoader, RefusesAFileThatIsNotALibrary) {
  const std::string e = load_error("not_a_library");
  EXPECT_TRUE(contains(e, "humanpt_not_a_library.so")) << e;
  EXPECT_TRUE(contains(e, "not a loadable shared library")) << e;
}

TEST(PluginLoader, RefusesALibraryWithoutTheEntryPoint) {
  const std::string e = load_error("no_entry");
  EXPECT_TRUE(contains(e, "humanpt_no_entry.so")) << e;
  EXPECT_TRUE(contains(e, "no entry point humanpt_plugin_descriptor")) << e;
}

TEST(PluginLoader, RefusesAnotherApiVersion) {
  const std::string e = load_error("bad_version");
  EXPECT_TRUE(contains(e, "humanpt_bad_version.so")) << e;
  EXPECT_TRUE(contains(e, "API version " + std::to_string(kPluginApiVersion + 7))) << e;
}

TEST(PluginLoader, RefusesADescriptorSizeMismatch) {
  const std::string e = load_error("bad_size");
  EXPECT_TRUE(contains(e, "descriptor size " + std::to_string(sizeof(PluginDescriptor) + 8))) << e;
}

TEST(PluginLoader, RefusesAPluginWithoutComponents) {
  EXPECT_TRUE(contains(load_error("no_components"), "lists no components"));
}

TEST(PluginLoader, FactoryReturningNothingIsAnError) {
  const auto plugin = PluginLoader({kDir}).load("null_factory");
  try {
    plugin->create_image_source("nothing", ComponentContext{});
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "returned nothing")) << e.what();
  }
}

TEST(PluginLoader, UnknownComponentListsTheAvailableOnes) {
  const auto plugin = PluginLoader({kDir}).load("mock");
  try {
    plugin->create_image_source("colour", ComponentContext{});
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "\"colour\"")) << e.what();
    EXPECT_TRUE(contains(e.what(), "it has: blank, throws_input")) << e.what();
  }
  EXPECT_THROW(plugin->create_detector("blank", ComponentContext{}), PluginError);  // wrong role
}

TEST(PluginLoader, EnvironmentVariableExtendsTheSearchPath) {
  setenv("HUMANPT_PLUGIN_PATH", ("/nonexistent:" + kDir).c_str(), 1);
  const PluginLoader loader;
  unsetenv("HUMANPT_PLUGIN_PATH");
  EXPECT_EQ(loader.load("mock")->name(), "mock");
}

// The class of bug behind the SIGSEGV of a missing camera: an exception thrown in a plugin's factory
// used to be reported after the library was unloaded, with its vtable gone. The host now re-creates it.
TEST(PluginLoader, AFactoryExceptionOutlivesThePlugin) {
  const PluginLoader loader({kDir});
  ComponentContext ctx;
  try {
    loader.load("mock")->create_image_source("throws_input", ctx);  // the LoadedPlugin dies during unwinding
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "camera /dev/video9: cannot open (as the mock is told to)");
  }
  try {
    loader.load("mock")->create_image_source("throws_runtime", ctx);
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "component throws_runtime (")) << e.what();
    EXPECT_TRUE(contains(e.what(), "mock runtime failure")) << e.what();
  }
  try {
    loader.load("mock")->create_image_source("throws_int", ctx);
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "unknown exception")) << e.what();
  }
}

// ---- the ELF check before dlopen: truncated or foreign files are refused without a signal ----
namespace {

// A copy of the real mock plugin with `patch` applied to its bytes, in the test's temporary folder.
std::string patched_mock(const std::string& name, const std::function<void(std::string&)>& patch) {
  std::ifstream in(kDir + "/humanpt_mock.so", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  patch(bytes);
  const std::string path = ::testing::TempDir() + "/humanpt_" + name + ".so";
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string load_path_error(const std::string& path) {
  try {
    PluginLoader(std::vector<std::string>{}).load(path);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Before the check, dlopen mapped the segments of the half file past its end and the host died of
// SIGBUS (exit 135). Now: a PluginError with the path and the reason; this process survives to say so.
TEST(PluginLoader, RefusesATruncatedPluginWithoutASignal) {
  const std::string half = load_error("truncated_half");
  EXPECT_TRUE(contains(half, "humanpt_truncated_half.so")) << half;
  EXPECT_TRUE(contains(half, "not a loadable shared library: truncated")) << half;
  EXPECT_TRUE(contains(half, "bytes")) << half;
  const std::string head = load_error("truncated_head");
  EXPECT_TRUE(contains(head, "humanpt_truncated_head.so")) << head;
  EXPECT_TRUE(contains(head, "truncated: its program header table ends at byte")) << head;
  EXPECT_TRUE(contains(head, "the file has 200 bytes")) << head;
}

TEST(PluginLoader, RefusesAnElfFileOfAnotherClassOrMachine) {
  const std::string bits32 = load_path_error(patched_mock("class32", [](std::string& b) { b[4] = 1; }));  // EI_CLASS
  EXPECT_TRUE(contains(bits32, "not a 64-bit ELF file")) << bits32;
  const std::string arm = load_path_error(patched_mock("machine", [](std::string& b) {
    b[18] = static_cast<char>(b[18] == 62 ? 183 : 62);  // e_machine: x86-64 <-> AArch64
    b[19] = 0;
  }));
  EXPECT_TRUE(contains(arm, "built for another machine")) << arm;
  const std::string exec = load_path_error(patched_mock("exec", [](std::string& b) { b[16] = 2; }));  // ET_EXEC
  EXPECT_TRUE(contains(exec, "not a shared object")) << exec;
  // Unchanged bytes in a new file load: the check does not refuse a good library.
  EXPECT_NO_THROW(PluginLoader(std::vector<std::string>{}).load(patched_mock("copy", [](std::string&) {})));
}
