// `humanpt detect` as a user runs it: on images rendered by psvs_render (seeds not used elsewhere), the
// JSON shape, the accuracy against the renderer's ground truth, and the exit codes.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kConfig = std::string(HUMANPT_SOURCE_DIR) + "/configs/psvs_example.yaml";

struct CmdResult {
  int exit_code;
  std::string out;
};

CmdResult run(const std::string& cmd) {
  CmdResult r{-1, ""};
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

class DetectCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("humanpt_detect_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    const CmdResult r = run(kBin + "/psvs_render --config " + kConfig + " --out " + dir_.string() +
                      " --count 3 --seed 4242 --conditions nominal,same_row,partial,clutter");
    ASSERT_EQ(r.exit_code, 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path DetectCli::dir_;

}  // namespace

TEST_F(DetectCli, JsonLinesHaveTheDocumentedShapeAndMatchTheTruth) {
  std::map<std::string, nlohmann::json> truth;
  std::ifstream in(dir_ / "truth.jsonl");
  std::string line, images;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    images += " " + j["image"].get<std::string>();
    truth[j["image"].get<std::string>()] = j;
  }
  ASSERT_EQ(truth.size(), 12u);
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " --json" + images);
  ASSERT_EQ(r.exit_code, 0);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 12u);
  for (const auto& j : out) {
    for (const char* key : {"image", "ok", "n_sources", "blobs", "pairs", "points_mm", "G_mm", "cTg", "error"})
      ASSERT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
    const auto& t = truth.at(j["image"].get<std::string>());
    const std::size_t lit = t["points_mm"].size();
    EXPECT_EQ(j["n_sources"].get<std::size_t>(), lit) << j.dump();
    EXPECT_EQ(j["ok"].get<bool>(), lit == 3) << j.dump();  // never ok with a source missing
    if (lit != 3) {
      EXPECT_TRUE(j["cTg"].is_null());
      EXPECT_FALSE(j["error"].get<std::string>().empty());
      continue;
    }
    ASSERT_EQ(j["cTg"].size(), 4u);
    EXPECT_EQ(j["cTg"][3], nlohmann::json({0.0, 0.0, 0.0, 1.0}));
    EXPECT_EQ(j["pairs"].size(), 3u);
    EXPECT_GE(j["blobs"].size(), 6u);
    for (const char* label : {"A", "B", "C"}) {
      const auto& p = j["points_mm"][label];
      const auto& q = t["points_mm"][label];
      const double dx = p[0].get<double>() - q[0].get<double>(), dy = p[1].get<double>() - q[1].get<double>(),
                   dz = p[2].get<double>() - q[2].get<double>();
      EXPECT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 0.5) << j["image"] << " " << label;
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(j["G_mm"][k].get<double>(), t["cTg"][k][3].get<double>(), 0.3) << j["image"];
  }
}

TEST_F(DetectCli, TableModePrintsOneRowPerImage) {
  const std::string img = (dir_ / "nominal_000.png").string();
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " " + img + " " + img);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);  // header + 2
  EXPECT_EQ(r.out.rfind("ok  src      Gx_mm", 0), 0u) << r.out;  // numbers first, the name last
}

TEST_F(DetectCli, RelativeImagePathsAreRelativeToTheWorkingDirectory) {
  // The README runs `humanpt detect --config configs/... results/samples/*.png` from the checkout.
  const CmdResult r = run("cd " + dir_.string() + " && " + kBin + "/humanpt detect --config " + kConfig +
                          " --json nominal_000.png");
  EXPECT_EQ(r.exit_code, 0);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["image"], "nominal_000.png");  // as given
  EXPECT_TRUE(out[0]["ok"].get<bool>()) << out[0].dump();
}

TEST_F(DetectCli, UnreadableImageIsReportedAndTheOthersStillRun) {
  const std::string img = (dir_ / "nominal_000.png").string();
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " --json /no/such.png " + img);
  EXPECT_NE(r.exit_code, 0);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0]["ok"].get<bool>());
  EXPECT_NE(out[0]["error"].get<std::string>().find("/no/such.png"), std::string::npos);
  EXPECT_TRUE(out[1]["ok"].get<bool>());
}

TEST_F(DetectCli, BadConfigFailsWithTheKeyInTheMessage) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ifstream src(kConfig);
  std::stringstream ss;
  ss << src.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("threshold: 60"), 13, "treshold: 60");
  std::ofstream(bad) << text;
  const std::string img = (dir_ / "nominal_000.png").string();
  FILE* p = popen((kBin + "/humanpt detect --config " + bad.string() + " " + img + " 2>&1").c_str(), "r");
  std::string all;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) all += buf;
  const int st = pclose(p);
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_NE(all.find("detector.treshold"), std::string::npos) << all;
  EXPECT_NE(all.find("bad.yaml"), std::string::npos) << all;
}

// ---- hostile images: bombs, corrupt files, glob characters, folders ----
namespace {

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xFF), char((v >> 8) & 0xFF), char(v & 0xFF)};
}

