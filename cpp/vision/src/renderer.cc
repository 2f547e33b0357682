// Synthetic stereo rendering (see renderer.h).
#include "rcc/vision/renderer.h"

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <cmath>
#include <utility>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "rcc/vision/camera_model.h"

namespace rcc::vision {
namespace {

constexpr int kNoisePad = 32;
constexpr double kNearM = 0.02;

/// A flat, bounded thing to draw: a disc (bits == nullptr) of `radius`, or an 8x8-cell marker
/// square of half side `radius` whose cell (row, col) is bits(row, col) (1 = white).
struct PlanarPatch {
  Eigen::Vector3d centre;  // camera frame
  Eigen::Vector3d normal;  // unit, toward the camera
  Eigen::Vector3d axis_col;  // in-plane unit axes (marker columns, rows)
  Eigen::Vector3d axis_row;
  double radius = 0.0;
  double level = 0.0;  // grey levels at full coverage
  const cv::Mat* bits = nullptr;
  int supersample = 0;  // 0: the config's
};

/// Largest normalised radius at which the distortion is still monotonic (validate() checks out
/// to 1.2 x the corner radius squared); projections beyond are not trusted.
double valid_radius(const core::StereoCameraConfig& c) {
  const double xc = std::max(c.cx_px, c.width_px - 1 - c.cx_px) / c.fx_px;
  const double yc = std::max(c.cy_px, c.height_px - 1 - c.cy_px) / c.fy_px;
  return std::sqrt(1.15 * (xc * xc + yc * yc));
}

/// Perpendicular unit vectors spanning the plane with normal n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> plane_axes(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d a = n.cross(helper).normalized();
  return {a, n.cross(a)};
}

/// Does the segment from `from` to `to` (world) pass through the beam's box?
bool segment_hits_beam(const BeamInstance& beam, const Eigen::Vector3d& from,
                       const Eigen::Vector3d& to) {
  const Eigen::Isometry3d beam_from_world = beam.world_from_beam.inverse();
  const Eigen::Vector3d a = beam_from_world * from;
  const Eigen::Vector3d d = beam_from_world * to - a;
  const Eigen::Vector3d half(beam.geometry.width_m / 2.0, beam.geometry.length_m / 2.0,
                             beam.geometry.height_m / 2.0);
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1.0e-12) {
      if (a[k] < -half[k] || a[k] > half[k]) return false;
      continue;
    }
    double ta = (-half[k] - a[k]) / d[k];
    double tb = (half[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

class ImageRenderer {
 public:
  ImageRenderer(const core::StereoCameraConfig& camera, const core::RenderConfig& config,
                const cv::Mat& lut)
      : camera_(camera), config_(config), lut_(lut), r_valid_(valid_radius(camera)) {
    signal_.create(camera.height_px, camera.width_px, CV_32F);
    signal_.setTo(config.background_level);
  }

  /// Disc level for a source at distance d_m seen at cos(obliqueness) = cos_obl.
  double level(double d_m, double cos_obl, double relative = 1.0) const {
    return config_.disc_level_at_1m * std::pow(1.0 / d_m, config_.falloff_exponent) * cos_obl *
           relative;
  }

  bool in_valid_view(const Eigen::Vector3d& p_cam) const {
    return p_cam.z() > kNearM && (p_cam.head<2>() / p_cam.z()).norm() < r_valid_;
  }

  void draw_face(const std::vector<Eigen::Vector3d>& outline_cam) {
    std::vector<cv::Point> pts;
    pts.reserve(outline_cam.size());
    for (const Eigen::Vector3d& p : outline_cam) {
      Eigen::Vector2d uv;
      if (!in_valid_view(p) || !project(camera_, p, &uv)) continue;
      pts.emplace_back(static_cast<int>(std::lround(uv.x() * 16.0)),
                       static_cast<int>(std::lround(uv.y() * 16.0)));
    }
    if (pts.size() < 3) return;
    const std::vector<std::vector<cv::Point>> polys{pts};
    cv::fillPoly(signal_, polys, cv::Scalar(config_.background_level + config_.face_level),
                 cv::LINE_8, 4);
  }

  void draw_patch(const PlanarPatch& patch) {
    const double bound = patch.bits != nullptr ? patch.radius * std::sqrt(2.0) : patch.radius;
    double u_min = 1e30, u_max = -1e30, v_min = 1e30, v_max = -1e30;
    constexpr int kRim = 24;
    for (int k = 0; k < kRim; ++k) {
      const double a = 2.0 * M_PI * k / kRim;
      // The polygon of kRim points circumscribing the outline: radius / cos(pi / kRim).
      const Eigen::Vector3d p = patch.centre + bound / std::cos(M_PI / kRim) *
                                                   (std::cos(a) * patch.axis_col +
                                                    std::sin(a) * patch.axis_row);
      Eigen::Vector2d uv;
      if (!in_valid_view(p) || !project(camera_, p, &uv)) return;
      u_min = std::min(u_min, uv.x());
      u_max = std::max(u_max, uv.x());
      v_min = std::min(v_min, uv.y());
      v_max = std::max(v_max, uv.y());
    }
    const int margin = config_.blur_sigma_px > 0 ? static_cast<int>(std::ceil(3.0 * config_.blur_sigma_px)) + 1 : 0;
    const int iu0 = static_cast<int>(std::floor(u_min)) - 1;
    const int iu1 = static_cast<int>(std::ceil(u_max)) + 1;
    const int iv0 = static_cast<int>(std::floor(v_min)) - 1;
    const int iv1 = static_cast<int>(std::ceil(v_max)) + 1;
    const cv::Rect image(0, 0, camera_.width_px, camera_.height_px);
    const cv::Rect outer = cv::Rect(iu0 - margin, iv0 - margin, iu1 - iu0 + 1 + 2 * margin,
                                    iv1 - iv0 + 1 + 2 * margin);
    const cv::Rect clipped = outer & image;
    if (clipped.empty()) return;
    cv::Mat cover(outer.size(), CV_32F, cv::Scalar(0.0));

    // Local Jacobian of pixel -> normalised ray at the patch centre (for sub-pixel offsets).
    const Eigen::Vector2d uc(0.5 * (u_min + u_max), 0.5 * (v_min + v_max));
    const Eigen::Vector2d n0 = pixel_to_normalised(camera_, uc);
    Eigen::Matrix2d jac;
    jac.col(0) = pixel_to_normalised(camera_, uc + Eigen::Vector2d(1.0, 0.0)) - n0;
    jac.col(1) = pixel_to_normalised(camera_, uc + Eigen::Vector2d(0.0, 1.0)) - n0;
    const double jac_max = std::max(jac.col(0).norm(), jac.col(1).norm());
    const double nc = patch.normal.dot(patch.centre);

    const int s = patch.supersample > 0 ? patch.supersample : config_.supersample;
    auto sample = [&](const Eigen::Vector2d& q, double* rho) -> double {
      const Eigen::Vector3d ray(q.x(), q.y(), 1.0);
      const double denom = patch.normal.dot(ray);
      if (std::abs(denom) < 1e-12) return 0.0;
      const double t = nc / denom;
      const Eigen::Vector3d d = t * ray - patch.centre;
      const double a = d.dot(patch.axis_col);
      const double b = d.dot(patch.axis_row);
      if (patch.bits == nullptr) {
        if (rho != nullptr) *rho = std::sqrt(a * a + b * b);
        return a * a + b * b <= patch.radius * patch.radius ? 1.0 : 0.0;
      }
      const int col = static_cast<int>(std::floor((a + patch.radius) / (2.0 * patch.radius) * 8.0));
      const int row = static_cast<int>(std::floor((b + patch.radius) / (2.0 * patch.radius) * 8.0));
      if (col < 0 || col >= 8 || row < 0 || row >= 8) return 0.0;
      return patch.bits->at<std::uint8_t>(row, col) != 0 ? 1.0 : 0.0;
    };

    for (int v = std::max(iv0, 0); v <= std::min(iv1, camera_.height_px - 1); ++v) {
      float* row = cover.ptr<float>(v - outer.y);
      for (int u = std::max(iu0, 0); u <= std::min(iu1, camera_.width_px - 1); ++u) {
        const cv::Vec2d& lut_q = lut_.at<cv::Vec2d>(v, u);
        const Eigen::Vector2d q0(lut_q[0], lut_q[1]);
        double value = 0.0;
        bool need_samples = patch.bits != nullptr;
        if (!need_samples) {
          double rho = 0.0;
          sample(q0, &rho);
          const Eigen::Vector3d ray(q0.x(), q0.y(), 1.0);
          const double cos_ray = std::abs(patch.normal.dot(ray)) / ray.norm();
          const double t = nc / patch.normal.dot(ray);
          // In-plane reach of the pixel square from its centre (half diagonal 0.71 px, with margin
          // for the Jacobian's variation): beyond it the pixel is wholly in or out.
          const double h = 1.0 * std::abs(t) * jac_max * ray.norm() / std::max(cos_ray, 0.05);
          if (rho <= patch.radius - h) {
            value = 1.0;
          } else if (rho < patch.radius + h) {
            need_samples = true;
          }
        }
        if (need_samples) {
          int hits = 0;
          for (int i = 0; i < s; ++i) {
            for (int j = 0; j < s; ++j) {
              const Eigen::Vector2d off((j + 0.5) / s - 0.5, (i + 0.5) / s - 0.5);
              hits += sample(q0 + jac * off, nullptr) > 0.5 ? 1 : 0;
            }
          }
          value = static_cast<double>(hits) / (s * s);
        }
        row[u - outer.x] = static_cast<float>(value * patch.level);
      }
    }
    if (config_.blur_sigma_px > 0.0) {
      cv::GaussianBlur(cover, cover, cv::Size(0, 0), config_.blur_sigma_px, config_.blur_sigma_px,
                       cv::BORDER_CONSTANT);
    }
    const cv::Rect local(clipped.x - outer.x, clipped.y - outer.y, clipped.width, clipped.height);
    cv::Mat dst = signal_(clipped);
    dst += cover(local);
    patches_.push_back(clipped);
  }

  /// Adds noise (read + shot) from `unit_noise` (same size as the image) and quantises.
  cv::Mat finish(const cv::Mat& unit_noise) {
    const double s_bg = std::sqrt(config_.noise_sigma * config_.noise_sigma +
                                  config_.shot_noise_gain * config_.background_level);
    cv::Mat out;
    cv::scaleAdd(unit_noise, s_bg, signal_, out);
    if (config_.shot_noise_gain > 0.0) {
      for (const cv::Rect& r : patches_) {
        cv::Mat sigma;
        cv::Mat sig = signal_(r);
        sig.convertTo(sigma, CV_32F, config_.shot_noise_gain,
                      config_.noise_sigma * config_.noise_sigma);
        cv::max(sigma, 0.0, sigma);
        cv::sqrt(sigma, sigma);
        sigma -= s_bg;
        cv::Mat extra;
        cv::multiply(sigma, unit_noise(r), extra);
        cv::Mat o = out(r);
        o += extra;
      }
    }
    cv::Mat image;
    out.convertTo(image, CV_8U);
    return image;
  }

 private:
  const core::StereoCameraConfig& camera_;
  const core::RenderConfig& config_;
  const cv::Mat& lut_;  // pixel centre -> normalised ideal coordinates
  double r_valid_;
  cv::Mat signal_;
  std::vector<cv::Rect> patches_;
};

/// Pixel centre -> normalised ideal coordinates for every pixel: exact, shared by all renderers
/// of the same intrinsics (building one costs ~15 ms).
cv::Mat undistortion_table(const core::StereoCameraConfig& c) {
  static std::mutex mutex;
  static std::map<std::array<double, 8>, cv::Mat> cache;
  const std::array<double, 8> key{c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.k1, c.k2,
                                  static_cast<double>(c.width_px), static_cast<double>(c.height_px)};
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  cv::Mat lut(c.height_px, c.width_px, CV_64FC2);
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const Eigen::Vector2d q = pixel_to_normalised(c, Eigen::Vector2d(u, v));
      lut.at<cv::Vec2d>(v, u) = cv::Vec2d(q.x(), q.y());
    }
  }
  if (cache.size() > 8) cache.clear();
  cache.emplace(key, lut);
  return lut;
}

/// Unit-Gaussian noise frames, drawn once per process from a fixed seed and shared (read-only);
/// a renderer's seed picks the frame and the offset of each image, so its noise sequence is
/// still a function of its seed alone.
std::vector<cv::Mat> noise_bank(int cols, int rows, int count) {
  static std::mutex mutex;
  static std::map<std::array<int, 3>, std::vector<cv::Mat>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::array<int, 3> key{cols, rows, count};
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  cv::RNG rng(0x5eedf00dULL + static_cast<std::uint64_t>(count));
  std::vector<cv::Mat> frames;
  for (int k = 0; k < count; ++k) {
    cv::Mat frame(rows, cols, CV_32F);
    rng.fill(frame, cv::RNG::NORMAL, 0.0, 1.0);
    frames.push_back(frame);
  }
  if (cache.size() > 4) cache.clear();
  cache.emplace(key, frames);
  return frames;
}

struct SpotCam {
  Eigen::Vector3d position_cam;
  double radius_m;
  double relative_level;
};

}  // namespace

