// The world's parts and its one state (internal to rcc_sim). World::Impl is declared here and
// defined room by room:
//   world.cc     construction, stepping, truth (the orchestration)
//   terrain.cc   the sand pit's shape and soil            (terrain.h)
//   rover.cc     chassis, wheels, steering, drive, odometry
//   arm.cc       arm servos, the compliant wrist, grip and release, the wrench it carries
//   ft_sensor.cc the F/T sensor model                      (ft_sensor.h)
//   beams.cc     beams, the structure, the storage, seating
//   contact.cc   the contact rules: wheel–sand, beam–anything; the wheels' ruts (ruts.h)
//   collision.cc the robots' bodies against the walls and the rack, and the contact log
#pragma once

#include <array>
#include <deque>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "ft_sensor.h"
#include "ode_util.h"
#include "random.h"
#include "rcc/sim/hardware_errors.h"
#include "rcc/sim/world.h"
#include "ruts.h"
#include "terrain.h"

namespace rcc::sim {

namespace detail {

constexpr int kMaxWheelContacts = 4;
constexpr int kMaxBeamContacts = 8;
/// Wrist (gripper + sensor) body: not much lighter than the beam end it holds, or QuickStep's
/// unconverged solution lets the chain arm–wrist–beam stretch.
constexpr double kWristMassKg = 2.0;
/// The arm link (extension) is a bar of this length behind the sensor, the wrist (gripper and
/// F/T cell) a cube of this size: their inertia about the twist axis is a real arm's, not a
/// point's (an 8 cm cube gave the solver a 1000:1 inertia ratio to the beam; docs/world.md).
constexpr double kArmLinkLengthM = 0.4;
constexpr double kWristSizeM = 0.15;
constexpr double kSteerSettleRad = 3.0 * M_PI / 180.0;  // wheels wait for steering within this

enum class GeomKind { kTerrain, kWheel, kBeamBox, kBeamCone, kSupport, kRobotPart };

/// The robot parts that collide with the walls and the rack (GeomInfo::wheel holds the part).
enum class RobotPart { kChassis = 0, kArm = 1, kWrist = 2 };

struct GeomInfo {
  GeomKind kind = GeomKind::kSupport;
  int rover = -1;
  int wheel = -1;
  int beam = -1;
};

/// A wheel is a contact on the chassis (no body of its own): see rover.cc.
struct Wheel {
  dGeomID geom = nullptr;
  double x_m = 0.0, y_m = 0.0;  // nominal position in the rover frame
  double z_m = 0.0;             // wheel centre below the chassis centre (negative)
  double radius_m = 0.0;        // actual (with the kinematic errors)
  double steer_offset_rad = 0.0;  // actual − commanded steering (rover + wheel errors)
  double steer_target_rad = 0.0;
  double speed_target_radps = 0.0;
  double steer_rad = 0.0;       // actual steering angle (includes the offset error)
  double spin_radps = 0.0;      // wheel spin (the velocity servo's output; the encoder's view)
  double spin_angle_rad = 0.0;  // integrated spin: odometry and the ripple's phase
  double static_load_n = 1.0;
  // drive ripple of the ground speed, unseen by the encoder (an eccentric tyre, the gears'
  // transmission error): spin·r·(1 + a1·sin(θ + φ1) + a2·sin(n·θ + φ2)), θ the spin angle
  double ripple_a1 = 0.0, ripple_phi1 = 0.0, ripple_a2 = 0.0, ripple_phi2 = 0.0;
  bool loaded = false;  // in contact with the sand on the last step (contact.cc)
  double rut_x_m = 0.0, rut_y_m = 0.0;  // its centre's ground point at the last compaction
  bool rut_known = false;
  GeomInfo info;
  dGeomID solid = nullptr;  // a cylinder of the wheel's width about its axle: walls and rack only
  GeomInfo solid_info;
};

struct Rover {
  RoverConfig cfg;
  std::array<Wheel, core::kWheelCount> wheels;
  dBodyID chassis = nullptr;
  dBodyID extension = nullptr;  // arm link on the extension slider
  dBodyID wrist = nullptr;      // gripper + F/T sensor; its centre is the sensor origin
  dJointID extend_yaw = nullptr;  // PR chassis–extension: prismatic x (extension servo), rotoide z (T_Z spring)
  dJointID lift_joint = nullptr;  // slider extension–wrist, along z (lift servo)
  dJointID grasp = nullptr;       // PU wrist–beam: prismatic y (F_Y spring), universal x,y (tilt)
  int grasped_beam = -1;
  dJointFeedback grasp_feedback{};
  dJointFeedback lift_feedback{};
  core::ArmCommand arm_target;
  double lift_setpoint = 0.0, extend_setpoint = 0.0;
  double radius_error = 0.0;      // the rover's common wheel-radius error (fraction)
  double steer_offset_rad = 0.0;  // the rover's common steering offset
  /// ODE's sign of each joint position relative to the arm's + direction (probed at build).
  double lift_sign = 1.0, extend_sign = 1.0, grasp_slide_sign = 1.0, yaw_sign = 1.0;
  double yaw_rest_rad = 0.0;  // the T_Z spring's rest angle (ODE's raw PR angle)
  // The wrist's deflection (slide m, twist rad) after the last step and its rate over that step
  // (m/s, rad/s); the rate is 0 on the first step of a grip.
  Eigen::Vector2d last_deflection = Eigen::Vector2d::Zero();
  Eigen::Vector2d deflection_rate = Eigen::Vector2d::Zero();
  bool deflection_known = false;
  double sensor_to_grasp_m = 0.0;  // as built: world.wrist.sensor_to_grasp_m + the lever-arm error
  std::unique_ptr<detail::FtSensor> sensor;
  core::WheelOdometry odom;
  double gyro_bias_radps = 0.0;                  // drawn per rover (GyroConfig)
  std::unique_ptr<detail::Gaussian> gyro_noise;  // its white noise
  std::array<GeomInfo, 3> part_infos;  // chassis, arm link, wrist (collision.cc)
  double traction_scale = 1.0, traction_from_s = 0.0, traction_until_s = 0.0;  // slip fault
};

struct Beam {
  int id = 0;
  dBodyID body = nullptr;  // null for structure beams (static)
  dGeomID box = nullptr;
  std::array<dGeomID, 2> cones{nullptr, nullptr};
  std::array<GeomInfo, 3> infos;
  std::string where;
  int course = -1;
  /// Hole centres on top, beam frame y (the next course's cones); only structure beams have holes.
  std::array<double, 2> hole_y{0.0, 0.0};
  bool has_holes = false;
  int wall = -1;            // structure beams: the wall (0 front, counter-clockwise)
  core::Pose3 static_pose;  // for static beams
};

}  // namespace detail

struct World::Impl {
  using Vector3d = Eigen::Vector3d;
  using Rover = detail::Rover;
  using Wheel = detail::Wheel;
  using Beam = detail::Beam;
  using GeomInfo = detail::GeomInfo;
  using Softness = detail::Softness;

