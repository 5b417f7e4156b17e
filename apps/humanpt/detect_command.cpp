// humanpt detect: complex images -> blobs, pairs, 3D points and ^C T_G, one line per image. The images
// are the files given on the command line or, without files, the config's image source (a camera, a
// video, synthetic frames), read until it ends, --frames N or Ctrl-C.
#include "commands.hpp"
#include "image_args.hpp"

#include <humanpt/config.hpp>
#include <humanpt/image_files.hpp>
#include <humanpt/log.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/session/safety.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace humanpt::cli {
namespace {

struct DetectOptions {
  std::string config;
  bool json = false;
  bool track = false;
  std::uint64_t frames = 0;  // 0: all
  std::vector<std::string> images;
};

nlohmann::json vec(const Vec2& v) { return {v.x(), v.y()}; }
nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

// The command line's images: a folder stands for its images (sorted, not recursive), anything else is
// one file, taken literally (the shell has expanded patterns already: "scan[1].png" is a file name).
// @throws InputError for a folder without images.
std::vector<std::string> expand_images(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const auto& g : given) {
    std::error_code ec;
    if (!std::filesystem::is_directory(g, ec)) {
      out.push_back(g);
      continue;
    }
    const std::vector<std::string> names = image_files_in(g);
    if (names.empty()) throw InputError(g + ": folder contains no image files (" + image_extensions_text() + ")");
    for (const auto& n : names) out.push_back((std::filesystem::path(g) / n).string());
  }
  return out;
}

// The same config, with the image source reading exactly the files given on the command line.
Config files_config(const Config& base, const std::vector<std::string>& images) {
  YAML::Node root = YAML::Clone(base.root().yaml());
  YAML::Node section(YAML::NodeType::Map);
  const YAML::Node old = root["image_source"];
  if (old && old.IsMap() && old["bit_shift"]) section["bit_shift"] = old["bit_shift"];
  // Command-line paths are relative to the working directory, not to the config file.
  for (const auto& i : images) section["files"].push_back(std::filesystem::absolute(i).lexically_normal().string());
  root["image_source"] = section;
  // The files component reads them, whatever source the config names (a camera config works too).
  root["plugins"]["image_source"] = "psvs_camera:files";
  YAML::Emitter out;
  out << root;
  // Keep the file name so that errors and relative paths refer to the user's config.
  return Config::from_string(out.c_str(), base.file());
}

namespace {

nlohmann::json result_json(const std::string& image, const Detection* det, const PoseResult* pose,
                           const std::string& error) {
  nlohmann::json j;
  j["image"] = image;
  j["ok"] = pose && pose->ok;
  j["n_sources"] = det ? det->pairs.size() : 0;
  j["blobs"] = nlohmann::json::array();
  j["pairs"] = nlohmann::json::array();
  j["points_mm"] = nlohmann::json::object();
  j["G_mm"] = nullptr;
  j["ypr_deg"] = nullptr;
  j["cTg"] = nullptr;
  if (det) {
    for (const auto& b : det->blobs) j["blobs"].push_back(vec(b.centre_px));
    const auto& pairs = pose ? pose->pairs : det->pairs;
    int unknown = 0;
    for (const auto& p : pairs) {
      j["pairs"].push_back({{"label", to_string(p.label)}, {"right", vec(p.right_px)}, {"left", vec(p.left_px)}});
      const std::string key = p.label == SourceLabel::Unknown ? "?" + std::to_string(unknown++) : to_string(p.label);
      j["points_mm"][key] = vec(p.point_mm);
    }
  }
  if (pose && pose->ok) {
    j["G_mm"] = vec(Vec3(pose->cTg.translation()));
    const StateVector st = to_state(pose->cTg);
    j["ypr_deg"] = {st.yaw_deg, st.pitch_deg, st.roll_deg};  // of ^C T_G, R = Rz(yaw) Ry(pitch) Rx(roll)
    nlohmann::json m = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < 4; ++c) row.push_back(pose->cTg.matrix()(r, c));
      m.push_back(row);
    }
    j["cTg"] = m;
  }
  j["error"] = error;
  return j;
}

// Fixed-width columns first, the image name last: a long name cannot push the numbers out of line.
void print_header() {
  std::printf("%-3s %3s  %9s %9s %9s  %8s %8s %8s  %s\n", "ok", "src", "Gx_mm", "Gy_mm", "Gz_mm", "yaw_deg",
              "pitch_deg", "roll_deg", "image");
}

