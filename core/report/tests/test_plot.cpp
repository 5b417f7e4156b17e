#include <humanpt/report/plot.hpp>
#include <humanpt/report/png_file.hpp>

#include "temp_dir.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>

using namespace humanpt;
using namespace humanpt::report;

namespace {

using Plot = TempDir;
using PaperFigures = TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

LinePlot sine_plot() {
  std::vector<double> x, y;
  for (int i = 0; i < 100; ++i) x.push_back(i), y.push_back(std::sin(i * 0.1));
  LinePlot p("sine", "sample", "value (mm)");
  p.add_line(x, y, palette::kBlue, "sin");
  return p;
}

std::vector<RecordRow> circle_rows(bool truth) {
  std::vector<RecordRow> rows;
  for (int k = 0; k < 60; ++k) {
    const double a = deg2rad(50 - 100.0 * k / 59);
    RecordRow r;
    r.cycle = 10 * k;
    const StateVector t{147.5 + 246 * std::sin(a), 1378.5 - 246 * std::cos(a), 448, -2, -1, -4};
    if (truth) r.true_X_WG = t;
    if (k != 30) r.X_WG = StateVector{t.x_mm + 0.3 * std::sin(k), t.y_mm, t.z_mm + 0.1, -2.1, -1, -4.05};
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST_F(Plot, SavesPngOfTheRequestedSize) {
  sine_plot().save(file("a.png"));
  sine_plot().save(file("b.png"), 640, 480);
  const cv::Mat a = cv::imread(file("a.png")), b = cv::imread(file("b.png"));
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.cols, 900);
  EXPECT_EQ(a.rows, 650);
  EXPECT_EQ(b.cols, 640);
  EXPECT_EQ(b.rows, 480);
  EXPECT_GT(cv::countNonZero(cv::Mat(a.reshape(1) < 128)), 1000);  // something dark was drawn
}

TEST_F(Plot, NanAndEmptySeriesDoNotCrash) {
  LinePlot p = sine_plot();
  p.add_line({0, 1, 2, 3}, {kNaN, 1, kNaN, INFINITY}, palette::kOrange, "gappy");
  p.add_line({}, {}, palette::kGreen, "empty");
  p.add_markers({kNaN}, {kNaN}, palette::kGrey, "all nan");
  p.save(file("p.png"));
  EXPECT_FALSE(cv::imread(file("p.png")).empty());
}

TEST_F(Plot, PlotWithoutFiniteDataStillWrites) {
  LinePlot p("nothing", "x", "y");
  p.add_line({kNaN, kNaN}, {1, 2}, palette::kBlue, "nan x");
  p.save(file("p.png"), 300, 200);
  EXPECT_EQ(cv::imread(file("p.png")).cols, 300);
}

TEST_F(Plot, ConstantSeriesAndEqualAspectWrite) {
  LinePlot p("flat", "x (mm)", "y (mm)");
  p.add_markers({236.132, 236.132}, {1248.772, 1248.772}, palette::kBlue, "static");
  p.set_equal_aspect(true).save(file("p.png"));
  EXPECT_FALSE(cv::imread(file("p.png")).empty());
}

TEST_F(Plot, UnwritablePathThrowsInputError) {
  EXPECT_THROW(sine_plot().save(file("no/dir/p.png")), InputError);
}

TEST_F(Plot, MismatchedSeriesIsRejected) {
  LinePlot p;
  EXPECT_THROW(p.add_line({1, 2}, {1}, palette::kBlue), std::invalid_argument);
}

TEST_F(Plot, PanelsHaveTheRequestedSize) {
  save_panels({sine_plot(), sine_plot(), sine_plot()}, 2, file("p.png"), 1000, 700, "three panels");
  const cv::Mat img = cv::imread(file("p.png"));
  EXPECT_EQ(img.cols, 1000);
  EXPECT_EQ(img.rows, 700);
}

using PngFile = TempDir;

TEST_F(PngFile, ReadsBackPixelForPixel) {
  cv::Mat image(37, 53, CV_8UC3);
  cv::randu(image, 0, 256);
  write_png_atomic(file("a.png"), image);
  const cv::Mat back = cv::imread(file("a.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0);
  cv::Mat grey16(20, 30, CV_16UC1, cv::Scalar(40000));  // PNG holds 16 bits too
  write_png_atomic(file("b.png"), grey16);
  EXPECT_EQ(cv::imread(file("b.png"), cv::IMREAD_UNCHANGED).at<std::uint16_t>(3, 4), 40000);
}

TEST_F(PngFile, AnImagePngCannotHoldIsRefusedAndNoFileIsLeft) {
  for (const cv::Mat& bad : {cv::Mat(), cv::Mat(4, 4, CV_64FC1, cv::Scalar(0.5))}) {
    try {
      write_png_atomic(file("c.png"), bad);
      ADD_FAILURE() << "no error for a " << bad.type() << " image";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file("c.png") + ": cannot encode the image as PNG"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir_)) << "a file was left";
  }
}

TEST_F(PngFile, AFolderThatDoesNotExistIsNamedAndAnEarlierFileIsKept) {
  EXPECT_THROW(write_png_atomic(file("no/dir/p.png"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9))), InputError);
  write_png_atomic(file("p.png"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)));
  EXPECT_THROW(write_png_atomic(file("p.png"), cv::Mat()), InputError);  // refused before the write
  EXPECT_EQ(cv::imread(file("p.png"), cv::IMREAD_UNCHANGED).at<std::uint8_t>(0, 0), 9);
}

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  const AxisTicks t = nice_ticks(0, 1, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_EQ(t.decimals, 1);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values.back(), 1.0);
  const AxisTicks u = nice_ticks(1248.70, 1248.86, 4);
  EXPECT_DOUBLE_EQ(u.step, 0.05);
  EXPECT_EQ(u.decimals, 2);
  EXPECT_NEAR(u.values.front(), 1248.70, 1e-9);
  EXPECT_EQ(nice_ticks(-3, 3, 6).values[3], 0.0);
}

TEST_F(PaperFigures, WritesSixFiguresWithTruth) {
  const auto paths = write_paper_figures(circle_rows(true), file("figs"), "circle");
  ASSERT_EQ(paths.size(), 6u);
  for (const char* name : {"plane", "y_vs_x", "z_vs_y", "position", "angles", "errors"})
    EXPECT_TRUE(std::filesystem::exists(file("figs/circle_" + std::string(name) + ".png"))) << name;
  for (const auto& p : paths) EXPECT_FALSE(cv::imread(p).empty()) << p;
}

TEST_F(PaperFigures, WithoutTruthTheErrorFigureIsSkipped) {
  const auto paths = write_paper_figures(circle_rows(false), file("figs"), "real");
  EXPECT_EQ(paths.size(), 5u);
  EXPECT_FALSE(std::filesystem::exists(file("figs/real_errors.png")));
}

TEST_F(PaperFigures, NoRowsDoNotCrash) {
  EXPECT_EQ(write_paper_figures({}, file("figs"), "empty").size(), 5u);
}