  HardwareErrors errors;  // the rovers' builds (hardware_errors.h), drawn before cfg is built
  WorldConfig cfg;        // as built: the given config with the drawn arm and wheel errors
  double dt = 0.005;
  double time = 0.0;
  std::int64_t steps = 0;
  unsigned long ode_seed = 0;

  dWorldID world = nullptr;
  dSpaceID dynamic_space = nullptr;
  dSpaceID static_space = nullptr;
  dJointGroupID contacts = nullptr;
  dHeightfieldDataID hf_data = nullptr;
  dGeomID terrain = nullptr;
  std::unique_ptr<detail::HeightMap> height;
  std::unique_ptr<detail::SoilMap> soil;
  std::unique_ptr<detail::RutMap> ruts;  // null: no ruts (world.ruts.depth_m = 0)
  std::vector<dReal> hf_samples;
  GeomInfo terrain_info{detail::GeomKind::kTerrain};
  std::array<GeomInfo, 2> support_infos{GeomInfo{detail::GeomKind::kSupport, -1, 0, -1},
                                        GeomInfo{detail::GeomKind::kSupport, -1, 1, -1}};
  // The robots' collision geoms (wheels, chassis, arm links, wrists): their own space, collided
  // with the walls and the rack only (collision.cc), after every other contact of the step.
  dSpaceID robot_space = nullptr;
  std::vector<ContactEpisode> contact_log;           // every robot/carried-beam contact episode
  struct OpenEpisode {
    std::string key;            // "body|other"
    std::size_t index = 0;      // into contact_log
    std::int64_t last_step = -1;
  };
  std::vector<OpenEpisode> open_episodes;
  std::deque<dJointFeedback> step_feedback;           // this step's logged contact joints ...
  std::vector<std::size_t> step_feedback_episode;     // ... and the episode each belongs to
  std::vector<dGeomID> supports;

  std::array<Rover, core::kRoverCount> rovers;
  std::vector<std::unique_ptr<Beam>> beams;

