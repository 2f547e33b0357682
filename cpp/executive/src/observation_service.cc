// Stereo observation on request (see observation_service.h).
#include "rcc/executive/observation_service.h"

#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "rcc/vision/annotate.h"
#include "rcc/vision/observer.h"
#include "rcc/vision/renderer.h"
#include "rcc/vision/scene.h"
#include "rcc/executive/png_encode.h"

namespace rcc::executive {
namespace {

EncodedImage encode(const cv::Mat& image, int downscale) {
  EncodedImage out;
  const cv::Mat scaled = downscale > 1 ? vision::downscale(image, downscale) : image;
  out.width = scaled.cols;
  out.height = scaled.rows;
  out.downscale = downscale;
  out.png = encode_png(scaled);
  return out;
}

}  // namespace

ObservationService::ObservationService(const config::RccConfig& config,
                                       const core::BeamGeometry& beam, std::uint64_t world_seed,
                                       RendererFactory make_renderer)
    : config_(config), beam_(beam), make_renderer_(std::move(make_renderer)) {
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto id = static_cast<core::RoverId>(r);
    const core::StereoCameraConfig& camera = config_.cameras.of(core::rover_name(id));
    observers_[static_cast<std::size_t>(r)] =
        std::make_unique<vision::StereoObserver>(camera, config_.vision, beam_);
  }
  reseed(world_seed);
}

void ObservationService::reseed(std::uint64_t world_seed) {
  world_seed_ = world_seed;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto id = static_cast<core::RoverId>(r);
    const core::StereoCameraConfig& camera = config_.cameras.of(core::rover_name(id));
    // One seed per world: the renderers' noise streams derive from the world's seed.
    const auto seed = world_seed * 2 + static_cast<std::uint64_t>(r);
    renderers_[static_cast<std::size_t>(r)] = renderer(id, camera, seed);
  }
}

std::unique_ptr<vision::StereoRenderer> ObservationService::renderer(
    core::RoverId rover, const core::StereoCameraConfig& believed, std::uint64_t noise_seed) const {
  if (make_renderer_) return make_renderer_(rover, believed, config_.vision.render, noise_seed);
  return std::make_unique<vision::StereoRenderer>(believed, config_.vision.render, noise_seed);
}

ObservationService::~ObservationService() = default;

RoverObservation ObservationService::observe(core::Plant& plant, core::RoverId rover, int attempts,
                                             int image_downscale, vision::ObserveTarget target,
                                             const core::FaultSchedule* faults) {
  const vision::Scene scene = vision::scene_from_beams(plant.beams(), beam_);
  const Eigen::Isometry3d chassis = vision::to_isometry(plant.chassis_pose(rover));
  const int r = static_cast<int>(rover);
  const double now_s = plant.time_s();
  const double glare_px = faults != nullptr ? faults->glare_radius_px(r, now_s) : 0.0;
  const double yaw_error = faults != nullptr ? faults->camera_yaw_error_rad(r, now_s) : 0.0;
  const double baseline_error = faults != nullptr ? faults->camera_baseline_error(r, now_s) : 0.0;
  std::unique_ptr<vision::StereoRenderer> miscalibrated;
  if (yaw_error != 0.0 || baseline_error != 0.0) {  // fault injection: the true camera differs
    core::StereoCameraConfig faulty = config_.cameras.of(core::rover_name(rover));
    faulty.mount_yaw_rad += yaw_error;
    faulty.baseline_m *= 1.0 + baseline_error;
    miscalibrated =
        renderer(rover, faulty, (world_seed_ * 2 + static_cast<std::uint64_t>(r)) ^ 0x4D495343ULL);
  }
  vision::StereoRenderer& renderer =
      miscalibrated ? *miscalibrated : *renderers_[static_cast<std::size_t>(rover)];
  const vision::StereoObserver& observer = *observers_[static_cast<std::size_t>(rover)];
  vision::StereoImages last;
  RoverObservation out;
  out.rover = rover;
  out.target = target;
  out.time_s = plant.time_s();
  out.observation = vision::observe_repeated(
      observer,
      [&] {
        last = renderer.render(chassis, scene);
        if (config_.vision.occlusion.covers(out.time_s)) {  // fault injection: washed-out cameras
          last.left.setTo(config_.vision.occlusion.grey_level);
          last.right.setTo(config_.vision.occlusion.grey_level);
        }
        if (glare_px > 0.0) {  // fault injection: sun glare, a saturated blob at the centre
          for (cv::Mat* image : {&last.left, &last.right}) {
            cv::circle(*image, cv::Point(image->cols / 2, image->rows / 2),
                       static_cast<int>(std::lround(glare_px)), cv::Scalar(255), cv::FILLED);
          }
        }
        return last;
      },
      // Each rover aligns its own side: SRR (left) the beam's left end, SRR2K its right end.
      rover == core::RoverId::kSrr ? vision::EndSelection::kLeft : vision::EndSelection::kRight,
      attempts > 0 ? attempts : config_.vision.max_attempts, target);
  if (image_downscale > 0 && !last.left.empty()) {
    const vision::Detection detection = observer.detect(last.left, last.right);
    const vision::AnnotatedPair annotated =
        vision::annotate(last.left, last.right, detection, out.observation, observer.camera(),
                         beam_);
    out.left = encode(annotated.left, image_downscale);
    out.right = encode(annotated.right, image_downscale);
    out.has_images = true;
  }
  return out;
}

}  // namespace rcc::executive
