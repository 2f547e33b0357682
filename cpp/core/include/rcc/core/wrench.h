// A force/torque pair. The wrist sensors report the wrench the beam exerts on the gripper,
// in the sensor frame (x forward, y left, z up when the arm is level): force in N, torque in N·m
// about the sensor origin.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace rcc::core {

struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();

  bool all_finite() const { return force_n.allFinite() && torque_nm.allFinite(); }
};

}  // namespace rcc::core
