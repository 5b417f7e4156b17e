// The live hand-eye calibration's board acquisition on the simulator (configs/sim_calibrate_handeye_board.yaml:
// the arm, sim_world:board rendering the board through the flange camera): the stations' corners against the
// renderer's geometry, a station whose view of the board is blocked refused with the reason while the others go
// on, the detectors' half-turn put back, and the `cell_calibration.board` section's refusals.
#include <humanpt/cell_calibration/board_run.hpp>

#include <humanpt/errors.hpp>
#include <humanpt/handeye/board_views.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/session/params.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace humanpt::cellcal {
namespace {

const std::string kConfig = std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_handeye_board.yaml";

// The shipped config's text with the plugins from the build tree, one piece replaced.
std::string board_text(const std::string& from = "", const std::string& to = "") {
  std::ifstream in(kConfig);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "plugins:\n";
  text.replace(text.find(key), key.size(), key + "  search_path: [" + std::string(HUMANPT_PLUGIN_DIR) + "]\n");
  if (!from.empty()) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("board_text: no '" + from + "' in the config");
    text.replace(at, from.size(), to);
  }
  return text;
}

// As a config named as the shipped file (so that the camera file resolves).
Config board_config(const std::string& from = "", const std::string& to = "") { return Config::from_string(board_text(from, to), kConfig); }

// The line (from 1) of the first line holding `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  return at == std::string::npos ? -1 : 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
}

const std::string kNoPitch = "kind: squares\n    cols: 7\n    rows: 5\n    square_mm: 20\n    pitch_mm: 30";

// A hand in front of the board: the frames of the listed grabs come out as a plain grey image.
class Blocked final : public ImageSource {
 public:
  Blocked(Owned<ImageSource> inner, std::vector<std::uint64_t> grabs) : inner_(std::move(inner)), grabs_(std::move(grabs)) {}
  GrabStatus grab(Frame& frame) override {
    const GrabStatus s = inner_->grab(frame);
    if (s == GrabStatus::Ok && std::find(grabs_.begin(), grabs_.end(), n_) != grabs_.end()) frame.image.setTo(120);
    ++n_;
    return s;
  }
  std::string last_error() const override { return inner_->last_error(); }
  SimulatedScene* simulated_scene() override { return inner_->simulated_scene(); }

 private:
  Owned<ImageSource> inner_;
  std::vector<std::uint64_t> grabs_;
  std::uint64_t n_ = 0;
};

TEST(BoardRun, AStationWithoutTheBoardIsRefusedAndTheOthersGoOn) {
  const Config c = board_config();
  SessionParts parts = make_board_parts(c);
  parts.source = Owned<ImageSource>(new Blocked(std::move(parts.source), {2}), [](ImageSource* p) { delete p; });
  RunOptions o;
  o.stations = 5;
  o.handle_signals = false;
  const BoardRun run = run_board_acquisition(c, std::move(parts), o);
  ASSERT_EQ(run.exit_code, 0) << run.refusal;
  EXPECT_TRUE(run.acquisition.robot_stopped);
  ASSERT_EQ(run.acquisition.captures.size(), 5u);
  ASSERT_EQ(run.observed.refused.size(), 1u);
  EXPECT_EQ(run.observed.refused[0].name, "station-3");
  EXPECT_NE(run.observed.refused[0].reason.find("board not found"), std::string::npos) << run.observed.refused[0].reason;
  ASSERT_EQ(run.observed.stations.size(), 4u);
  EXPECT_EQ(run.observed.station_index, (std::vector<int>{0, 1, 3, 4}));
  ASSERT_TRUE(run.truth_fTc);
  // Every corner of the others where the truth puts it: the flange pose the robot reported, the mount as built,
  // the board as the scene placed it, through the camera file's lens.
  const Pose wTb = from_state(c.section("image_source").require<StateVector>("board_pose")) * run.target.tTb();
  double worst_px = 0;
  for (const handeye::Station& s : run.observed.stations) {
    ASSERT_EQ(s.image_px.size(), 140u);
    const Pose cTb = (s.bTf * *run.truth_fTc).inverse() * wTb;
    for (std::size_t k = 0; k < s.image_px.size(); ++k) {
      const Vec3 q = cTb * s.target_mm[k];
      const cv::Point2d p = run.target.camera.project_normalised(q.x() / q.z(), q.y() / q.z());
      worst_px = std::max(worst_px, std::hypot(s.image_px[k].x() - p.x, s.image_px[k].y() - p.y));
    }
  }
  EXPECT_LT(worst_px, 0.3);  // the detector's error on the rendered board (median about 0.02 px)
  std::printf("[ figures ] 4 stations x 140 corners: worst %.3f px from the truth\n", worst_px);
}

