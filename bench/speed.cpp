// Speed of the detector against what a user could assemble from OpenCV and ViSP, on the same rendered
// complex images, in one process (machines here are shared: compare within a run).
#include "../core/camera_calibration/tests/board_scenes.hpp"  // rendered boards (test helpers)

#include <humanpt/camera_calibration/square_grid.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImageConvert.h>

#include <cstring>
#include <map>

using namespace humanpt;

namespace {

struct Setup {
  PsvsModel model;
  TobLayout layout;
  cv::Mat image;
  Detection truth_detection;
  std::vector<Vec2> true_centres_px;  ///< projected disc centres, both views (the renderer's truth)
  std::vector<cv::Mat> noisy_frames;  ///< the same scene with fresh noise: precision over many frames
};

constexpr int kNoisyFrames = 30;

// Mean distance from each centre to the nearest true centre, px: what a speed comparison must not hide.
double centre_error_px(const std::vector<Vec2>& centres, const std::vector<Vec2>& truth) {
  double sum = 0;
  for (const Vec2& c : centres) {
    double best = 1e18;
    for (const Vec2& t : truth) best = std::min(best, (c - t).norm());
    sum += best;
  }
  return centres.empty() ? NAN : sum / static_cast<double>(centres.size());
}

// Spread of each centre over frames of fresh noise (2D SD about its own mean, RMS over the blobs),
// px: one frame's error (centre_error_px) is mostly that frame's noise and hides what a method gains,
// and the truth here is the projected disc centre, which a tilted disc's image-ellipse centre (what
// any centroid finds, and the pose model expects) is not.
template <class Measure>
double centre_sd_px(const std::vector<cv::Mat>& frames, const std::vector<Vec2>& truth, Measure measure) {
  std::vector<std::vector<Vec2>> per_blob(truth.size());
  for (const cv::Mat& f : frames)
    for (const Vec2& c : measure(f)) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < truth.size(); ++k)
        if ((c - truth[k]).squaredNorm() < (c - truth[best]).squaredNorm()) best = k;
      per_blob[best].push_back(c);
    }
  double sum = 0;
  int blobs = 0;
  for (const auto& v : per_blob) {
    if (v.size() < 2) continue;
    Vec2 mean(0, 0);
    for (const Vec2& c : v) mean += c / double(v.size());
    double ss = 0;
    for (const Vec2& c : v) ss += (c - mean).squaredNorm();
    sum += ss / double(v.size() - 1), ++blobs;
  }
  return blobs ? std::sqrt(sum / blobs) : NAN;
}

PsvsParams params_for(int width) {
  PsvsParams p;
  if (width == 640) {  // the same optics on a half-resolution sensor
    p.image_width = 640, p.image_height = 480;
    p.au = p.av = 700;
    p.u0R = 318.1, p.v0R = 254.5, p.u0L = 322.9, p.v0L = 255.7;
  }
  return p;
}

DetectorParams detector_params(bool tracking, CentreMethod centre = CentreMethod::Mean,
                               ThresholdMode mode = ThresholdMode::Fixed) {
  DetectorParams d;
  d.threshold = 60;
  d.threshold_mode = mode;
  d.tracking = tracking;
  d.centre = centre;
  return d;
}

const Setup& setup(int width) {
  static std::map<int, Setup> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  Setup s{PsvsModel(params_for(width)), TobLayout{}, cv::Mat(), Detection{}, {}};
  const Scene scene = make_scene(SceneCondition::Nominal, s.model, s.layout, RenderOptions{}, 99, 0);
  for (const DiscTruth& t : PsvsRenderer(s.model, scene.render).render(scene.discs, s.image, 0))
    s.true_centres_px.push_back(t.centre_px.right), s.true_centres_px.push_back(t.centre_px.left);
  for (int f = 1; f <= kNoisyFrames; ++f) {
    cv::Mat frame;
    PsvsRenderer(s.model, scene.render).render(scene.discs, frame, static_cast<std::uint64_t>(f));
    s.noisy_frames.push_back(frame);
  }
  TobDetector det(s.model, s.layout, detector_params(false));
  s.truth_detection = det.detect(s.image);
  if (!s.truth_detection.complete()) std::fprintf(stderr, "warning: %dpx scene not detected\n", width);
  return cache.emplace(width, std::move(s)).first->second;
}

void BM_Memcpy(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  cv::Mat dst(s.image.size(), CV_8UC1);
  for (auto _ : st) {
    std::memcpy(dst.data, s.image.data, s.image.total());
    benchmark::ClobberMemory();
  }
}

