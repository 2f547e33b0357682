// Fiducial candidates, undistortion, left-right matching and triangulation (see detector.h).
#include "rcc/vision/detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace rcc::vision {
namespace {

double median_of(std::vector<std::uint8_t>* values) {
  if (values->empty()) return 0.0;
  auto mid = values->begin() + static_cast<std::ptrdiff_t>(values->size() / 2);
  std::nth_element(values->begin(), mid, values->end());
  return *mid;
}

std::string fmt(double value) { return core::format_value(std::round(value * 100.0) / 100.0); }

}  // namespace

std::vector<Candidate> find_candidates(const cv::Mat& image, const core::DetectConfig& c,
                                       ImageStats* st, std::string* bad) {
  bad->clear();
  // 1. Robust statistics from a 1-in-16 sample.
  std::array<int, 256> hist{};
  int n = 0;
  for (int y = 1; y < image.rows; y += 4) {
    const std::uint8_t* p = image.ptr<std::uint8_t>(y);
    for (int x = 1; x < image.cols; x += 4) {
      ++hist[p[x]];
      ++n;
    }
  }
  auto quantile = [&](const std::array<int, 256>& h, double q) {
    int acc = 0;
    for (int v = 0; v < 256; ++v) {
      acc += h[v];
      if (acc >= q * n) return v;
    }
    return 255;
  };
  const int median = quantile(hist, 0.5);
  std::array<int, 256> dev{};
  for (int v = 0; v < 256; ++v) dev[std::abs(v - median)] += hist[v];
  const double mad = quantile(dev, 0.5);
  int saturated = 0;
  for (int v = static_cast<int>(std::ceil(c.saturation_level)); v < 256; ++v) saturated += hist[v];
  double min_level = 0.0;
  double max_level = 0.0;
  cv::minMaxLoc(image, &min_level, &max_level);
  st->background = median;
  st->noise_sigma = std::max(1.4826 * mad, 0.5);
  st->saturated_fraction = n > 0 ? static_cast<double>(saturated) / n : 0.0;
  st->max_level = max_level;
  st->threshold = median + std::max(c.min_contrast_levels, c.threshold_sigmas * st->noise_sigma);

  if (median < c.min_background_level) {
    *bad = "all dark (median grey " + fmt(median) + " < " + fmt(c.min_background_level) + ")";
    return {};
  }
  if (median > c.max_background_level) {
    *bad = "washed out (median grey " + fmt(median) + " > " + fmt(c.max_background_level) + ")";
    return {};
  }
  if (st->saturated_fraction > c.max_saturated_fraction) {
    *bad = "saturated (" + fmt(100.0 * st->saturated_fraction) + "% of pixels >= " +
           fmt(c.saturation_level) + ", limit " + fmt(100.0 * c.max_saturated_fraction) + "%)";
    return {};
  }

  // 2. Threshold and contours.
  cv::Mat binary;
  cv::threshold(image, binary, st->threshold, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);

  // 3. Moments per blob.
  std::vector<Candidate> out;
  const cv::Rect whole(0, 0, image.cols, image.rows);
  const double floor = c.weight_floor_sigmas * st->noise_sigma;
  const int pad = c.halo_px + 1;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                                   cv::Size(2 * c.halo_px + 1, 2 * c.halo_px + 1));
  std::vector<std::uint8_t> ring;
  std::vector<float> levels;
  const cv::Mat erode_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  for (std::size_t k = 0; k < contours.size(); ++k) {
    const cv::Rect box = cv::boundingRect(contours[k]);
    if (box.area() < c.min_area_px || box.area() > 4 * c.max_area_px) continue;
    const cv::Rect ext = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad,
                                  box.height + 2 * pad) & whole;
    ring.clear();
    for (int x = ext.x; x < ext.x + ext.width; ++x) {
      ring.push_back(image.at<std::uint8_t>(ext.y, x));
      ring.push_back(image.at<std::uint8_t>(ext.y + ext.height - 1, x));
    }
    for (int y = ext.y + 1; y < ext.y + ext.height - 1; ++y) {
      ring.push_back(image.at<std::uint8_t>(y, ext.x));
      ring.push_back(image.at<std::uint8_t>(y, ext.x + ext.width - 1));
    }
    const double local_bg = median_of(&ring);
    cv::Mat mask(ext.size(), CV_8U, cv::Scalar(0));
    cv::drawContours(mask, contours, static_cast<int>(k), cv::Scalar(255), cv::FILLED, cv::LINE_8,
                     cv::noArray(), INT_MAX, cv::Point(-ext.x, -ext.y));
    cv::Mat inner;  // the contour's interior, 2 px in from the threshold outline
    cv::erode(mask, inner, erode_kernel);
    if (c.halo_px > 0) cv::dilate(mask, mask, kernel);
    double m00 = 0, m10 = 0, m01 = 0, m20 = 0, m11 = 0, m02 = 0, peak = 0;
    int area = 0;
    levels.clear();
    for (int y = 0; y < ext.height; ++y) {
      const std::uint8_t* pm = mask.ptr<std::uint8_t>(y);
      const std::uint8_t* pn = inner.ptr<std::uint8_t>(y);
      const std::uint8_t* pi = image.ptr<std::uint8_t>(ext.y + y) + ext.x;
      for (int x = 0; x < ext.width; ++x) {
        if (pm[x] == 0) continue;
        const double level = pi[x];
        if (level > st->threshold) ++area;
        peak = std::max(peak, level - local_bg);
        if (pn[x] != 0) levels.push_back(static_cast<float>(level - local_bg));
        const double w = level - local_bg - floor;
        if (w <= 0.0) continue;
        m00 += w;
        m10 += w * x;
        m01 += w * y;
        m20 += w * x * x;
        m11 += w * x * y;
        m02 += w * y * y;
      }
    }
    if (area < c.min_area_px || area > c.max_area_px || m00 <= 0.0) continue;
    Candidate cand;
    const double cx = m10 / m00;
    const double cy = m01 / m00;
    cand.u_px = ext.x + cx;
    cand.v_px = ext.y + cy;
    const double sxx = m20 / m00 - cx * cx;
    const double syy = m02 / m00 - cy * cy;
    const double sxy = m11 / m00 - cx * cy;
    const double tr = 0.5 * (sxx + syy);
    const double disc = std::sqrt(std::max(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy, 0.0));
    cand.major_px = 2.0 * std::sqrt(std::max(tr + disc, 1e-12));
    cand.minor_px = 2.0 * std::sqrt(std::max(tr - disc, 1e-12));
    cand.area_px = area;
    cand.peak = peak;
    cand.background = local_bg;
    cand.saturated = local_bg + peak >= c.saturation_level;
    const int m = c.border_margin_px;
    cand.touches_border = box.x <= m || box.y <= m || box.x + box.width >= image.cols - m ||
                          box.y + box.height >= image.rows - m;
    const double fill = area / (M_PI * cand.major_px * cand.minor_px);
    cand.shape_ok = cand.minor_px / cand.major_px >= c.min_axis_ratio && fill >= c.min_fill;
    // Plateau: the interior, 2 px in from the outline. A fiducial is evenly bright there; a
    // glint overlapping it makes a brighter patch that pulls the centroid. (Discs too small to
    // have an interior of 8 px, beyond ~2.5 m, are not checked.)
    if (levels.size() >= 8) {
      const auto at = [&](double q) {
        auto it = levels.begin() + static_cast<std::ptrdiff_t>(q * (levels.size() - 1));
        std::nth_element(levels.begin(), it, levels.end());
        return static_cast<double>(*it);
      };
      const double p95 = at(0.95);
      const double p25 = at(0.25);
      cand.plateau_spread = p95 - p25;
      if (p95 - p25 > std::max(c.max_plateau_spread * p95, c.plateau_spread_sigmas * st->noise_sigma)) {
        cand.shape_ok = false;
      }
    }
    out.push_back(cand);
  }
  if (static_cast<int>(out.size()) > c.max_candidates) {
    *bad = "cluttered (" + std::to_string(out.size()) + " blobs > " +
           std::to_string(c.max_candidates) + ")";
    return {};
  }
  return out;
}