// A PNG whose IHDR (with a correct CRC) claims width x height, 8-bit grey, followed by a tiny IDAT and
// IEND: what an image bomb looks like until it is decoded.
void write_png_header(const fs::path& path, std::uint32_t width, std::uint32_t height) {
  auto chunk = [](const std::string& type, const std::string& data) {
    return be32(std::uint32_t(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string("\x08\x00\x00\x00\x00", 5);
  const std::string idat("\x78\x9c\x63\x00\x00\x00\x01\x00\x01", 9);  // zlib of one zero byte
  std::ofstream(path, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr)
                                        << chunk("IDAT", idat) << chunk("IEND", "");
}

CmdResult run_all(const std::string& cmd) {  // stdout and stderr together
  const humanpt::test::Shell r = humanpt::test::run_shell(cmd);
  return {r.code, r.out};
}

}  // namespace

// 65535x65535 made OpenCV throw out of imread (exit 3, no file named, the rest of the batch lost);
// 20000x20000 was decoded in full (471 MB, 4.3 s) before its size was refused. Both are refused from
// their header now, each names its file, and the next image is still processed.
TEST_F(DetectCli, ImageBombsAreRefusedFromTheirHeaderAndTheBatchGoesOn) {
  const fs::path huge = dir_ / "bomb_65535.png", big = dir_ / "bomb_20000.png";
  write_png_header(huge, 65535, 65535);
  write_png_header(big, 20000, 20000);
  const std::string good = (dir_ / "nominal_000.png").string();
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " --json " + huge.string() + " " +
                          big.string() + " " + good);
  EXPECT_EQ(r.exit_code, 1);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 3u) << r.out;
  EXPECT_EQ(out[0]["error"].get<std::string>(),
            huge.string() + ": image is 65535x65535 px (its header; not decoded), expected psvs.image_width x "
                            "image_height = 1280x1024 px");
  EXPECT_NE(out[1]["error"].get<std::string>().find(big.string() + ": image is 20000x20000 px (its header; not decoded)"),
            std::string::npos) << out[1].dump();
  EXPECT_TRUE(out[2]["ok"].get<bool>()) << out[2].dump();
}

TEST_F(DetectCli, CorruptImageIsNamedAndTheBatchGoesOn) {
  // The right size in the header, then garbage where the compressed pixels should be.
  const fs::path corrupt = dir_ / "corrupt.png";
  write_png_header(corrupt, 1280, 1024);
  const fs::path cut = dir_ / "cut.png";  // a real image cut in half
  {
    std::ifstream in(dir_ / "nominal_001.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const std::string good = (dir_ / "nominal_000.png").string();
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " --json " + corrupt.string() + " " +
                          cut.string() + " " + good);
  EXPECT_EQ(r.exit_code, 1);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 3u) << r.out;
  EXPECT_NE(out[0]["error"].get<std::string>().find(corrupt.string() + ": cannot"), std::string::npos) << out[0].dump();
  EXPECT_FALSE(out[0]["ok"].get<bool>());
  // A PNG cut in half may still decode (libpng fills the missing rows): either it is refused by name or
  // it is processed; it never stops the batch.
  if (!out[1]["error"].get<std::string>().empty() && !out[1]["ok"].get<bool>() && out[1]["blobs"].empty())
    EXPECT_NE(out[1]["error"].get<std::string>().find(cut.string()), std::string::npos) << out[1].dump();
  EXPECT_TRUE(out[2]["ok"].get<bool>()) << out[2].dump();
}

TEST_F(DetectCli, FileNameWithGlobCharactersIsTakenLiterally) {
  const fs::path odd = dir_ / "scan[1].png";
  fs::copy_file(dir_ / "nominal_000.png", odd, fs::copy_options::overwrite_existing);
  const CmdResult r = run(kBin + "/humanpt detect --config " + kConfig + " --json '" + odd.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 1u) << r.out;
  EXPECT_EQ(out[0]["image"], odd.string());
  EXPECT_TRUE(out[0]["ok"].get<bool>()) << out[0].dump();
  // A file name that does not exist is named as a missing image, not blamed on the config.
  const CmdResult missing = run_all(kBin + "/humanpt detect --config " + kConfig + " --json '" +
                                    (dir_ / "scan[2].png").string() + "'");
  EXPECT_EQ(missing.exit_code, 1) << missing.out;
  EXPECT_NE(missing.out.find("scan[2].png: cannot read image"), std::string::npos) << missing.out;
}

TEST_F(DetectCli, FolderExpandsToItsImages) {
  const fs::path folder = dir_ / "folder";
  fs::create_directories(folder);
  fs::copy_file(dir_ / "nominal_001.png", folder / "b.png", fs::copy_options::overwrite_existing);
  fs::copy_file(dir_ / "nominal_000.png", folder / "a.png", fs::copy_options::overwrite_existing);
  std::ofstream(folder / "notes.txt") << "not an image\n";
  const CmdResult r = run("cd " + dir_.string() + " && " + kBin + "/humanpt detect --config " + kConfig + " --json folder");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 2u) << r.out;
  EXPECT_EQ(out[0]["image"], "folder/a.png");
  EXPECT_EQ(out[1]["image"], "folder/b.png");
  EXPECT_TRUE(out[0]["ok"].get<bool>() && out[1]["ok"].get<bool>()) << r.out;
  fs::create_directories(dir_ / "empty");
  const CmdResult empty = run_all(kBin + "/humanpt detect --config " + kConfig + " " + (dir_ / "empty").string());
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.out.find("empty: folder contains no image files"), std::string::npos) << empty.out;
}