void BM_CvThresholdConnectedComponents(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  cv::Mat bin, labels, stats, centroids;
  for (auto _ : st) {
    cv::threshold(s.image, bin, 60, 255, cv::THRESH_BINARY);
    const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S, cv::CCL_GRANA);
    benchmark::DoNotOptimize(n);
  }
}

void BM_CvThresholdFindContoursMoments(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  cv::Mat bin;
  std::vector<std::vector<cv::Point>> contours;
  for (auto _ : st) {
    cv::threshold(s.image, bin, 60, 255, cv::THRESH_BINARY);
    cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    double sx = 0;
    for (const auto& c : contours) {
      const cv::Moments m = cv::moments(c);
      if (m.m00 > 0) sx += m.m10 / m.m00;
    }
    benchmark::DoNotOptimize(sx);
  }
}

// The full-frame search with each blob centre method and threshold mode.
void full_frame(benchmark::State& st, CentreMethod centre, ThresholdMode mode) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  Segmenter seg(detector_params(false, centre, mode), automatic_cross_px(s.model.params().au, 3.5, 1500, 100, 60));
  std::vector<Blob> blobs;
  for (auto _ : st) {
    seg.segment(s.image, blobs);
    benchmark::DoNotOptimize(blobs.data());
  }
  st.counters["blobs"] = static_cast<double>(blobs.size());
}

void BM_OursFullFrameDiscFit(benchmark::State& st) { full_frame(st, CentreMethod::DiscFit, ThresholdMode::Fixed); }
void BM_OursFullFrameMean(benchmark::State& st) { full_frame(st, CentreMethod::Mean, ThresholdMode::Fixed); }
void BM_OursFullFrameMeanAdaptive(benchmark::State& st) { full_frame(st, CentreMethod::Mean, ThresholdMode::Adaptive); }

// Tracking with each blob centre method: the disc fit and the grey-weighted mean.
void tracking(benchmark::State& st, CentreMethod centre, ThresholdMode mode) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  TobDetector det(s.model, s.layout, detector_params(true, centre, mode));
  det.detect(s.image);
  int tracked = 0, n = 0;
  std::vector<Vec2> centres;
  for (auto _ : st) {
    const Detection d = det.detect(s.image);
    tracked += d.used_tracking, ++n;
    benchmark::DoNotOptimize(d.pairs.data());
    if (centres.empty())
      for (const Blob& b : d.blobs) centres.push_back(b.centre_px);
  }
  st.counters["tracked_fraction"] = n ? double(tracked) / n : 0;
  st.counters["centre_err_px"] = centre_error_px(centres, s.true_centres_px);
  st.counters["centre_sd_px"] = centre_sd_px(s.noisy_frames, s.true_centres_px, [&](const cv::Mat& f) {
    std::vector<Vec2> c;
    for (const Blob& b : det.detect(f).blobs) c.push_back(b.centre_px);
    return c;
  });
}

void BM_OursTrackingDiscFit(benchmark::State& st) { tracking(st, CentreMethod::DiscFit, ThresholdMode::Fixed); }
void BM_OursTrackingMean(benchmark::State& st) { tracking(st, CentreMethod::Mean, ThresholdMode::Fixed); }
void BM_OursTrackingMeanAdaptive(benchmark::State& st) { tracking(st, CentreMethod::Mean, ThresholdMode::Adaptive); }

void BM_VispDot2TrackSixDots(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  vpImage<unsigned char> I;
  vpImageConvert::convert(s.image, I);
  std::vector<vpDot2> dots(6);
  const auto& d = s.truth_detection;
  for (std::size_t i = 0; i < 6 && i < d.blobs.size(); ++i) {
    dots[i].setGraphics(false);
    dots[i].setComputeMoments(false);
    dots[i].initTracking(I, vpImagePoint(d.blobs[i].centre_px.y(), d.blobs[i].centre_px.x()));
  }
  for (auto _ : st) {
    for (auto& dot : dots) dot.track(I);
    benchmark::DoNotOptimize(dots.data());
  }
  std::vector<Vec2> centres;
  for (const auto& dot : dots) centres.emplace_back(dot.getCog().get_u(), dot.getCog().get_v());
  st.counters["centre_err_px"] = centre_error_px(centres, s.true_centres_px);
  st.counters["centre_sd_px"] = centre_sd_px(s.noisy_frames, s.true_centres_px, [&](const cv::Mat& f) {
    vpImage<unsigned char> J;
    vpImageConvert::convert(f, J);
    std::vector<Vec2> c;
    for (auto& dot : dots) {
      dot.track(J);
      c.emplace_back(dot.getCog().get_u(), dot.getCog().get_v());
    }
    return c;
  });
}

