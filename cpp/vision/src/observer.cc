// The stereo observer and repeated observation (see observer.h).
#include "rcc/vision/observer.h"

#include <algorithm>

namespace rcc::vision {

StereoObserver::StereoObserver(core::StereoCameraConfig camera, core::VisionConfig config,
                               core::BeamGeometry geometry)
    : config_((config.validate(), config)),
      detector_(camera, config.detect),
      fitter_(geometry, config.model, camera) {}

Observation StereoObserver::estimate(const Detection& detection, EndSelection end,
                                     ObserveTarget target) const {
  return fitter_.estimate(detection, end, target);
}

Observation observe_repeated(const StereoObserver& observer,
                             const std::function<StereoImages()>& capture, EndSelection end,
                             int max_attempts, ObserveTarget target) {
  Observation o = Observation::invalid(ReasonCode::kNotAvailable, "no attempt made");
  for (int attempt = 1; attempt <= std::max(max_attempts, 1); ++attempt) {
    const StereoImages pair = capture();
    o = observer.observe(pair.left, pair.right, end, target);
    o.attempts = attempt;
    if (o.valid) break;
  }
  return o;
}

}  // namespace rcc::vision
