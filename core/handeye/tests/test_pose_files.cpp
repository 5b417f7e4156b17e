// Pose files (ViSP vpPoseVector YAML, the project's CSV) and the camera files, with their error messages.
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/handeye/pose_files.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace humanpt::handeye {
namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("handeye_pose_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(VispPoseFile, ReadsTheFormatViSPWrites) {
  // The layout of a pose_fPe_N.yaml written by vpPoseVector::saveYAML (metres, theta-u in rad).
  const std::string p = temp_file("pose_fPe_1.yaml",
                                  "rows: 6\ncols: 1\ndata:\n  - [-0.34359858641]\n  - [-0.0740759863834]\n  - [0.890877765151]\n"
                                  "  - [-0.04893821312]\n  - [-0.2541013856]\n  - [-1.193966383]\n");
  const Pose bTf = read_visp_pose(p);
  EXPECT_NEAR(bTf.translation().x(), -343.59858641, 1e-9);
  EXPECT_NEAR(bTf.translation().z(), 890.877765151, 1e-9);
  const Eigen::AngleAxisd aa(bTf.linear());
  const Vec3 tu = aa.axis() * aa.angle();
  EXPECT_NEAR(tu.x(), -0.04893821312, 1e-12);
  EXPECT_NEAR(tu.y(), -0.2541013856, 1e-12);
  EXPECT_NEAR(tu.z(), -1.193966383, 1e-12);
}

TEST(VispPoseFile, RoundTripsThroughTheWriter) {
  const Pose p = from_state({12.5, -300.25, 845.0, 170.0, -35.0, 80.0});
  const Pose q = read_visp_pose(temp_file("round.yaml", visp_pose_yaml(p)));
  EXPECT_LT((p.matrix() - q.matrix()).norm(), 1e-8);
}

TEST(VispPoseFile, ErrorsNameTheFileLineAndKey) {
  EXPECT_NE(error_of([] { read_visp_pose(temp_file("a.yaml", "rows: 6\ncols: 1\n")); }).find("a.yaml: data: missing"), std::string::npos);
  const std::string five = error_of([] { read_visp_pose(temp_file("b.yaml", "rows: 6\ncols: 1\ndata:\n  - [1]\n  - [2]\n  - [3]\n  - [4]\n  - [5]\n")); });
  EXPECT_NE(five.find("b.yaml:4: data: expected 6 values"), std::string::npos) << five;
  const std::string word = error_of([] { read_visp_pose(temp_file("c.yaml", "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [abc]\n  - [0]\n  - [0]\n  - [0]\n  - [0]\n")); });
  EXPECT_NE(word.find("c.yaml:5: data[1] (t, m)"), std::string::npos) << word;
  const std::string nan = error_of([] { read_visp_pose(temp_file("d.yaml", "rows: 6\ncols: 1\ndata: [0, 0, 0, nan, 0, 0]\n")); });
  EXPECT_NE(nan.find("data[3]"), std::string::npos) << nan;
  const std::string rows = error_of([] { read_visp_pose(temp_file("e.yaml", "rows: 3\ncols: 1\ndata: [0, 0, 0]\n")); });
  EXPECT_NE(rows.find("e.yaml:1: rows"), std::string::npos) << rows;
  const std::string yaml = error_of([] { read_visp_pose(temp_file("f.yaml", "rows: 6\ncols: [1\n")); });
  EXPECT_NE(yaml.find("f.yaml:"), std::string::npos) << yaml;
  EXPECT_NE(error_of([] { read_visp_pose("/nonexistent/pose.yaml"); }).find("/nonexistent/pose.yaml: cannot open"), std::string::npos);
}

TEST(PoseCsv, ReadsTheProjectsUnitsAndResolvesImagesAgainstItsFolder) {
  const std::string p = temp_file("poses.csv", "image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n"
                                               "img1.png, 100, -20.5, 700, 10, -20, 30\n"
                                               "# a comment\n"
                                               "sub/img2.png,0,0,0,0,0,0\n");
  const auto rows = read_pose_csv(p);
  ASSERT_EQ(rows.size(), 2u);
  const Pose want = from_state({100, -20.5, 700, 10, -20, 30});
  EXPECT_LT((rows[0].bTf.matrix() - want.matrix()).norm(), 1e-12);
  EXPECT_EQ(rows[0].image, "img1.png");
  EXPECT_EQ(rows[1].image_path, (std::filesystem::path(p).parent_path() / "sub/img2.png").string());
  EXPECT_EQ(rows[1].line, 4);
}

TEST(PoseCsv, ErrorsNameTheLineAndColumn) {
  const std::string head = "image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n";
  EXPECT_NE(error_of([&] { read_pose_csv(temp_file("g.csv", head + "a.png,1,2,3,4,5\n")); }).find("g.csv:2: expected 7 fields, got 6"), std::string::npos);
  EXPECT_NE(error_of([&] { read_pose_csv(temp_file("h.csv", head + "a.png,1,2,x,4,5,6\n")); }).find("h.csv:2: z_mm"), std::string::npos);
  EXPECT_NE(error_of([] { read_pose_csv(temp_file("i.csv", "image,x,y\n")); }).find("i.csv:1: x: unknown column"), std::string::npos);
  EXPECT_NE(error_of([&] { read_pose_csv(temp_file("j.csv", head)); }).find("no pose rows"), std::string::npos);
}

TEST(CameraFiles, ReadsViSPsXmlAndOpenCVsYaml) {
  calib::CameraModel c;
  c.width = 640, c.height = 480, c.fx = 600, c.fy = 605, c.cx = 321, c.cy = 239, c.dist = {0.05, 0, 0, 0, 0};
  const std::string xml = temp_file("camera.xml", "");
  calib::write_visp_camera(xml, c, calib::fit_visp_models(c));
  const calib::CameraModel r = read_camera(xml);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  EXPECT_NEAR(r.fx, 600, 5);  // ViSP's one-coefficient fit of the lens
  EXPECT_NEAR(r.cx, 321, 2);
  EXPECT_NEAR(r.dist[0], 0.05, 0.02);
  calib::CalibrationResult cal;
  cal.camera = c;
  const std::string yaml = temp_file("camera.yaml", "");
  calib::write_opencv_camera(yaml, cal, calib::BoardSpec{});
  const calib::CameraModel y = read_camera(yaml);
  EXPECT_DOUBLE_EQ(y.fy, 605);
  EXPECT_DOUBLE_EQ(y.dist[0], 0.05);
  EXPECT_NE(error_of([] { read_camera(temp_file("bad.xml", "<root></root>")); }).find("bad.xml: camera/name: missing"), std::string::npos);
}

TEST(CameraFiles, TheIntrinsicsCovarianceRoundTripsAndOlderFilesHaveNone) {
  calib::CalibrationResult cal;
  cal.camera.width = 800, cal.camera.height = 600, cal.camera.fx = 820, cal.camera.fy = 815, cal.camera.cx = 403, cal.camera.cy = 297;
  // A covariance with correlations (fx with fy, cx with p1) and the distortion's tiny variances.
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Identity();
  A(1, 0) = 0.9, A(6, 2) = 1e-4;
  const Eigen::Matrix<double, 9, 1> sd = (Eigen::Matrix<double, 9, 1>() << 0.05, 0.05, 0.08, 0.07, 2e-4, 1e-3, 1e-5, 1e-5, 3e-3).finished();
  const Eigen::Matrix<double, 9, 9> cov = sd.asDiagonal() * (A * A.transpose()) * sd.asDiagonal();
  for (int i = 0; i < 81; ++i) cal.covariance[std::size_t(i)] = cov(i / 9, i % 9);
  for (int k = 0; k < 9; ++k) cal.sd[std::size_t(k)] = std::sqrt(cov(k, k));
  const std::string yaml = temp_file("cov_camera.yaml", "");
  calib::write_opencv_camera(yaml, cal, calib::BoardSpec{});
  const IntrinsicsCovariance r = read_camera_covariance(yaml);
  ASSERT_TRUE(r.known());
  EXPECT_TRUE(r.full);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) EXPECT_NEAR(r.cov(i, j), cov(i, j), 1e-12 * std::sqrt(cov(i, i) * cov(j, j))) << i << "," << j;
  EXPECT_DOUBLE_EQ(read_camera(yaml).fx, 820);  // the camera itself reads as before

  // An older camera.yaml: the SDs alone give the diagonal; neither key: unknown; a ViSP file: unknown.
  const std::string sd_only = temp_file("sd_camera.yaml",
      "%YAML:1.0\n---\nimage_width: 800\nimage_height: 600\n"
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [820., 0., 403., 0., 815., 297., 0., 0., 1.]\n"
      "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n  data: [0., 0., 0., 0., 0.]\n"
      "std_dev_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3: !!opencv-matrix\n  rows: 1\n  cols: 9\n  dt: d\n"
      "  data: [0.5, 0.4, 0.3, 0.2, 0.01, 0.02, 0.001, 0.002, 0.03]\n");
  const IntrinsicsCovariance d = read_camera_covariance(sd_only);
  EXPECT_FALSE(d.full);
  EXPECT_DOUBLE_EQ(d.cov(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(d.cov(3, 3), 0.04);
  EXPECT_DOUBLE_EQ(d.cov(0, 1), 0.0);
  std::string none = std::string("%YAML:1.0\n---\nimage_width: 800\n");
  EXPECT_FALSE(read_camera_covariance(temp_file("none_camera.yaml", none)).known());
  calib::CameraModel c = cal.camera;
  const std::string xml = temp_file("cov_camera.xml", "");
  calib::write_visp_camera(xml, c, calib::fit_visp_models(c));
  EXPECT_FALSE(read_camera_covariance(xml).known());

  // Malformed: the key named.
  const std::string bad = temp_file("bad_cov.yaml", "%YAML:1.0\n---\ncovariance_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3: !!opencv-matrix\n"
                                                    "  rows: 2\n  cols: 2\n  dt: d\n  data: [1., 0., 0., 1.]\n");
  EXPECT_NE(error_of([&] { read_camera_covariance(bad); }).find("bad_cov.yaml: covariance_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3: expected a 9 x 9"),
            std::string::npos);
  const std::string neg = temp_file("neg_sd.yaml", "%YAML:1.0\n---\nstd_dev_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3: !!opencv-matrix\n"
                                                   "  rows: 1\n  cols: 9\n  dt: d\n  data: [1., 1., 1., -1., 0., 0., 0., 0., 0.]\n");
  EXPECT_NE(error_of([&] { read_camera_covariance(neg); }).find("neg_sd.yaml: std_dev_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3: expected finite"),
            std::string::npos);
}

}  // namespace
}  // namespace humanpt::handeye