// The PSVS through one light path (configs/sim_calibrate_handeye_psvs_board.yaml) with the wrong path covered:
// every frame moved right by what the left view adds (the disparity at the working distance and u0L - u0R),
// as the left virtual camera would see the board. Each station is refused, naming the path to cover; and with
// no cap at all (both views superimposed) too.
// With `both`, the two views superimposed, as with no cap at all (the complex image: each view at half light).
class ShiftedRight final : public ImageSource {
 public:
  ShiftedRight(Owned<ImageSource> inner, int px, bool both = false) : inner_(std::move(inner)), px_(px), both_(both) {}
  GrabStatus grab(Frame& frame) override {
    const GrabStatus s = inner_->grab(frame);
    if (s != GrabStatus::Ok) return s;
    cv::Mat moved(frame.image.size(), frame.image.type(), cv::Scalar(110));
    frame.image(cv::Rect(0, 0, frame.image.cols - px_, frame.image.rows)).copyTo(moved(cv::Rect(px_, 0, frame.image.cols - px_, frame.image.rows)));
    if (both_) cv::addWeighted(frame.image, 0.5, moved, 0.5, 0, moved);
    frame.image = moved;
    return s;
  }
  std::string last_error() const override { return inner_->last_error(); }
  SimulatedScene* simulated_scene() override { return inner_->simulated_scene(); }

 private:
  Owned<ImageSource> inner_;
  int px_;
  bool both_;
};

TEST(BoardRun, ThePsvsBoardSeenThroughTheWrongLightPathIsRefusedNamingIt) {
  const std::string file = std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_handeye_psvs_board.yaml";
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("plugins:\n"), 9, "plugins:\n  search_path: [" + std::string(HUMANPT_PLUGIN_DIR) + "]\n");
  const Config c = Config::from_string(text, file);
  const PsvsModel model(PsvsParams::from_config(c.section("psvs")));
  const double z = c.section("cell_calibration").child("stations").require<double>("dz_mm");
  const int shift = int(std::lround(model.disparity_at_depth_px(z) + model.params().u0L - model.params().u0R));
  EXPECT_GT(shift, 200);
  RunOptions o;
  o.stations = 4;
  o.handle_signals = false;
  {
    // The right path open, as it should be: every station kept.
    const BoardRun run = run_board_acquisition(c, make_board_parts(c), o);
    ASSERT_EQ(run.exit_code, 0) << run.refusal;
    EXPECT_EQ(run.observed.stations.size(), 4u);
    for (const auto& r : run.observed.refused) ADD_FAILURE() << r.name << ": " << r.reason;
  }
  SessionParts parts = make_board_parts(c);
  parts.source = Owned<ImageSource>(new ShiftedRight(std::move(parts.source), shift), [](ImageSource* p) { delete p; });
  const BoardRun run = run_board_acquisition(c, std::move(parts), o);
  ASSERT_EQ(run.exit_code, 0) << run.refusal;
  EXPECT_TRUE(run.acquisition.robot_stopped);
  EXPECT_TRUE(run.observed.stations.empty());
  ASSERT_EQ(run.observed.refused.size(), 4u);
  int named = 0;
  for (const auto& r : run.observed.refused) {
    std::printf("  %s: %s\n", r.name.c_str(), r.reason.c_str());
    named += r.reason.find("cover the left light path, not the right") != std::string::npos ||
             r.reason.find("is the left one covered?") != std::string::npos;
  }
  EXPECT_EQ(named, 4);
  int seen_left = 0;
  for (const auto& r : run.observed.refused) seen_left += r.reason.find("seen through the left light path") != std::string::npos;
  EXPECT_GE(seen_left, 1);  // a board found whole, where the left view puts it
  // No cap: two boards in every frame. Nothing is taken for the right view's board.
  SessionParts open = make_board_parts(c);
  open.source = Owned<ImageSource>(new ShiftedRight(std::move(open.source), shift, true), [](ImageSource* p) { delete p; });
  const BoardRun both = run_board_acquisition(c, std::move(open), o);
  ASSERT_EQ(both.exit_code, 0) << both.refusal;
  for (const auto& r : both.observed.refused) {
    std::printf("  no cap, %s: %s\n", r.name.c_str(), r.reason.c_str());
    EXPECT_NE(r.reason.find("is the left one covered?"), std::string::npos) << r.reason;
  }
  EXPECT_TRUE(both.observed.stations.empty());
  EXPECT_EQ(both.observed.refused.size(), 4u);
}

