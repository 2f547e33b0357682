// The simulated plant of rcc-executive: the ODE world (cpp/sim) handed to the executive as a
// plant factory, with what the executive is told about it.
//
//   believed_geometry(world)   the executive's view of the rovers and the beam: the world's
//                              nominal arm reaches, gripper offsets and beam (the values the
//                              world is built from, before any per-run error)
//   simulated_plant(world, dt) the PlantSetup: that geometry, the world's seed and start_grasped,
//                              and a factory that builds sim::World from `world` with the
//                              request's seed and, when given, its start pose and grasp; and
//                              the renderers of the cameras as built (the configured camera
//                              with the rover's drawn mount, baseline and focal-length errors,
//                              rcc/sim/hardware_errors.h), which the executive only calls
//
// The factory keeps its own copy of `world`; each call builds a new world (not RT safe).
#pragma once

#include "rcc/executive/believed_geometry.h"
#include "rcc/executive/plant_factory.h"
#include "rcc/sim/world_config.h"

namespace rcc::apps {

executive::BelievedGeometry believed_geometry(const sim::WorldConfig& world);

executive::PlantSetup simulated_plant(const sim::WorldConfig& world, double physics_dt_s);

}  // namespace rcc::apps