  Softness wheel_contact, beam_contact, joint_rows, arm_servo;
  Softness wrist_yaw, wrist_lateral, wrist_tilt;
  double max_joint_force = 0.0;
  bool direct_stepper = false;           // cfg.solver.stepper == "direct": dWorldStep
  // Least speed a wheel's force-dependent slip is computed at: the direct stepper's Dantzig LCP
  // needs every friction row regularised (a wheel at rest on a rover tied to the other by the
  // beam makes the rows redundant and the LCP fails), so solver.direct_rest_slip_speed_mps with
  // it, 0 with QuickStep (contact.cc).
  double rest_slip_speed_mps = 0.0;
  std::int64_t solver_failed_steps = 0;  // direct steps whose LCP failed

  Impl(const WorldConfig& config, double physics_dt);
  ~Impl();

  // world.cc
  void step_once();
  core::PlantTruth truth() const;
  static double kinetic_energy(dBodyID b);
  Eigen::Matrix3d team_rotation() const { return detail::yaw_matrix(cfg.start_yaw_rad); }
  double ground(double x, double y) const { return height->height(x, y); }
  /// The sand the wheels stand on: the pit's own ground, lowered by the ruts.
  double sand(double x, double y) const { return ruts ? ground(x, y) - ruts->depth_m(x, y) : ground(x, y); }

  // terrain (world.cc: the ODE heightfield built from the height map)
  void build_terrain(std::uint64_t seed, std::uint64_t furrow_seed, std::uint64_t heading_seed);
  double furrow_heading = 0.0;  // rad: the furrows' heading drawn for this pit

  // rover.cc
  void build_rovers(std::uint64_t kinematic_seed, std::uint64_t ripple_seed);
  void set_wheels(int r, const core::WheelCommand& cmd);
  void set_body_velocity(int r, const core::BodyVelocityCommand& v);
  void apply_wheels(Rover& rv);
  void update_odometry();
  void update_deflection_rates();  // after each step (Rover::deflection_rate)
  void reset_odometry(int r);

  // arm.cc
  void build_arm(int r, const Vector3d& grasp_p);
  void apply_arm_servos(Rover& rv);
  Vector3d grasp_point(const Rover& rv) const;
  void attach(int r, int beam_id);
  void relax_wrists();
  bool grip(int r);
  void release(int r);
  core::Wrench wrist_wrench(int r) const;  // from the compliant element's deflection
  core::Wrench joint_wrench(int r) const;  // ODE's joint feedback (the solver's answer)
  core::Wrench read_wrench(int r);
  Eigen::Vector2d wrist_deflection(int r) const;

  // beams.cc
  Beam& add_beam(const core::Pose3& pose, bool dynamic, const std::string& where);
  /// A free beam may come to rest (world.solver.rest_*); a carried one never does.
  void let_rest(const Beam& b, bool free) const;
  double structure_base_z() const { return ground(cfg.structure.x_m, cfg.structure.y_m); }
  double course_offset(int course) const;
  core::Pose3 wall_pose(int wall, int course) const;
  void build_structure();
  void build_storage();
  void build_carried_beam();
  core::BeamState beam_state(const Beam& b) const;
  bool holes_of(const Beam& lower, core::Pose3& pose, std::array<double, 2>& hole_y, int& course) const;

  // collision.cc
  void build_robot_geoms(int r);
  void steer_wheel_geoms();
  void collide_robots();
  static void robot_near_callback(void* data, dGeomID a, dGeomID b);
  void robot_collide(dGeomID a, dGeomID b);
  std::string geom_name(const GeomInfo& info) const;
  bool is_wall_or_rack(const GeomInfo& info) const;
  bool is_carried(const GeomInfo& info) const;
  void log_contact(dJointID j, const GeomInfo& a, const GeomInfo& b, const dContactGeom& where);
  /// The soft contact every beam, wall and rack contact gets (mu 0.6, beam_contact's ERP and
  /// CFM), attached between bodies a and b (0 for the static world); contact.cc, collision.cc.
  dJointID beam_contact_joint(const dContactGeom& where, dBodyID a, dBodyID b);
  void close_contact_step();

  // contact.cc
  static void near_callback(void* data, dGeomID a, dGeomID b);
  bool cone_in_hole(dGeomID cone, const Beam& lower) const;
  void collide(dGeomID a, dGeomID b);
  int terrain_contact(const Wheel& wh, const Rover& rv, dContactGeom* out) const;
  void wheel_contacts(int rover, int wheel);
  void compact_ruts();  // after a step: each loaded wheel's roll over it (ruts.h)
  void rolling_resistance(Rover& rv);
};

}  // namespace rcc::sim