void print_row(const nlohmann::json& j) {
  const bool ok = j["ok"].get<bool>();
  std::printf("%-3s %3d  ", ok ? "ok" : "-", j["n_sources"].get<int>());
  if (ok) {
    const auto& g = j["G_mm"];
    const auto& a = j["ypr_deg"];
    std::printf("%9.3f %9.3f %9.3f  %8.3f %8.3f %8.3f  ", g[0].get<double>(), g[1].get<double>(), g[2].get<double>(),
                a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  } else {
    std::printf("%9s %9s %9s  %8s %8s %8s  ", "-", "-", "-", "-", "-", "-");
  }
  std::printf("%s", j["image"].get<std::string>().c_str());
  if (!j["error"].get<std::string>().empty()) std::printf("  (%s)", j["error"].get<std::string>().c_str());
  std::printf("\n");
}

// The config's own image source: frames until the source ends, --frames or a signal.
int detect_stream(const DetectOptions& o, const Config& config) {
  const PluginSet plugins(config);
  auto detector = plugins.feature_detector();
  auto estimator = plugins.pose_estimator();
  Owned<ImageSource> source = plugins.image_source();  // a camera that cannot be opened throws, naming it
  const SignalScope signals;
  if (!o.json) print_header();
  int errors = 0;
  std::uint64_t n = 0;
  for (; o.frames == 0 || n < o.frames; ++n) {
    if (SignalScope::received()) break;
    Frame frame;
    const GrabStatus st = source->grab(frame);
    if (st == GrabStatus::EndOfStream) break;
    const std::string name = frame.name.empty() ? "frame " + std::to_string(n) : frame.name + " #" + std::to_string(frame.index);
    nlohmann::json j;
    if (st == GrabStatus::Error) {
      ++errors;
      j = result_json("frame " + std::to_string(n), nullptr, nullptr, source->last_error());
      logging::error("humanpt detect: " + source->last_error());
    } else {
      if (!o.track) detector->reset_tracking();
      const Detection det = detector->detect(frame.image);
      const PoseResult pose = estimator->estimate(det);
      j = result_json(name, &det, &pose, pose.ok ? "" : (det.error.empty() ? pose.error : det.error));
    }
    if (o.json) std::cout << j.dump() << "\n" << std::flush;
    else print_row(j), std::fflush(stdout);
  }
  if (const int sig = SignalScope::received()) {
    logging::warn("humanpt detect: stopped by " + SignalScope::name(sig) + " after " + std::to_string(n) + " frames");
    return 128 + sig;
  }
  return errors ? 1 : 0;
}

int run_detect(const DetectOptions& o) {
  const Config config = Config::load(o.config);
  if (o.images.empty()) return detect_stream(o, config);
  std::vector<std::string> images;
  try {
    images = expand_images(o.images);
  } catch (const InputError& e) {
    logging::error(std::string("humanpt detect: ") + e.what());
    return 1;
  }
  if (o.frames > 0 && images.size() > o.frames) images.resize(o.frames);
  // A missing file is reported here, in its place: handed to the source, a name with glob characters
  // would be tried as a pattern and blamed on the config.
  std::vector<bool> present(images.size());
  std::vector<std::string> readable;
  for (std::size_t i = 0; i < images.size(); ++i) {
    std::error_code ec;
    present[i] = std::filesystem::exists(images[i], ec);
    if (present[i]) readable.push_back(images[i]);
  }
  const Config files = files_config(config, readable.empty() ? images : readable);
  const PluginSet plugins(files);
  auto detector = plugins.feature_detector();
  auto estimator = plugins.pose_estimator();
  Owned<ImageSource> source;
  if (!readable.empty()) source = plugins.image_source();
  if (!o.json) print_header();
  int failed_inputs = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    Frame frame;
    nlohmann::json j;
    // Each image on its own: whatever goes wrong with one is reported with its name, the batch goes on.
    std::string why;
    try {
      if (!present[i]) throw InputError("cannot read image (missing or not an image)");
      const GrabStatus st = source->grab(frame);
      if (st != GrabStatus::Ok) {
        why = st == GrabStatus::Error ? source->last_error() : images[i] + ": image source ended early";
      } else {
        if (!o.track) detector->reset_tracking();
        const Detection det = detector->detect(frame.image);
        const PoseResult pose = estimator->estimate(det);
        const std::string err = pose.ok ? "" : (det.error.empty() ? pose.error : det.error);
        j = result_json(images[i], &det, &pose, err);
      }
    } catch (const std::exception& e) {
      why = images[i] + ": " + e.what();
    }
    if (!why.empty()) {
      ++failed_inputs;
      j = result_json(images[i], nullptr, nullptr, why);
      logging::error("humanpt detect: " + why);
    }
    if (o.json) std::cout << j.dump() << "\n" << std::flush;
    else print_row(j);
  }
  return failed_inputs ? 1 : 0;
}

}  // namespace

void add_detect_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Find the TOB in complex images: blobs, pairs, points, ^C T_G");
  cmd->add_option("--config", opts->config, "YAML config (psvs, tob, detector, pose, plugins)")->required();
  cmd->add_flag("--json", opts->json, "one JSON object per line instead of a table");
  cmd->add_flag("--track", opts->track, "treat the images as a sequence (tracking mode between frames)");
  cmd->add_option("--frames", opts->frames, "stop after N images or frames (0: all; a camera: until Ctrl-C)");
  cmd->add_option("images", opts->images,
                  "complex image files or folders of them (8-bit grey; colour is converted); none: the config's "
                  "image_source (camera, video, synthetic, files)");
  cmd->callback([opts, &exit_code] { exit_code = run_detect(*opts); });
}

}  // namespace humanpt::cli
