// write_file_atomic on a real full file system (a 64 kB tmpfs): the failure names the path and the OS
// reason, no partial file and no temporary file are left, an earlier file survives unchanged.
#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

using namespace humanpt;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string write_error(const std::string& path, const std::string& bytes) {
  try {
    write_file_atomic(path, bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AtomicFile, WritesAndReplacesAFile) {
  const std::string path = ::testing::TempDir() + "/atomic_ok.txt";
  write_file_atomic(path, "first");
  EXPECT_EQ(read_all(path), "first");
  const std::string binary("a\0b\xff", 4);
  write_file_atomic(path, binary);
  EXPECT_EQ(read_all(path), binary);
  std::filesystem::remove(path);
}

TEST(AtomicFile, MissingFolderNamesThePathAndTheReason) {
  const std::string path = ::testing::TempDir() + "/no/such/folder/x.txt";
  EXPECT_EQ(write_error(path, "x"), path + ": cannot create: No such file or directory");
}

TEST(AtomicFile, FullDiskLeavesNoFileAndSaysWhy) {
  test::SmallTmpfs fs("64k");
  HUMANPT_REQUIRE_TMPFS(fs);
  const std::string path = fs.file("big.bin");
  const std::string e = write_error(path, std::string(200 * 1024, 'x'));
  EXPECT_EQ(e, path + ": cannot write: No space left on device");
  EXPECT_EQ(fs.files(), std::vector<std::string>{}) << "neither the file nor a temporary is left";
}

TEST(AtomicFile, FailedReplaceKeepsTheEarlierFile) {
  test::SmallTmpfs fs("64k");
  HUMANPT_REQUIRE_TMPFS(fs);
  const std::string path = fs.file("metrics.json");
  write_file_atomic(path, "{\"old\": 1}\n");
  EXPECT_NE(write_error(path, std::string(200 * 1024, 'y')).find("No space left on device"), std::string::npos);
  EXPECT_EQ(read_all(path), "{\"old\": 1}\n");
  EXPECT_EQ(fs.files(), std::vector<std::string>{"metrics.json"});
}
