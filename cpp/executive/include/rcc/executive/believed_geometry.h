// The rovers and the beam as the executive believes them to be built. The formation
// (rover_stack.h: each rover's place about the team centre, the team turn's radius) and the
// fiducial model of the stereo observation (observation_service.h) are computed from it, never
// from the plant. A real team measures it; a simulated run fills it from the world's nominal
// geometry (rcc/apps/simulated_plant.h), so that calibration errors drawn into the world alone
// stay unknown to the executive.
//
// Frames: rover frame x forward, y left; lengths in m.
#pragma once

#include <array>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/plant.h"

namespace rcc::executive {

/// One rover as built: where its gripper holds the beam, relative to its chassis centre.
struct BelievedRover {
  double arm_reach_m = 0.0;         // grasp point ahead of the chassis centre, carry pose
  double gripper_offset_y_m = 0.0;  // grasp point's lateral offset from the centre line, + left
};

struct BelievedGeometry {
  std::array<BelievedRover, core::kRoverCount> rovers{};  // by core::RoverId
  core::BeamGeometry beam;  // the grasp spacing and the fiducials

  const BelievedRover& of(core::RoverId id) const { return rovers[static_cast<std::size_t>(id)]; }
};

}  // namespace rcc::executive
