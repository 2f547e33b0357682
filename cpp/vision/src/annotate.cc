// Annotated images, downscaling and the ArUco reference detector (see annotate.h).
#include "rcc/vision/annotate.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "rcc/vision/camera_model.h"

namespace rcc::vision {
namespace {

void draw_candidates(cv::Mat* img, const std::vector<Candidate>& cands) {
  for (const Candidate& c : cands) {
    const cv::Scalar colour = c.touches_border || !c.shape_ok ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 255);
    cv::circle(*img, cv::Point(static_cast<int>(std::lround(c.u_px * 4)), static_cast<int>(std::lround(c.v_px * 4))),
               static_cast<int>(std::lround((c.major_px + 3) * 4)), colour, 1, cv::LINE_AA, 2);
  }
}

}  // namespace

AnnotatedPair annotate(const cv::Mat& left, const cv::Mat& right, const Detection& detection,
                       const Observation& observation, const core::StereoCameraConfig& camera,
                       const core::BeamGeometry& geometry) {
  AnnotatedPair out;
  cv::cvtColor(left, out.left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(right, out.right, cv::COLOR_GRAY2BGR);
  draw_candidates(&out.left, detection.left);
  draw_candidates(&out.right, detection.right);
  for (std::size_t k = 0; k < detection.matches.size(); ++k) {
    const StereoMatch& m = detection.matches[k];
    const Candidate& l = detection.left[m.left];
    const Candidate& r = detection.right[m.right];
    const std::string label = std::to_string(k);
    cv::putText(out.left, label, cv::Point(static_cast<int>(l.u_px) + 6, static_cast<int>(l.v_px) - 6),
                cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::putText(out.right, label, cv::Point(static_cast<int>(r.u_px) + 6, static_cast<int>(r.v_px) - 6),
                cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  }
  if (observation.valid) {
    const double half = geometry.length_m / 2.0;
    std::vector<Eigen::Vector3d> model;
    for (int e = 0; e < 2; ++e) {
      const bool left_end = e == 0;
      if (!observation.both_ends && left_end != observation.left_end) continue;
      for (double inset : geometry.fiducial_inset_m) {
        model.push_back(observation.line_origin_m +
                        (left_end ? 1.0 : -1.0) * (half - inset) * observation.line_direction);
      }
    }
    model.push_back(observation.grasp_point_m);
    for (const core::StereoSide side : {core::StereoSide::kLeft, core::StereoSide::kRight}) {
      cv::Mat* img = side == core::StereoSide::kLeft ? &out.left : &out.right;
      const Eigen::Isometry3d cam_from_rover =
          (camera.calibration() * camera.chassis_from_camera(side)).inverse();
      for (std::size_t k = 0; k < model.size(); ++k) {
        Eigen::Vector2d uv;
        if (!project(camera, cam_from_rover * model[k], &uv)) continue;
        const cv::Point p(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
        cv::drawMarker(*img, p, cv::Scalar(255, 0, 255),
                       k + 1 == model.size() ? cv::MARKER_DIAMOND : cv::MARKER_CROSS, 14, 1, cv::LINE_AA);
      }
    }
  }
  char text[256];
  if (observation.valid) {
    std::snprintf(text, sizeof text, "VALID %s end: X %.4f m  Y %.4f m  heading %.2f deg  res %.2f mm",
                  observation.left_end ? "left" : "right", observation.range_x_m,
                  observation.lateral_y_m, observation.heading_rad * 180.0 / M_PI,
                  observation.residual_m * 1e3);
  } else {
    std::snprintf(text, sizeof text, "NOT VISIBLE (%d): %s", static_cast<int>(observation.reason_code),
                  observation.reason.c_str());
  }
  for (cv::Mat* img : {&out.left, &out.right}) {
    cv::putText(*img, text, cv::Point(8, 20), cv::FONT_HERSHEY_PLAIN, 1.1,
                observation.valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  return out;
}

cv::Mat downscale(const cv::Mat& image, int factor) {
  if (factor < 1) throw std::invalid_argument("downscale: factor must be >= 1, got " + std::to_string(factor));
  if (factor == 1) return image.clone();
  cv::Mat out;
  cv::resize(image, out, cv::Size(image.cols / factor, image.rows / factor), 0, 0, cv::INTER_AREA);
  return out;
}

int aruco_detect(const cv::Mat& image) {
  static const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  static const cv::Ptr<cv::aruco::DetectorParameters> parameters =
      cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(image, dictionary, corners, ids, parameters);
  return static_cast<int>(ids.size());
}

}  // namespace rcc::vision
