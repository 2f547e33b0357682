// A scripted plant for the executive's unit tests: each read_wrench returns the rover's `wrench`
// plus a ramp of 1e-6 N per read (a real sensor never repeats itself exactly: the stuck-sensor
// check would trip on a constant), odometry moves with the commanded body velocity at every
// step, and every call that the control path makes is logged in order ("read_wrench srr",
// "odometry srr2k", "command srr 0.01 0 0", "step").
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "rcc/core/plant.h"

namespace rcc::executive::testing {

class FakePlant : public core::Plant {
 public:
  std::array<core::Wrench, core::kRoverCount> wrench{};
  std::array<core::BodyVelocityCommand, core::kRoverCount> commanded{};
  std::array<core::WheelOdometry, core::kRoverCount> wheels{};
  mutable std::vector<std::string> calls;  // odometry() is const
  double time = 0.0;
  int reads = 0;

  void command_body_velocity(core::RoverId rover, const core::BodyVelocityCommand& command) override {
    commanded[index(rover)] = command;
    char text[96];
    std::snprintf(text, sizeof text, "command %s %g %g %g", core::rover_name(rover), command.vx_mps,
                  command.vy_mps, command.yaw_rate_radps);
    calls.emplace_back(text);
  }
  void command_wheels(core::RoverId, const core::WheelCommand&) override {}
  void command_arm(core::RoverId rover, const core::ArmCommand&) override {
    calls.push_back(std::string("arm ") + core::rover_name(rover));
  }
  bool grip(core::RoverId) override { return true; }
  void release(core::RoverId) override {}

  void step(double dt_s) override {
    time += dt_s;
    for (std::size_t r = 0; r < wheels.size(); ++r) {
      wheels[r].x_m += commanded[r].vx_mps * dt_s;
      wheels[r].y_m += commanded[r].vy_mps * dt_s;
      wheels[r].yaw_rad += commanded[r].yaw_rate_radps * dt_s;
    }
  }
  double time_s() const override { return time; }

  core::Wrench read_wrench(core::RoverId rover) override {
    calls.push_back(std::string("read_wrench ") + core::rover_name(rover));
    core::Wrench sample = wrench[index(rover)];
    sample.force_n.x() += 1e-6 * ++reads;
    return sample;
  }
  core::WheelOdometry odometry(core::RoverId rover) const override {
    calls.push_back(std::string("odometry ") + core::rover_name(rover));
    return wheels[index(rover)];
  }
  void reset_odometry(core::RoverId rover) override { wheels[index(rover)] = {}; }

  core::Pose3 chassis_pose(core::RoverId) const override { return {}; }
  std::vector<core::BeamState> beams() const override { return {}; }
  core::PlantTruth truth() const override {
    core::PlantTruth truth;
    truth.time_s = time;
    return truth;
  }

  /// The calls logged since the last take, and the log cleared.
  std::vector<std::string> take_calls() {
    std::vector<std::string> out;
    out.swap(calls);
    return out;
  }

 private:
  static std::size_t index(core::RoverId rover) { return static_cast<std::size_t>(rover); }
};

}  // namespace rcc::executive::testing