void BM_OursChainDetectPairTriangulatePose(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  TobDetector det(s.model, s.layout, detector_params(false));
  RigidFitEstimator pose(s.model, s.layout, PoseParams{});
  for (auto _ : st) {
    const Detection d = det.detect(s.image);
    const PoseResult p = pose.estimate(d);
    benchmark::DoNotOptimize(p.cTg);
  }
}

void BM_OursChainTrackingPose(benchmark::State& st) {
  const auto& s = setup(static_cast<int>(st.range(0)));
  TobDetector det(s.model, s.layout, detector_params(true));
  RigidFitEstimator pose(s.model, s.layout, PoseParams{});
  for (auto _ : st) {
    const Detection d = det.detect(s.image);
    const PoseResult p = pose.estimate(d);
    benchmark::DoNotOptimize(p.cTg);
  }
}

// Calibration boards (issue: the paper's square-grid detector at least 2x faster than findChessboardCornersSB
// on a chessboard of the same size and corner count): 800 x 600, tilted 35 deg, 140 corners each (7 x 5
// squares of four corners; a 14 x 10 inner-corner chessboard), blur 0.8 px, noise sigma 2. Each case checks
// that the board was found, so a fast failure cannot pass for speed.
struct Boards {
  cv::Mat squares, chess;
};
const Boards& boards() {
  static const Boards b = [] {
    using namespace humanpt::calib;
    using namespace humanpt::calib::testing;
    BoardSpec sq, cb;
    sq.kind = BoardKind::squares, sq.cols = 7, sq.rows = 5, sq.square_mm = 20, sq.pitch_mm = 30;
    cb.kind = BoardKind::chessboard, cb.cols = 14, cb.rows = 10, cb.square_mm = 15;
    BoardRenderOptions ro;
    ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.background_grey = 110;
    const BoardCamera cam = test_camera();
    const BoardPattern sp = pattern_of(sq), cp = pattern_of(cb);
    return Boards{render_board(sp, cam, board_pose(sp, Vec3(0, 0, 520), 35, 30, 5), ro).image,
                  render_board(cp, cam, board_pose(cp, Vec3(0, 0, 520), 35, 30, 5), ro).image};
  }();
  return b;
}

void BM_BoardSquareGridPaper(benchmark::State& st) {
  calib::SquareGridOptions so;
  so.cols = 7, so.rows = 5, so.pitch_over_side = 1.5;
  for (auto _ : st)
    if (!calib::detect_square_grid(boards().squares, so).found) st.SkipWithError("square grid not found");
}
// The same without step 5's fit of each edge line on the pixels (the detector before session 10): the
// baseline of that fit's cost, in the same run.
void BM_BoardSquareGridPaperProfileLines(benchmark::State& st) {
  calib::SquareGridOptions so;
  so.cols = 7, so.rows = 5, so.pitch_over_side = 1.5, so.pixel_edge_fit = false;
  for (auto _ : st)
    if (!calib::detect_square_grid(boards().squares, so).found) st.SkipWithError("square grid not found");
}
void BM_BoardFindChessboardCornersSB(benchmark::State& st) {
  std::vector<cv::Point2f> pts;
  for (auto _ : st)
    if (!cv::findChessboardCornersSB(boards().chess, {14, 10}, pts, 0)) st.SkipWithError("chessboard not found");
}
void BM_BoardFindChessboardCornersSubPix(benchmark::State& st) {
  std::vector<cv::Point2f> pts;
  for (auto _ : st) {
    if (!cv::findChessboardCorners(boards().chess, {14, 10}, pts,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
      st.SkipWithError("chessboard not found");
    cv::cornerSubPix(boards().chess, pts, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001});
  }
}

}  // namespace

BENCHMARK(BM_BoardSquareGridPaper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoardSquareGridPaperProfileLines)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoardFindChessboardCornersSB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoardFindChessboardCornersSubPix)->Unit(benchmark::kMillisecond);

#define SIZES ->Arg(1280)->Arg(640)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Memcpy) SIZES;
BENCHMARK(BM_CvThresholdConnectedComponents) SIZES;
BENCHMARK(BM_CvThresholdFindContoursMoments) SIZES;
BENCHMARK(BM_OursFullFrameDiscFit) SIZES;
BENCHMARK(BM_OursFullFrameMean) SIZES;
BENCHMARK(BM_OursFullFrameMeanAdaptive) SIZES;
BENCHMARK(BM_OursTrackingDiscFit) SIZES;
BENCHMARK(BM_OursTrackingMean) SIZES;
BENCHMARK(BM_OursTrackingMeanAdaptive) SIZES;
BENCHMARK(BM_VispDot2TrackSixDots) SIZES;
BENCHMARK(BM_OursChainDetectPairTriangulatePose) SIZES;
BENCHMARK(BM_OursChainTrackingPose) SIZES;
BENCHMARK_MAIN();
