// docs/cli.md cannot go stale: every command's and tool's options, as its own --help prints them, are
// the options its section of the page names, no more and no fewer; every number option shows its
// default; the tools map usage errors to exit 2 like humanpt.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kDoc = std::string(HUMANPT_SOURCE_DIR) + "/docs/cli.md";

struct Help {
  std::set<std::string> options, positionals;
  std::vector<std::string> number_lines_without_default;
};

// CLI11's help: "Positionals:" then "  name TYPE ...", "Options:" then "  -h,--help ...", "  --out TEXT ...".
Help parse_help(const std::string& text) {
  Help h;
  std::stringstream ss(text);
  enum { kNone, kPositionals, kOptions, kSubcommands } part = kNone;
  const std::regex option(R"((?:^|[ ,])(--[a-z0-9][a-z0-9-]*))");
  for (std::string line; std::getline(ss, line);) {
    if (line == "Positionals:") { part = kPositionals; continue; }
    if (line == "Options:") { part = kOptions; continue; }
    if (line == "Subcommands:") { part = kSubcommands; continue; }
    if (line.size() < 3 || line[0] != ' ' || line[2] == ' ') continue;  // a wrapped description
    const std::string head = line.substr(2, line.find("  ", 2) == std::string::npos ? std::string::npos : line.find("  ", 2) - 2);
    if (part == kPositionals) h.positionals.insert(head.substr(0, head.find(' ')));
    if (part != kOptions) continue;
    const std::string names = head.substr(0, head.find(' '));
    for (std::sregex_iterator it(names.begin(), names.end(), option), end; it != end; ++it)
      if ((*it)[1] != "--help") h.options.insert((*it)[1]);
    const bool number = head.find(" FLOAT") != std::string::npos || head.find(" INT") != std::string::npos ||
                        head.find(" UINT") != std::string::npos;
    if (number && head.find('=') == std::string::npos && head.find("REQUIRED") == std::string::npos)
      h.number_lines_without_default.push_back(head);
  }
  return h;
}

std::string read(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text of "### `title`" up to the next heading.
std::string section(const std::string& doc, const std::string& title) {
  const std::string head = "### `" + title + "`\n";
  const auto at = doc.find(head);
  if (at == std::string::npos) return "";
  const auto end = doc.find("\n#", at + head.size());
  return doc.substr(at + head.size(), end == std::string::npos ? std::string::npos : end - at - head.size());
}

std::set<std::string> doc_options(const std::string& text) {
  std::set<std::string> out;
  const std::regex code("`([^`]*)`"), option(R"((--[a-z0-9][a-z0-9-]*))");
  for (std::sregex_iterator it(text.begin(), text.end(), code), end; it != end; ++it) {
    const std::string inner = (*it)[1];
    for (std::sregex_iterator o(inner.begin(), inner.end(), option); o != end; ++o) out.insert((*o)[1]);
  }
  return out;
}

// Each test's own folder for the help output files: ctest runs the tests of this file in parallel.
fs::path out_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("humanpt_cli_doc_" + std::to_string(getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

std::string joined(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += x + " ";
  return out;
}

void expect_documented(const std::string& doc, const std::string& title, const std::vector<std::string>& argv) {
  const Ended e = run_process(argv, out_dir(), 30, "help");
  ASSERT_EQ(e.exit_code, 0) << title << ": " << e.err;
  const Help help = parse_help(e.out);
  const std::string text = section(doc, title);
  ASSERT_FALSE(text.empty()) << "docs/cli.md has no section ### `" << title << "`";
  const std::set<std::string> documented = doc_options(text);
  std::set<std::string> missing, stale;
  for (const auto& o : help.options)
    if (!documented.count(o)) missing.insert(o);
  for (const auto& o : documented)
    if (!help.options.count(o)) stale.insert(o);
  EXPECT_TRUE(missing.empty()) << title << ": options in --help but not in docs/cli.md: " << joined(missing);
  EXPECT_TRUE(stale.empty()) << title << ": options in docs/cli.md that --help does not have: " << joined(stale);
  for (const auto& p : help.positionals)
    EXPECT_NE(text.find("`" + p + "`"), std::string::npos) << title << ": positional '" << p << "' not in docs/cli.md";
  for (const auto& l : help.number_lines_without_default) ADD_FAILURE() << title << ": no default shown: " << l;
}

}  // namespace

TEST(CliDoc, EveryHumanptCommandAndOptionIsDocumented) {
  const std::string doc = read(kDoc);
  ASSERT_FALSE(doc.empty()) << kDoc;
  const Ended top = run_process({kBin + "/humanpt", "--help"}, out_dir(), 30, "help");
  ASSERT_EQ(top.exit_code, 0);
  std::stringstream ss(top.out.substr(top.out.find("Subcommands:")));
  std::string line;
  std::getline(ss, line);
  std::set<std::string> commands;
  while (std::getline(ss, line))
    if (line.size() > 2 && line[0] == ' ' && line[2] != ' ') commands.insert(line.substr(2, line.find(' ', 2) - 2));
  ASSERT_GE(commands.size(), 10u) << top.out;
  expect_documented(doc, "humanpt", {kBin + "/humanpt", "--help"});  // --log-level, --log-file, --version
  for (const auto& c : commands) expect_documented(doc, "humanpt " + c, {kBin + "/humanpt", c, "--help"});
  // And no section for a command that is gone.
  const std::regex heading("### `humanpt ([a-z-]+)`");
  for (std::sregex_iterator it(doc.begin(), doc.end(), heading), end; it != end; ++it)
    EXPECT_TRUE(commands.count((*it)[1])) << "docs/cli.md documents a command humanpt does not have: " << (*it)[1];
}

TEST(CliDoc, TheToolsAreDocumentedAndExit2OnBadUsage) {
  const std::string doc = read(kDoc);
  for (const char* tool : {"psvs_render", "alter_emulator"}) {
    expect_documented(doc, tool, {kBin + "/" + tool, "--help"});
    const Ended bad = run_process({kBin + "/" + tool, "--no-such-option"}, out_dir(), 30, "bad");
    EXPECT_EQ(bad.exit_code, 2) << tool << ": " << bad.err;
  }
}

// The test itself: a page missing an option, or naming one that does not exist, is caught.
TEST(CliDoc, TheComparisonCatchesAMissingAndAStaleOption) {
  const Help h = parse_help("Usage: x\n\nOptions:\n  -h,--help     help\n  --out TEXT    folder\n"
                            "  --speed FLOAT=2\n                 wrapped description with --not-an-option\n"
                            "  --gain FLOAT  no default\n");
  EXPECT_EQ(joined(h.options), "--gain --out --speed ");
  ASSERT_EQ(h.number_lines_without_default.size(), 1u);
  EXPECT_EQ(doc_options("- `--out DIR`, `--speed`: x; plain --gain is not code"), (std::set<std::string>{"--out", "--speed"}));
}