TEST(BoardRun, TwoFramesAStationAreAveragedAndOneWithoutTheBoardIsLeftOut) {
  // frames: 2; the second frame of station 2 blocked: the station keeps its first frame, nothing is refused.
  const Config c = board_config("  frames: 1", "  frames: 2");
  SessionParts parts = make_board_parts(c);
  parts.source = Owned<ImageSource>(new Blocked(std::move(parts.source), {3}), [](ImageSource* p) { delete p; });
  RunOptions o;
  o.stations = 3;
  o.handle_signals = false;
  const BoardRun run = run_board_acquisition(c, std::move(parts), o);
  ASSERT_EQ(run.exit_code, 0) << run.refusal;
  ASSERT_EQ(run.acquisition.captures.size(), 3u);
  for (const StationCapture& s : run.acquisition.captures) EXPECT_EQ(s.frames.size(), 2u);
  EXPECT_TRUE(run.observed.refused.empty());
  ASSERT_EQ(run.observed.stations.size(), 3u);
  // Each station's corners against its first frame's own detection: the average of two noisy frames (stations 1
  // and 3) differs from it by about the noise, the blocked station's is its first frame's.
  const BoardTarget& t = run.target;
  for (std::size_t i = 0; i < 3; ++i) {
    const calib::BoardDetection d = handeye::detect_board_through_lens(run.acquisition.captures[i].frames[0].image, t.board, t.camera);
    ASSERT_TRUE(d.found);
    double largest = 0;
    for (std::size_t k = 0; k < d.image_px.size(); ++k)
      largest = std::max(largest, (run.observed.stations[i].image_px[k] - Vec2(d.image_px[k].x, d.image_px[k].y)).norm());
    if (i == 1) EXPECT_EQ(largest, 0.0);
    else EXPECT_GT(largest, 1e-4) << "the second frame (its own noise) was averaged in";
    EXPECT_LT(largest, 0.2);
  }
}

// The nominal board pose turned by `deg` about the board's normal: the detections, read with it, come out in the
// correspondingly turned order (what the detectors' ambiguity gives), and board_stations must put each corner
// where the turned nominal pose says it is: the corner the true order has at k goes to the nominal's inverse turn.
void expect_turned_order(const Config& c, double deg, std::size_t turn_index) {
  RunOptions o;
  o.stations = 3;
  o.handle_signals = false;
  const BoardRun run = run_board_acquisition(c, o);
  ASSERT_EQ(run.exit_code, 0) << run.refusal;
  ASSERT_EQ(run.observed.stations.size(), 3u);
  EXPECT_EQ(run.observed.turned, 0);  // the nominal pose right: the board's own order
  Pose turn = Pose::Identity();
  turn.linear() = rotation_from_vector(Vec3(0, 0, deg2rad(deg)));
  const BoardStations turned = board_stations(run.acquisition, run.target, run.wTt_nominal * turn, run.fTc_nominal);
  ASSERT_EQ(turned.stations.size(), 3u);
  EXPECT_EQ(turned.turned, 3);
  const std::vector<std::vector<int>> turns = run.target.turns();
  ASSERT_GT(turns.size(), turn_index);
  const std::vector<int>& m = turns[turn_index];
  std::vector<int> inverse(m.size());
  for (std::size_t k = 0; k < m.size(); ++k) inverse[std::size_t(m[k])] = int(k);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < m.size(); ++k)
      ASSERT_LT((turned.stations[i].image_px[std::size_t(inverse[k])] - run.observed.stations[i].image_px[k]).norm(), 1e-9) << i << " " << k;
}

TEST(BoardRun, AHalfTurnedDetectionIsPutBackInTheBoardsOrder) { expect_turned_order(board_config(), 180, 0); }

TEST(BoardRun, AQuarterTurnedDetectionOfASquarePatternIsPutBack) {
  // 5 x 5 squares: the pattern is its own quarter turn (turns: 180, 90, 270 deg).
  expect_turned_order(board_config("cols: 7\n    rows: 5", "cols: 5\n    rows: 5"), 90, 1);
}