StereoDetector::StereoDetector(core::StereoCameraConfig camera, core::DetectConfig config)
    : camera_(camera), config_(config) {
  camera_.validate("camera");
  core::validate_fields(config_, "vision.detect");
  camera_matrix_ = (cv::Mat_<double>(3, 3) << camera_.fx_px, 0, camera_.cx_px, 0, camera_.fy_px,
                    camera_.cy_px, 0, 0, 1);
  distortion_ = (cv::Mat_<double>(1, 4) << camera_.k1, camera_.k2, 0.0, 0.0);
  rover_from_left_ = camera_.calibration() * camera_.chassis_from_camera(core::StereoSide::kLeft);
}

void StereoDetector::undistort(std::vector<Candidate>* candidates) const {
  if (candidates->empty()) return;
  cv::Mat src(static_cast<int>(candidates->size()), 1, CV_64FC2);
  for (std::size_t i = 0; i < candidates->size(); ++i) {
    src.at<cv::Vec2d>(static_cast<int>(i)) = cv::Vec2d((*candidates)[i].u_px, (*candidates)[i].v_px);
  }
  cv::Mat dst;
  cv::undistortPoints(src, dst, camera_matrix_, distortion_, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
  for (std::size_t i = 0; i < candidates->size(); ++i) {
    const cv::Vec2d q = dst.at<cv::Vec2d>(static_cast<int>(i));
    (*candidates)[i].x_n = q[0];
    (*candidates)[i].y_n = q[1];
  }
}

Detection StereoDetector::detect(const cv::Mat& left, const cv::Mat& right) const {
  for (const cv::Mat* image : {&left, &right}) {
    if (image->type() != CV_8UC1 || image->cols != camera_.width_px ||
        image->rows != camera_.height_px) {
      throw std::invalid_argument(
          "StereoDetector::detect: expected two 8-bit grey images of " +
          std::to_string(camera_.width_px) + "x" + std::to_string(camera_.height_px) + ", got " +
          std::to_string(image->cols) + "x" + std::to_string(image->rows) + " type " +
          std::to_string(image->type()));
    }
  }
  Detection d;
  std::string bad_left;
  std::string bad_right;
  d.left = find_candidates(left, config_, &d.left_stats, &bad_left);
  d.right = find_candidates(right, config_, &d.right_stats, &bad_right);
  if (!bad_left.empty() || !bad_right.empty()) {
    d.problem = ReasonCode::kBadImage;
    d.problem_text = !bad_left.empty() ? "left image " + bad_left : "right image " + bad_right;
    if (!bad_left.empty() && !bad_right.empty()) d.problem_text += "; right image " + bad_right;
    return d;
  }
  undistort(&d.left);
  undistort(&d.right);

  const double epi = config_.epipolar_tolerance_px / camera_.fy_px;
  const double disp_min = camera_.baseline_m / config_.max_range_m;
  const double disp_max = camera_.baseline_m / config_.min_range_m;
  for (std::size_t i = 0; i < d.left.size(); ++i) {
    const Candidate& l = d.left[i];
    if (l.touches_border || !l.shape_ok) continue;
    for (std::size_t j = 0; j < d.right.size(); ++j) {
      const Candidate& r = d.right[j];
      if (r.touches_border || !r.shape_ok) continue;
      if (std::abs(l.y_n - r.y_n) > epi) continue;
      const double disparity = l.x_n - r.x_n;
      if (disparity < disp_min || disparity > disp_max) continue;
      const double ratio = std::max(l.area_px, r.area_px) / std::max(std::min(l.area_px, r.area_px), 1.0);
      if (ratio > config_.max_area_ratio) continue;
      StereoMatch m;
      m.left = static_cast<int>(i);
      m.right = static_cast<int>(j);
      m.depth_m = camera_.baseline_m / disparity;
      const Eigen::Vector3d p_cam(l.x_n * m.depth_m, 0.5 * (l.y_n + r.y_n) * m.depth_m, m.depth_m);
      m.point_m = rover_from_left_ * p_cam;
      d.matches.push_back(m);
    }
  }
  return d;
}

}  // namespace rcc::vision
