// Fault injection's way into a plant (simulation only): what an injected fault does to the
// plant's physics rather than to its readings (those faults act in the executive, on the samples
// it reads; fault_schedule.h). A simulated plant implements it; a real plant has none
// (core::Plant::fault_port() returns nullptr) and such faults then do nothing.
//
// The executive consults it once per motion, on the control thread, with the world frozen.
#pragma once

#include "rcc/core/plant.h"

namespace rcc::core {

class FaultPort {
 public:
  virtual ~FaultPort() = default;

  /// wheel_slip: the wheel-ground friction of `rover` (both directions) is scaled by `scale`
  /// (clamped to [0, 1]) over [from_s, until_s) of the plant's time: a slip burst. One window
  /// per rover; a later call replaces it.
  virtual void set_traction_scale(RoverId rover, double scale, double from_s, double until_s) = 0;
};

}  // namespace rcc::core
