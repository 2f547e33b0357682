// The plant: what the rovers' real-time stacks command and read, whatever sits behind it (the ODE
// world of cpp/sim, or real rover drivers). No simulator type appears here; control code includes
// this header only.
//
// Commands in (per rover, held until replaced):
//   - body velocity (vx, vy in the rover frame, yaw rate) of the chassis reference point (the
//     chassis centre). The plant turns it into four steer angles and four wheel speeds with the
//     rover's *nominal* kinematics (nominal wheel radius and wheel positions), as the rover's own
//     motion layer would: v_i = (vx - w*y_i, vy + w*x_i), steer_i = atan2(v_iy, v_ix) folded into
//     [-pi/2, pi/2] (the speed changes sign when folded), speed_i = |v_i| / r_nominal. A wheel whose
//     speed is ~0 keeps its last steer angle. Drive: (v, 0, 0); crab: (0, v, 0), all wheels at
//     +-90 deg; Ackermann turn about a point c (rover frame): w and (vx, vy) = w x (0 - c), i.e. front
//     and rear wheels counter-steered about c.
//     Of the two steer angles that give a wheel's velocity, the one nearer its current target is
//     taken (the wheel rolls backward rather than turning through 180°).
//   - or per-wheel steer angle and wheel speed directly (command_wheels); the last call wins.
//   Steering is a rate-limited position servo; the wheels of a rover do not roll until all four
//   are within 3° of their steer targets (so a crab command first turns the wheels to 90°).
//   - arm joint targets (lift and extension of the arm, position controlled).
//   - grip (rigid attachment of the beam end within reach, through the wrist compliance) and
//     release.
// Out:
//   - one wrist F/T sample per call of read_wrench(): the wrench the beam exerts on the gripper, in
//     the sensor frame (x forward, y left, z up when the arm is level), N and N·m about the sensor
//     origin, with the sensor's noise, bias and saturation. Each call draws fresh noise: call it
//     at the F/T rate, after the physics steps of that sample period.
//   - wheel odometry (pose integrated from the wheels' measured spin and steer angles with the
//     nominal radius: what the rover believes, not the truth) and beside it the heading
//     integrated from a yaw-rate gyro (its bias and noise in it).
//   - ground truth for rendering and for the SIM_TRUTH channel (never read by control code).
// Fault injection (simulation only) reaches the physics through fault_port(), never a downcast.
//
// Wheel order everywhere: front-left, front-right, rear-left, rear-right.
// Not RT safe: truth() and beams() allocate; commands, step() and read_wrench() do not.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rcc/core/wrench.h"

namespace rcc::core {

enum class RoverId : int { kSrr = 0, kSrr2k = 1 };
inline constexpr int kRoverCount = 2;
inline constexpr int kWheelCount = 4;

inline const char* rover_name(RoverId id) { return id == RoverId::kSrr ? "srr" : "srr2k"; }

struct Pose3 {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world

  /// Heading: rotation of the body x axis about world z, rad.
  double yaw_rad() const {
    const Eigen::Vector3d x = orientation * Eigen::Vector3d::UnitX();
    return std::atan2(x.y(), x.x());
  }
};

/// Chassis velocity command in the rover frame (x forward, y left), about the chassis centre.
struct BodyVelocityCommand {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

/// Direct wheel command: steer angles (rad, 0 = straight ahead, + = toward the left) and wheel
/// spin speeds (rad/s, + rolls the rover forward along the steered direction).
struct WheelCommand {
  std::array<double, kWheelCount> steer_rad{};
  std::array<double, kWheelCount> speed_radps{};
};

/// Arm joint targets, relative to the carry pose the world starts in: lift (m, + up) of the
/// vertical joint and extension (m, + forward) of the horizontal joint.
struct ArmCommand {
  double lift_m = 0.0;
  double extend_m = 0.0;
};

/// What the rover knows from its wheels: pose in its odometry frame (the chassis pose at start or
/// at the last reset), integrated with the nominal wheel radius, and the raw joint readings.
struct WheelOdometry {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double distance_m = 0.0;  // path length of the chassis centre
  /// Heading integrated from the chassis yaw-rate gyro since the last reset (rad, not wrapped,
  /// + counter-clockwise about up): the yaw slip turns that no wheel measures, with the gyro's
  /// bias and noise.
  double gyro_yaw_rad = 0.0;
  std::array<double, kWheelCount> wheel_angle_rad{};
  std::array<double, kWheelCount> steer_rad{};
  std::array<double, 2> arm_position_m{};  // lift, extension (measured)
};

/// One beam of the world: carried, in the structure or in storage.
struct BeamState {
  int id = 0;
  std::string where;  // "carried", "structure", "storage", "free" (placed or dropped)
  Pose3 pose;         // beam frame (rcc/core/beam_geometry.h) to world
  bool seated = false;  // resting in the structure with both cones in their holes
  int course = -1;      // structure course (0 = first, built) or -1
  bool at_rest = false;  // a simulator skips it until something moving touches it (never on hardware)
};

/// Ground truth of one rover.
struct RoverTruth {
  Pose3 chassis;
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  Pose3 gripper;                 // sensor frame to world
  Wrench wrist_wrench;           // noiseless wrench on the gripper, sensor frame
  Eigen::Vector2d wrist_deflection = Eigen::Vector2d::Zero();  // F_Y slide (m), T_Z twist (rad)
  bool gripping = false;
  double wheel_radius_error = 0.0;   // per-run kinematic errors drawn from the seed (fraction)
  double steering_offset_rad = 0.0;
};

/// One episode of a robot part or a carried beam touching a wall or the rack (a simulator's
/// collision log; an empty list where the plant has none).
struct ContactEpisodeTruth {
  std::string body;          // e.g. "srr/wheel0", "beam3/cone1"
  std::string other;         // e.g. "wall1/course0", "rack/support0"
  double start_s = 0.0;      // simulated time of its first step
  double peak_force_n = 0.0;
};

struct PlantTruth {
  double time_s = 0.0;
  std::array<RoverTruth, kRoverCount> rovers;
  std::vector<BeamState> beams;
  std::vector<ContactEpisodeTruth> contacts;  // every episode since the world was built, in order
  double kinetic_energy_j = 0.0;     // of every dynamic body
  double max_joint_force_n = 0.0;    // largest wrist/grasp joint force this step
};

class FaultPort;  // rcc/core/fault_port.h

class Plant {
 public:
  virtual ~Plant() = default;

  virtual void command_body_velocity(RoverId rover, const BodyVelocityCommand& command) = 0;
  virtual void command_wheels(RoverId rover, const WheelCommand& command) = 0;
  virtual void command_arm(RoverId rover, const ArmCommand& command) = 0;
  /// Attaches the nearest beam end whose grasp point is within reach of the gripper; false if none.
  virtual bool grip(RoverId rover) = 0;
  virtual void release(RoverId rover) = 0;

  /// Advances the plant by dt_s (> 0; the world's physics step, see TimingConfig).
  virtual void step(double dt_s) = 0;
  virtual double time_s() const = 0;

  virtual Wrench read_wrench(RoverId rover) = 0;
  virtual WheelOdometry odometry(RoverId rover) const = 0;
  virtual void reset_odometry(RoverId rover) = 0;

  virtual Pose3 chassis_pose(RoverId rover) const = 0;
  virtual std::vector<BeamState> beams() const = 0;
  virtual PlantTruth truth() const = 0;

  /// Fault injection's way into this plant (fault_port.h); none (nullptr) unless it is simulated.
  virtual FaultPort* fault_port() noexcept { return nullptr; }
};

}  // namespace rcc::core