TEST(BoardRun, TurnsArePermutationsThatTurnThePatternOntoItself) {
  const struct {
    const char* kind;
    int cols, rows;
    std::size_t turns;
  } cases[] = {{"squares", 7, 5, 1}, {"squares", 5, 5, 3}, {"chessboard", 9, 6, 1}, {"chessboard", 7, 7, 3}, {"circles", 6, 5, 1}};
  for (const auto& k : cases) {
    const std::string word = k.kind;
    const std::string size = "\n    cols: " + std::to_string(k.cols) + "\n    rows: " + std::to_string(k.rows) + "\n    square_mm: 20";
    const BoardTarget t = *BoardTarget::from_config(
        word == "squares" ? board_config(kNoPitch, "kind: squares" + size + "\n    pitch_mm: 30") : board_config(kNoPitch, "kind: " + word + size));
    const std::vector<Vec3> p = t.points_b_mm();
    const Vec3 centre = -t.tTb().translation();
    const auto turns = t.turns();
    ASSERT_EQ(turns.size(), k.turns) << word << " " << k.cols << " x " << k.rows;
    for (std::size_t n = 0; n < turns.size(); ++n) {
      const double deg = n == 0 ? 180 : n == 1 ? 90 : 270;
      const Mat3 R = rotation_from_vector(Vec3(0, 0, deg2rad(deg)));
      std::vector<int> sorted = turns[n];
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t j = 0; j < sorted.size(); ++j) ASSERT_EQ(sorted[j], int(j)) << word << ": not a permutation";
      for (std::size_t j = 0; j < p.size(); ++j)
        EXPECT_LT((centre + R * (p[j] - centre) - p[std::size_t(turns[n][j])]).norm(), 1e-9) << word << " " << deg << " " << j;
    }
  }
  // The half turn by index (the detectors' reversed order): for a grid, point k goes to N - 1 - k.
  const BoardTarget chess = *BoardTarget::from_config(board_config(kNoPitch, "kind: chessboard\n    cols: 9\n    rows: 6\n    square_mm: 23.6"));
  const auto half = chess.turns().at(0);
  for (std::size_t k = 0; k < half.size(); ++k) EXPECT_EQ(half[k], int(half.size() - 1 - k));
}

struct BadBoard {
  const char* from;
  const char* to;
  const char* key;
  const char* expected;
};

TEST(BoardConfig, BadValuesAreRefusedWithTheLineKeyAndWhatWasExpected) {
  const BadBoard cases[] = {
      {"cols: 7", "cols: 0", "cell_calibration.board.cols", "expected an integer in [1, 200]"},
      {"kind: squares", "kind: checkers", "cell_calibration.board.kind", "chessboard"},
      {"pitch_mm: 30", "pitch_mm: 15", "cell_calibration.board.pitch_mm", "larger than square_mm"},
      {"square_mm: 20", "square_mm: -2", "cell_calibration.board.square_mm", "expected"},
      {"camera: sim_board_camera.yaml", "camera: no_such_camera.yaml", "cell_calibration.board.camera", "no_such_camera.yaml"},
  };
  for (const BadBoard& b : cases) {
    const std::string text = board_text(b.from, b.to);
    try {
      BoardTarget::from_config(Config::from_string(text, kConfig));
      ADD_FAILURE() << b.to << ": accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(kConfig + ":" + std::to_string(line_of(text, b.to)) + ": " + b.key + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(b.expected), std::string::npos) << what;
    }
  }
  try {
    BoardTarget::from_config(board_config("    pitch_mm: 30", "    pitch_mm: 30\n    colour: red"));
    ADD_FAILURE() << "an unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
  }
  // A chessboard has no pitch; a square grid needs one.
  try {
    BoardTarget::from_config(board_config("kind: squares", "kind: chessboard"));
    ADD_FAILURE() << "a chessboard with a pitch accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cell_calibration.board.pitch_mm: only a square grid"), std::string::npos) << e.what();
  }
  try {
    BoardTarget::from_config(board_config("\n    pitch_mm: 30", ""));
    ADD_FAILURE() << "a square grid without a pitch accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pitch_mm"), std::string::npos) << e.what();
  }
}

TEST(BoardConfig, CalibrateCellRefusesABoardConfig) {
  const std::string text = board_text();
  try {
    run_calibration(Config::from_string(text, kConfig));
    ADD_FAILURE() << "calibrate-cell took a board";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(kConfig + ":" + std::to_string(line_of(text, "kind: squares")) + ": cell_calibration.board: calibrate-cell and check-cell observe the TOB"),
              std::string::npos) << what;
  }
}

TEST(BoardConfig, TheSimulatedBoardNeedsItsPoseAndAcceptsNoOtherKey) {
  for (const auto& [from, to, expect] : std::vector<std::array<std::string, 3>>{
           {"  board_pose: [236.132, 1248.772, 85.284, -2.598, -0.883, -94.535]   # the board's centre as built, in W\n", "",
            "image_source.board_pose: missing required key"},
           {"  noise_sigma: 2.0", "  noise_sigma: 2.0\n  exposure: 3", "exposure"},
           {"  blur_sigma_px: 0.8", "  blur_sigma_px: -1", "image_source.blur_sigma_px"}}) {
    try {
      make_board_parts(board_config(from, to));
      ADD_FAILURE() << to << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace humanpt::cellcal
