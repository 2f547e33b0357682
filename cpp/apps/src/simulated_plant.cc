// The simulated plant of rcc-executive (see simulated_plant.h).
#include "rcc/apps/simulated_plant.h"

#include <memory>

#include "rcc/sim/hardware_errors.h"
#include "rcc/sim/world.h"
#include "rcc/vision/renderer.h"

namespace rcc::apps {

executive::BelievedGeometry believed_geometry(const sim::WorldConfig& world) {
  executive::BelievedGeometry geometry;
  geometry.rovers[static_cast<std::size_t>(core::RoverId::kSrr)] = {world.srr.arm_reach_m,
                                                                   world.srr.gripper_offset_y_m};
  geometry.rovers[static_cast<std::size_t>(core::RoverId::kSrr2k)] = {world.srr2k.arm_reach_m,
                                                                     world.srr2k.gripper_offset_y_m};
  geometry.beam = world.beam;
  return geometry;
}

executive::PlantSetup simulated_plant(const sim::WorldConfig& world, double physics_dt_s) {
  executive::PlantSetup setup;
  setup.geometry = believed_geometry(world);
  setup.world_seed = static_cast<uint64_t>(world.seed);
  setup.start_grasped = world.start_grasped;
  setup.make_plant = [world, physics_dt_s](const executive::PlantRequest& request) {
    sim::WorldConfig built = world;
    built.seed = static_cast<int>(request.seed);
    if (request.start) {
      built.start_x_m = request.start->x_m;
      built.start_y_m = request.start->y_m;
      built.start_yaw_rad = request.start->yaw_rad;
      built.start_grasped = request.start->grasped;
    }
    return std::unique_ptr<core::Plant>(std::make_unique<sim::World>(built, physics_dt_s));
  };
  // The rovers' builds do not change with the world's seed: one draw serves every reset.
  setup.make_renderer = [errors = sim::draw_hardware_errors(world.errors)](
                            core::RoverId rover, const core::StereoCameraConfig& believed,
                            const core::RenderConfig& render, std::uint64_t noise_seed) {
    return std::make_unique<vision::StereoRenderer>(sim::camera_as_built(believed, errors, rover),
                                                    render, noise_seed);
  };
  return setup;
}

}  // namespace rcc::apps