StereoRenderer::StereoRenderer(core::StereoCameraConfig camera, core::RenderConfig config,
                               std::uint64_t seed)
    : camera_(camera), config_(config), seed_(seed) {
  camera_.validate("camera");
  core::validate_fields(config_, "vision.render");
  undistort_lut_ = undistortion_table(camera_);
  noise_ = noise_bank(camera_.width_px + 2 * kNoisePad, camera_.height_px + 2 * kNoisePad,
                      config_.noise_frames);
}

StereoImages StereoRenderer::render(const Eigen::Isometry3d& world_from_chassis,
                                    const Scene& scene) {
  return render_pair(world_from_chassis, scene, FiducialStyle::kDiscs, 0.0);
}

StereoImages StereoRenderer::render_aruco(const Eigen::Isometry3d& world_from_chassis,
                                          const Scene& scene, double aruco_side_m) {
  if (aruco_bits_.empty()) {
    const cv::Ptr<cv::aruco::Dictionary> dictionary =
        cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    for (int id = 0; id < 50; ++id) {
      cv::Mat marker;
      cv::aruco::drawMarker(dictionary, id, 6, marker, 1);  // 4x4 bits + 1-cell black border
      cv::Mat cells(8, 8, CV_8U, cv::Scalar(1));                  // 1-cell white quiet zone
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) cells.at<std::uint8_t>(r + 1, c + 1) = marker.at<std::uint8_t>(r, c) > 127 ? 1 : 0;
      }
      aruco_bits_.push_back(cells);
    }
  }
  return render_pair(world_from_chassis, scene, FiducialStyle::kAruco, aruco_side_m);
}

