// Board detection through a known lens (board_views.hpp).
#include <humanpt/handeye/board_views.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace humanpt::handeye {

calib::BoardDetection detect_board_through_lens(const cv::Mat& grey, const calib::BoardSpec& spec, const calib::CameraModel& camera) {
  bool lens = false;
  for (double k : camera.dist) lens = lens || k != 0;
  if (!lens) return calib::detect_board(grey, spec);
  if (camera.width > 0 && (grey.cols != camera.width || grey.rows != camera.height))
    throw std::invalid_argument("detect_board_through_lens: the image is " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) +
                                ", the camera " + std::to_string(camera.width) + " x " + std::to_string(camera.height));
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << camera.dist[0], camera.dist[1], camera.dist[2], camera.dist[3], camera.dist[4]);
  cv::Mat map_x, map_y, ideal;
  cv::initUndistortRectifyMap(K, D, cv::Matx33d::eye(), K, grey.size(), CV_32FC1, map_x, map_y);
  // Lanczos (8 x 8): its kernel is symmetric, so a straight edge is not moved, and it smooths the least:
  // on rendered boards the corners' residual was 0.016 px with it, 0.027 px bicubic (0.014 px unremapped).
  // The border is replicated: a constant would draw an edge where the lens's field ends.
  cv::remap(grey, ideal, map_x, map_y, cv::INTER_LANCZOS4, cv::BORDER_REPLICATE);
  calib::BoardDetection d = calib::detect_board(ideal, spec);
  if (!d.found) return d;
  for (cv::Point2f& p : d.image_px) {
    const cv::Point2d m = camera.project_normalised((p.x - camera.cx) / camera.fx, (p.y - camera.cy) / camera.fy);
    p = cv::Point2f(float(m.x), float(m.y));
  }
  return d;
}

std::vector<calib::ViewObservation> detect_in_images_through_lens(const std::vector<std::string>& files, const calib::BoardSpec& board,
                                                                   const calib::CameraModel& camera) {
  std::vector<calib::ViewObservation> out;
  for (const auto& file : files) {
    calib::ViewObservation v;
    v.name = file;
    cv::Mat grey;
    try {
      grey = cv::imread(file, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      grey.release();
    }
    if (grey.empty()) {
      v.problem = "cannot read the image";
    } else if (camera.width > 0 && (grey.cols != camera.width || grey.rows != camera.height)) {
      v.problem = "size " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) + " is not the camera's (" +
                  std::to_string(camera.width) + " x " + std::to_string(camera.height) + ")";
    } else {
      const calib::BoardDetection d = detect_board_through_lens(grey, board, camera);
      if (d.found) v.object_mm = board.object_points(), v.image_px = d.image_px;
      else v.problem = "board not found: " + d.reason;
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace humanpt::handeye