StereoImages StereoRenderer::render_pair(const Eigen::Isometry3d& world_from_chassis,
                                         const Scene& scene, FiducialStyle style,
                                         double aruco_side_m) {
  std::mt19937_64 rng(seed_ * 0x9E3779B97F4A7C15ULL + frame_ * 0xD1B54A32D192ED03ULL + 1);
  ++frame_;
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  auto random_spot = [&](const core::StereoCameraConfig& c) {
    const double depth = 0.4 + 3.6 * unit(rng);
    const Eigen::Vector2d q =
        pixel_to_normalised(c, Eigen::Vector2d(unit(rng) * (c.width_px - 1), unit(rng) * (c.height_px - 1)));
    SpotCam s;
    s.position_cam = Eigen::Vector3d(q.x(), q.y(), 1.0) * depth;
    s.radius_m = 0.003 + 0.017 * unit(rng);
    s.relative_level = 0.3 + 1.2 * unit(rng);
    return s;
  };

  // Random 3-D clutter, seen by both cameras: drawn in the left camera's frame.
  const Eigen::Isometry3d world_from_left =
      world_from_chassis * camera_.chassis_from_camera(core::StereoSide::kLeft);
  std::vector<ClutterSpot> world_spots = scene.clutter;
  for (int k = 0; k < config_.clutter_world_spots; ++k) {
    const SpotCam s = random_spot(camera_);
    world_spots.push_back({world_from_left * s.position_cam, s.radius_m, s.relative_level});
  }

  StereoImages out;
  for (const core::StereoSide side : {core::StereoSide::kLeft, core::StereoSide::kRight}) {
    const Eigen::Isometry3d world_from_cam = world_from_chassis * camera_.chassis_from_camera(side);
    const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
    const Eigen::Vector3d eye = world_from_cam.translation();
    ImageRenderer image(camera_, config_, undistort_lut_);

    // Beam faces, far to near (painter's order).
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t b = 0; b < scene.beams.size(); ++b) {
      order.emplace_back((scene.beams[b].world_from_beam.translation() - eye).norm(), b);
    }
    std::sort(order.rbegin(), order.rend());
    if (config_.face_level > 0.0) {
      for (const auto& [dist, b] : order) {
        const BeamInstance& beam = scene.beams[b];
        const core::BeamGeometry& g = beam.geometry;
        const Eigen::Vector3d face_centre = beam.world_from_beam * Eigen::Vector3d(-g.width_m / 2, 0, 0);
        if (face_normal_world(beam).dot(eye - face_centre) <= 0.0) continue;
        std::vector<Eigen::Vector3d> outline;
        constexpr int kSteps = 48;
        for (int k = 0; k <= kSteps; ++k) {
          const double y = -g.length_m / 2 + g.length_m * k / kSteps;
          outline.push_back(cam_from_world * (beam.world_from_beam * Eigen::Vector3d(-g.width_m / 2, y, g.height_m / 2)));
        }
        for (int k = kSteps; k >= 0; --k) {
          const double y = -g.length_m / 2 + g.length_m * k / kSteps;
          outline.push_back(cam_from_world * (beam.world_from_beam * Eigen::Vector3d(-g.width_m / 2, y, -g.height_m / 2)));
        }
        image.draw_face(outline);
      }
    }

    // Fiducials.
    const double cos_max = std::cos(config_.max_obliqueness_rad);
    for (std::size_t b = 0; b < scene.beams.size(); ++b) {
      const BeamInstance& beam = scene.beams[b];
      const Eigen::Vector3d n_cam = cam_from_world.linear() * face_normal_world(beam);
      for (int e = 0; e < 2; ++e) {
        for (int i = 0; i < 3; ++i) {
          if ((beam.hidden_fiducials >> (3 * e + i)) & 1U) continue;
          const Eigen::Vector3d c_world = fiducial_world(beam, e == 0, i);
          const Eigen::Vector3d c = cam_from_world * c_world;
          const double d = c.norm();
          const double cos_obl = n_cam.dot(-c / d);
          if (cos_obl < cos_max || d > config_.max_range_m || c.z() < kNearM) continue;
          const Eigen::Vector3d toward_eye = c_world + 1.0e-3 * (eye - c_world).normalized();
          bool occluded = false;
          for (const BeamInstance& other : scene.beams) {
            if (segment_hits_beam(other, eye, toward_eye)) {
              occluded = true;
              break;
            }
          }
          if (occluded) continue;
          PlanarPatch patch;
          patch.centre = c;
          patch.normal = n_cam;
          if (style == FiducialStyle::kDiscs) {
            const auto [a, bb] = plane_axes(n_cam);
            patch.axis_col = a;
            patch.axis_row = bb;
            patch.radius = beam.geometry.fiducial_radius_m;
          } else {
            // Seen from the front (-x of the beam): columns run along -y, rows along -z.
            patch.axis_col = cam_from_world.linear() * (beam.world_from_beam.linear() * -Eigen::Vector3d::UnitY());
            patch.axis_row = cam_from_world.linear() * (beam.world_from_beam.linear() * -Eigen::Vector3d::UnitZ());
            patch.radius = aruco_side_m * 8.0 / 6.0 / 2.0;
            patch.bits = &aruco_bits_[(6 * b + 3 * e + i) % aruco_bits_.size()];
            patch.supersample = 4;
          }
          patch.level = image.level(d, cos_obl);
          image.draw_patch(patch);
        }
      }
    }

    // Clutter: spots in the world (both cameras), then spots only this camera sees.
    std::vector<SpotCam> spots;
    for (const ClutterSpot& s : world_spots) {
      spots.push_back({cam_from_world * s.world_position_m, s.radius_m, s.relative_level});
    }
    for (int k = 0; k < config_.clutter_image_spots; ++k) spots.push_back(random_spot(camera_));
    for (const SpotCam& s : spots) {
      const double d = s.position_cam.norm();
      if (s.position_cam.z() < kNearM || d > config_.max_range_m) continue;
      PlanarPatch patch;
      patch.centre = s.position_cam;
      patch.normal = -s.position_cam / d;
      const auto [a, bb] = plane_axes(patch.normal);
      patch.axis_col = a;
      patch.axis_row = bb;
      patch.radius = s.radius_m;
      patch.level = image.level(d, 1.0, s.relative_level);
      patch.supersample = std::min(4, config_.supersample);  // clutter: no need for exact centroids
      image.draw_patch(patch);
    }

    const cv::Mat& frame = noise_[rng() % noise_.size()];
    const int ox = static_cast<int>(rng() % (2 * kNoisePad + 1));
    const int oy = static_cast<int>(rng() % (2 * kNoisePad + 1));
    const cv::Mat noise = frame(cv::Rect(ox, oy, camera_.width_px, camera_.height_px));
    (side == core::StereoSide::kLeft ? out.left : out.right) = image.finish(noise);
  }
  return out;
}

}  // namespace rcc::vision
