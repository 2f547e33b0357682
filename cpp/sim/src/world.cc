// The ODE world (see world.h for the physics summary).
#include "rcc/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include <ode/ode.h>

#include "terrain.h"

namespace rcc::sim {
namespace {

using core::RoverId;
using Eigen::Vector3d;

constexpr int kMaxWheelContacts = 4;
/// Wrist (gripper + sensor) body: not much lighter than the beam end it holds, or QuickStep's
/// unconverged solution lets the chain arm–wrist–beam stretch.
constexpr double kWristMassKg = 2.0;

constexpr int kMaxBeamContacts = 8;
constexpr double kSteerSettleRad = 3.0 * M_PI / 180.0;  // wheels wait for steering within this

enum class GeomKind { kTerrain, kWheel, kBeamBox, kBeamCone, kSupport };

struct GeomInfo {
  GeomKind kind = GeomKind::kSupport;
  int rover = -1;
  int wheel = -1;
  int beam = -1;
};

struct Softness {
  double erp = 0.2;
  double cfm = 1e-5;
};

/// erp = h·k/(h·k + c), cfm = 1/(h·k + c): a spring k and damper c, exact for the implicit step.
Softness soft(double k, double c, double h) {
  const double d = h * k + c;
  return {h * k / d, 1.0 / d};
}

Vector3d to_eigen(const dReal* v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d rotation_of(dBodyID body) {
  const dReal* r = dBodyGetRotation(body);
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void set_rotation(dBodyID body, const Eigen::Matrix3d& m) {
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0, m(1, 0), m(1, 1), m(1, 2), 0,
                m(2, 0), m(2, 1), m(2, 2), 0};
  dBodySetRotation(body, r);
}

core::Pose3 pose_of(dBodyID body) {
  core::Pose3 pose;
  pose.position_m = to_eigen(dBodyGetPosition(body));
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  return pose;
}

Eigen::Matrix3d yaw_matrix(double yaw) {
  return Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
}

double wrap_angle(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a < -M_PI) a += 2.0 * M_PI;
  return a;
}

/// ODE's global init once per process, and its per-thread collision data once per thread that
/// builds or steps a world (the executive steps on its own control thread).
void init_ode_for_this_thread() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

/// A wheel is a contact sphere on the chassis (no body): its steering angle is a rate-limited
/// servo state and its spin a velocity servo; the contact drives the chassis through a surface
/// velocity (dContactMotion2) along the rolling direction, limited by friction and by the drive
/// torque (mu2 = min(mu, torque limit / (r·N))). This keeps QuickStep well conditioned: no light
/// wheel bodies and no hinge2 chains between them and the chassis.
struct Wheel {
  dGeomID geom = nullptr;
  double x_m = 0.0, y_m = 0.0;  // nominal position in the rover frame
  double z_m = 0.0;             // wheel centre below the chassis centre (negative)
  double radius_m = 0.0;        // actual (with the kinematic error)
  double steer_target_rad = 0.0;
  double speed_target_radps = 0.0;
  double steer_rad = 0.0;       // actual steering angle (includes the offset error)
  double spin_radps = 0.0;      // actual wheel spin (the velocity servo's output)
  double spin_angle_rad = 0.0;  // integrated spin, for odometry
  double static_load_n = 1.0;
  GeomInfo info;
};

struct Rover {
  RoverConfig cfg;
  std::array<Wheel, core::kWheelCount> wheels;
  dBodyID chassis = nullptr;
  dBodyID extension = nullptr;  // arm link on the extension slider
  dBodyID wrist = nullptr;      // gripper + F/T sensor; its centre is the sensor origin
  dJointID extend_yaw = nullptr;    // PR chassis–extension: prismatic x (extension servo), rotoide z (T_Z spring)
  dJointID lift_joint = nullptr;    // slider extension–wrist, along z (lift servo)
  dJointID grasp = nullptr;         // PU wrist–beam: prismatic y (F_Y spring), universal x,y (tilt)
  int grasped_beam = -1;
  dJointFeedback grasp_feedback{};
  dJointFeedback lift_feedback{};
  core::ArmCommand arm_target;
  double lift_setpoint = 0.0, extend_setpoint = 0.0;
  double radius_error = 0.0;
  double steer_offset_rad = 0.0;
  /// ODE's sign of each joint position relative to the arm's + direction (probed at build).
  double lift_sign = 1.0, extend_sign = 1.0, grasp_slide_sign = 1.0;
  core::Wrench bias;
  detail::Gaussian noise{0};
  core::WheelOdometry odom;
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
  core::Pose3 static_pose;  // for static beams
};

}  // namespace

struct World::Impl {
  WorldConfig cfg;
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
  std::vector<dReal> hf_samples;
  GeomInfo terrain_info{GeomKind::kTerrain};
  GeomInfo support_info{GeomKind::kSupport};
  std::vector<dGeomID> supports;

  std::array<Rover, core::kRoverCount> rovers;
  std::vector<std::unique_ptr<Beam>> beams;

  Softness wheel_contact, beam_contact, joint_rows, arm_servo;
  Softness wrist_yaw, wrist_lateral, wrist_tilt, grasp_rows;
  double max_joint_force = 0.0;

  // ---------------------------------------------------------------- construction
  explicit Impl(const WorldConfig& config, double physics_dt) : cfg(config), dt(physics_dt) {
    core::validate_fields(cfg, "world");
    if (!(physics_dt > 0.0) || physics_dt > 0.02) {
      throw core::ConfigError("physics_dt_s = " + core::format_value(physics_dt) +
                              ": accepted (0, 0.02] s");
    }
    init_ode_for_this_thread();
    const std::uint64_t seed = static_cast<std::uint64_t>(cfg.seed);
    ode_seed = static_cast<unsigned long>(detail::mix_seed(seed, 6) & 0xffffffffull);

    world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -cfg.solver.gravity_mps2);
    dWorldSetQuickStepNumIterations(world, cfg.solver.quickstep_iterations);
    dWorldSetQuickStepW(world, cfg.solver.sor_w);
    joint_rows = soft(cfg.solver.joint_stiffness_n_per_m, cfg.solver.joint_damping_ns_per_m, dt);
    dWorldSetERP(world, joint_rows.erp);
    dWorldSetCFM(world, joint_rows.cfm);
    dWorldSetContactSurfaceLayer(world, 0.0005);
    dWorldSetContactMaxCorrectingVel(world, 0.5);
    dynamic_space = dSimpleSpaceCreate(nullptr);
    static_space = dSimpleSpaceCreate(nullptr);
    contacts = dJointGroupCreate(0);

    const TerrainConfig& t = cfg.terrain;
    wheel_contact = soft(t.contact_stiffness_n_per_m, t.contact_damping_ns_per_m, dt);
    beam_contact = soft(2.0e5, 2.0e3, dt);
    const WristConfig& w = cfg.wrist;
    wrist_yaw = soft(w.yaw_stiffness_nm_per_rad, w.yaw_damping_nms_per_rad, dt);
    wrist_lateral = soft(w.lateral_stiffness_n_per_m, w.lateral_damping_ns_per_m, dt);
    wrist_tilt = soft(w.tilt_stiffness_nm_per_rad, w.tilt_damping_nms_per_rad, dt);
    grasp_rows = joint_rows;
    arm_servo = joint_rows;

    build_terrain(detail::mix_seed(seed, 1));
    build_rovers(detail::mix_seed(seed, 2), detail::mix_seed(seed, 3));
    build_structure();
    build_storage();
    if (cfg.start_grasped) build_carried_beam();

    const int settle_steps = static_cast<int>(std::lround(cfg.solver.settle_time_s / dt));
    for (int i = 0; i < settle_steps; ++i) step_once();
    // The team starts "in formation with forces and torques minimized" (§4.1): the wrist springs
    // are re-zeroed at the settled pose, so the landing's locked-in twist (held by the wheels'
    // static friction) does not relax into a drift once the wheels roll.
    relax_wrists();
    for (int i = 0; i < settle_steps / 4; ++i) step_once();
    time = 0.0;
    for (int r = 0; r < core::kRoverCount; ++r) reset_odometry(r);
  }

  ~Impl() {
    if (contacts) dJointGroupDestroy(contacts);
    for (Rover& rv : rovers) {
      for (Wheel& wh : rv.wheels) {
        if (wh.geom) dGeomDestroy(wh.geom);
      }
    }
    if (static_space) dSpaceDestroy(static_space);   // destroys its geoms
    if (dynamic_space) dSpaceDestroy(dynamic_space);
    if (hf_data) dGeomHeightfieldDataDestroy(hf_data);
    if (world) dWorldDestroy(world);  // destroys bodies and joints
  }

  void build_terrain(std::uint64_t seed) {
    const TerrainConfig& t = cfg.terrain;
    std::vector<detail::Pad> pads = {{cfg.structure.x_m, cfg.structure.y_m, t.pad_radius_m},
                                     {cfg.storage.x_m, cfg.storage.y_m, t.pad_radius_m}};
    height = std::make_unique<detail::HeightMap>(t, seed, pads);
    const int n = height->samples();
    // ODE's heightfield is y-up, width along local x, depth along local z; rotated +90° about x
    // so local y -> world z and local z -> world -y. Sample (i along x, k along depth) is at
    // world (-S/2 + i·d, S/2 - k·d).
    hf_samples.resize(static_cast<std::size_t>(n) * n);
    for (int k = 0; k < n; ++k) {
      const int iy = n - 1 - k;
      for (int i = 0; i < n; ++i) hf_samples[static_cast<std::size_t>(k) * n + i] = height->at(i, iy);
    }
    hf_data = dGeomHeightfieldDataCreate();
    const double size = height->spacing_m() * (n - 1);
    dGeomHeightfieldDataBuildDouble(hf_data, hf_samples.data(), 0, size, size, n, n, 1.0, 0.0,
                                    1.0, 0);
    double lo = 0, hi = 0;
    for (dReal v : hf_samples) { lo = std::min(lo, v); hi = std::max(hi, v); }
    dGeomHeightfieldDataSetBounds(hf_data, lo - 0.01, hi + 0.01);
    terrain = dCreateHeightfield(static_space, hf_data, 1);
    dMatrix3 r;
    dRFromAxisAndAngle(r, 1, 0, 0, M_PI / 2.0);
    dGeomSetRotation(terrain, r);
    dGeomSetData(terrain, &terrain_info);
  }

  double ground(double x, double y) const { return height->height(x, y); }

  Eigen::Matrix3d team_rotation() const { return yaw_matrix(cfg.start_yaw_rad); }

  dBodyID make_box_body(const Vector3d& p, const Eigen::Matrix3d& rot, double mass,
                        const Vector3d& dims) {
    dBodyID b = dBodyCreate(world);
    dMass m;
    dMassSetBoxTotal(&m, mass, dims.x(), dims.y(), dims.z());
    dBodySetMass(b, &m);
    dBodySetPosition(b, p.x(), p.y(), p.z());
    set_rotation(b, rot);
    return b;
  }

  void build_rovers(std::uint64_t kinematic_seed, std::uint64_t sensor_seed) {
    detail::Gaussian kin(kinematic_seed);
    detail::Gaussian bias(sensor_seed);
    const double G = cfg.beam.grasp_spacing_m();
    const Eigen::Matrix3d R = team_rotation();
    const Vector3d centre(cfg.start_x_m, cfg.start_y_m, 0.0);
    for (int r = 0; r < core::kRoverCount; ++r) {
      Rover& rv = rovers[static_cast<std::size_t>(r)];
      rv.cfg = r == 0 ? cfg.srr : cfg.srr2k;
      const RoverConfig& c = rv.cfg;
      rv.radius_error = c.wheel_radius_bias + cfg.kinematic_error.wheel_radius_sigma * kin.normal();
      rv.steer_offset_rad = cfg.kinematic_error.steering_offset_sigma_rad * kin.normal();
      const FtSensorConfig& s = cfg.ft_sensor;
      rv.bias.force_n = Vector3d(bias.normal(), bias.normal(), bias.normal()) * s.force_bias_sigma_n;
      rv.bias.torque_nm =
          Vector3d(bias.normal(), bias.normal(), bias.normal()) * s.torque_bias_sigma_nm;
      rv.noise = detail::Gaussian(detail::mix_seed(static_cast<std::uint64_t>(cfg.seed), 4 + r));

      // Grasp point (world, xy) and the chassis centre behind it.
      const Vector3d grasp_xy = centre + R * Vector3d(0.0, r == 0 ? G / 2.0 : -G / 2.0, 0.0);
      const Vector3d chassis_xy = grasp_xy + R * Vector3d(-c.arm_reach_m, -c.gripper_offset_y_m, 0.0);
      const double actual_radius = c.wheel_radius_m * (1.0 + rv.radius_error);
      double ground_sum = 0.0;
      const double wx[4] = {c.wheelbase_m / 2, c.wheelbase_m / 2, -c.wheelbase_m / 2, -c.wheelbase_m / 2};
      const double wy[4] = {c.track_m / 2, -c.track_m / 2, c.track_m / 2, -c.track_m / 2};
      for (int i = 0; i < 4; ++i) {
        const Vector3d p = chassis_xy + R * Vector3d(wx[i], wy[i], 0.0);
        ground_sum += ground(p.x(), p.y());
      }
      const double ground_z = ground_sum / 4.0;
      const double axle_z = ground_z + actual_radius + 0.005;
      const Vector3d chassis_p(chassis_xy.x(), chassis_xy.y(), axle_z + c.chassis_above_axle_m);
      // The chassis carries the wheel masses (the wheels have no bodies of their own).
      rv.chassis = make_box_body(chassis_p, R, c.chassis_mass_kg + 4.0 * c.wheel_mass_kg,
                                 {c.chassis_length_m, c.chassis_width_m, c.chassis_height_m});
      const double total_mass = c.chassis_mass_kg + 4 * c.wheel_mass_kg + c.arm_mass_kg + kWristMassKg;
      for (int i = 0; i < 4; ++i) {
        Wheel& wh = rv.wheels[static_cast<std::size_t>(i)];
        wh.x_m = wx[i];
        wh.y_m = wy[i];
        wh.z_m = -c.chassis_above_axle_m;
        wh.radius_m = actual_radius;
        wh.static_load_n = (total_mass + 0.5 * cfg.beam.mass_kg) * cfg.solver.gravity_mps2 / 4.0;
        wh.geom = dCreateSphere(nullptr, actual_radius);  // in no space: wheel_contacts()
        dGeomSetBody(wh.geom, rv.chassis);
        dGeomSetOffsetPosition(wh.geom, wh.x_m, wh.y_m, wh.z_m);
        wh.info = {GeomKind::kWheel, r, i, -1};
        dGeomSetData(wh.geom, &wh.info);
        wh.steer_rad = wh.steer_target_rad + rv.steer_offset_rad;
      }

      // Arm: extension link on a slider (x), the wrist (gripper + sensor) on a PR joint (lift
      // along z, position servo; twist about z, the T_Z spring) with its centre at the sensor
      // origin, sensor_to_grasp_m behind the grasp point.
      const double l = cfg.wrist.sensor_to_grasp_m;
      const Vector3d grasp_p(grasp_xy.x(), grasp_xy.y(), ground_z + 0.005 + c.carry_height_m);
      const Vector3d sensor_p = grasp_p + R * Vector3d(-l, 0, 0);
      const Vector3d small(0.08, 0.08, 0.08);
      rv.extension = make_box_body(sensor_p + R * Vector3d(-0.10, 0, 0), R, c.arm_mass_kg, small);
      rv.wrist = make_box_body(sensor_p, R, kWristMassKg, small);

      const Vector3d ax = R * Vector3d::UnitX();
      const Vector3d az = R * Vector3d::UnitZ();
      // PR chassis–extension: prismatic x (extension servo), rotoide z through the sensor origin
      // (the T_Z spring). ODE's PR needs the two axes perpendicular.
      rv.extend_yaw = dJointCreatePR(world, nullptr);
      dJointAttach(rv.extend_yaw, rv.chassis, rv.extension);
      dJointSetPRAnchor(rv.extend_yaw, sensor_p.x(), sensor_p.y(), sensor_p.z());
      dJointSetPRAxis1(rv.extend_yaw, ax.x(), ax.y(), ax.z());
      dJointSetPRAxis2(rv.extend_yaw, az.x(), az.y(), az.z());
      set_spring_stop(rv.extend_yaw, dJointSetPRParam, 0, arm_servo);
      set_spring_stop(rv.extend_yaw, dJointSetPRParam, dParamGroup2, wrist_yaw);
      rv.extend_sign = probe_sign(rv.extension, ax, [&] { return dJointGetPRPosition(rv.extend_yaw); });
      // Slider extension–wrist: vertical lift servo.
      rv.lift_joint = dJointCreateSlider(world, nullptr);
      dJointAttach(rv.lift_joint, rv.extension, rv.wrist);
      dJointSetSliderAxis(rv.lift_joint, az.x(), az.y(), az.z());
      set_spring_stop(rv.lift_joint, dJointSetSliderParam, 0, arm_servo);
      dJointSetFeedback(rv.lift_joint, &rv.lift_feedback);
      rv.lift_sign = probe_sign(rv.wrist, az, [&] { return dJointGetSliderPosition(rv.lift_joint); });
      rv.arm_target = {};
    }
  }

  /// Sign of ODE's reading of a joint position when `body` moves along +axis (moves it 1 mm
  /// and back; no step is taken).
  template <class Read>
  static double probe_sign(dBodyID body, const Vector3d& axis, Read read) {
    const Vector3d p = to_eigen(dBodyGetPosition(body));
    const double before = read();
    const Vector3d q = p + 1e-3 * axis;
    dBodySetPosition(body, q.x(), q.y(), q.z());
    const double after = read();
    dBodySetPosition(body, p.x(), p.y(), p.z());
    return after > before ? 1.0 : -1.0;
  }

  template <class SetParam>
  static void set_spring_stop(dJointID j, SetParam set, int group, Softness s) {
    set(j, group + dParamLoStop, 0.0);
    set(j, group + dParamHiStop, 0.0);
    set(j, group + dParamStopERP, s.erp);
    set(j, group + dParamStopCFM, s.cfm);
    set(j, group + dParamBounce, 0.0);
  }

  // ---------------------------------------------------------------- beams
  Beam& add_beam(const core::Pose3& pose, bool dynamic, const std::string& where) {
    auto beam = std::make_unique<Beam>();
    Beam& b = *beam;
    b.id = static_cast<int>(beams.size());
    b.where = where;
    const core::BeamGeometry& g = cfg.beam;
    const Eigen::Matrix3d rot = pose.orientation.toRotationMatrix();
    dSpaceID space = dynamic ? dynamic_space : static_space;
    b.box = dCreateBox(space, g.width_m, g.length_m, g.height_m);
    b.infos[0] = {GeomKind::kBeamBox, -1, -1, b.id};
    dGeomSetData(b.box, &b.infos[0]);
    if (dynamic) {
      b.body = make_box_body(pose.position_m, rot, g.mass_kg, {g.width_m, g.length_m, g.height_m});
      dGeomSetBody(b.box, b.body);
      const double yc = g.length_m / 2.0 - g.cone_inset_m;
      for (int k = 0; k < 2; ++k) {
        // A cone as its flat-topped frustum's footprint (a square pad of the cone's diameter):
        // a beam resting on its cone tips then sits still instead of rolling off a 6 cm top.
        b.cones[static_cast<std::size_t>(k)] =
            dCreateBox(space, 2.0 * g.cone_radius_m, 2.0 * g.cone_radius_m, g.cone_height_m);
        dGeomSetBody(b.cones[static_cast<std::size_t>(k)], b.body);
        dGeomSetOffsetPosition(b.cones[static_cast<std::size_t>(k)], 0.0, k == 0 ? yc : -yc,
                               -g.height_m / 2.0 - g.cone_height_m / 2.0);
        b.infos[static_cast<std::size_t>(1 + k)] = {GeomKind::kBeamCone, -1, k, b.id};
        dGeomSetData(b.cones[static_cast<std::size_t>(k)], &b.infos[static_cast<std::size_t>(1 + k)]);
      }
    } else {
      const Vector3d& p = pose.position_m;
      dGeomSetPosition(b.box, p.x(), p.y(), p.z());
      dMatrix3 r = {rot(0, 0), rot(0, 1), rot(0, 2), 0, rot(1, 0), rot(1, 1), rot(1, 2), 0,
                    rot(2, 0), rot(2, 1), rot(2, 2), 0};
      dGeomSetRotation(b.box, r);
      b.static_pose = pose;
    }
    beams.push_back(std::move(beam));
    return b;
  }

  double structure_base_z() const { return ground(cfg.structure.x_m, cfg.structure.y_m); }

  double course_offset(int course) const {
    return (course % 2 == 1) ? cfg.structure.lateral_offset_m : 0.0;
  }

  /// Beam frame of wall `wall` (0 front, 1 right, 2 back, 3 left), course k, seated.
  core::Pose3 wall_pose(int wall, int course) const {
    const StructureConfig& s = cfg.structure;
    const Eigen::Matrix3d R = yaw_matrix(s.yaw_rad + wall * M_PI / 2.0);
    const Vector3d c(s.x_m, s.y_m, 0.0);
    core::Pose3 p;
    const Vector3d local(-s.side_m / 2.0, course_offset(course), 0.0);
    p.position_m = c + R * local;
    p.position_m.z() = structure_base_z() + cfg.beam.height_m * (course + 0.5);
    p.orientation = Eigen::Quaterniond(R);
    return p;
  }

  void build_structure() {
    const core::BeamGeometry& g = cfg.beam;
    const double yc = g.length_m / 2.0 - g.cone_inset_m;
    for (int course = 0; course < cfg.structure.courses_built; ++course) {
      for (int wall = 0; wall < 4; ++wall) {
        // Side walls sit half a course higher would need pads; all walls share course heights
        // and the corners stay open (side_m > beam length keeps the walls apart).
        Beam& b = add_beam(wall_pose(wall, course), false, "structure");
        b.course = course;
        b.has_holes = true;
        const double shift = course_offset(course + 1) - course_offset(course);
        b.hole_y = {yc + shift, -yc + shift};
      }
    }
  }

  void build_storage() {
    const StorageConfig& s = cfg.storage;
    const core::BeamGeometry& g = cfg.beam;
    const double base = ground(s.x_m, s.y_m);
    const double span = static_cast<double>(std::max(s.count, 1)) * s.spacing_m;
    for (int k = 0; k < 2; ++k) {
      const double y = s.y_m + (k == 0 ? 1.0 : -1.0) * (g.length_m / 2.0 - g.cone_inset_m - 0.12);
      dGeomID box = dCreateBox(static_space, span + 0.1, 0.1, s.support_height_m);
      dGeomSetPosition(box, s.x_m, y, base + s.support_height_m / 2.0);
      dGeomSetData(box, &support_info);
      supports.push_back(box);
    }
    for (int i = 0; i < s.count; ++i) {
      core::Pose3 p;
      p.position_m = Vector3d(s.x_m + (i - (s.count - 1) / 2.0) * s.spacing_m, s.y_m,
                              base + s.support_height_m + g.height_m / 2.0 + 0.0005);
      Beam& b = add_beam(p, true, "storage");
      dBodyDisable(b.body);  // rests until a gripper or a contact wakes it
    }
  }

  /// The gripper's grasp point: sensor_to_grasp_m ahead of the sensor origin (wrist centre).
  Vector3d grasp_point(const Rover& rv) const {
    return to_eigen(dBodyGetPosition(rv.wrist)) +
           rotation_of(rv.wrist) * Vector3d(cfg.wrist.sensor_to_grasp_m, 0.0, 0.0);
  }

  void build_carried_beam() {
    const Vector3d p_left = grasp_point(rovers[0]);
    const Vector3d p_right = grasp_point(rovers[1]);
    Vector3d y = (p_left - p_right).normalized();
    Vector3d x = team_rotation() * Vector3d::UnitX();
    x = (x - x.dot(y) * y).normalized();
    Eigen::Matrix3d rot;
    rot.col(0) = x;
    rot.col(1) = y;
    rot.col(2) = x.cross(y);
    core::Pose3 pose;
    pose.position_m = 0.5 * (p_left + p_right);
    pose.orientation = Eigen::Quaterniond(rot);
    Beam& b = add_beam(pose, true, "carried");
    for (int r = 0; r < core::kRoverCount; ++r) attach(r, b.id);
  }

  /// Grasp: a PU joint wrist–beam at the grasp point, holding the current relative pose: its
  /// prismatic axis (along the beam, the wrist's y) is the F_Y spring, its universal axes (x, y)
  /// the soft tilt springs. The beam's weight passes through the anchor, so the tilt springs only
  /// take the two rovers' differences in roll and pitch.
  void attach(int r, int beam_id) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    Beam& b = *beams[static_cast<std::size_t>(beam_id)];
    dBodyEnable(b.body);
    const Eigen::Matrix3d R = rotation_of(rv.wrist);
    const Vector3d g = grasp_point(rv);
    const Vector3d ax = R.col(0), ay = R.col(1);
    rv.grasp = dJointCreatePU(world, nullptr);
    dJointAttach(rv.grasp, rv.wrist, b.body);
    dJointSetPUAnchor(rv.grasp, g.x(), g.y(), g.z());
    dJointSetPUAxis1(rv.grasp, ax.x(), ax.y(), ax.z());
    dJointSetPUAxis2(rv.grasp, ay.x(), ay.y(), ay.z());
    dJointSetPUAxisP(rv.grasp, ay.x(), ay.y(), ay.z());
    set_spring_stop(rv.grasp, dJointSetPUParam, 0, wrist_tilt);
    set_spring_stop(rv.grasp, dJointSetPUParam, dParamGroup2, wrist_tilt);
    set_spring_stop(rv.grasp, dJointSetPUParam, dParamGroup3, wrist_lateral);
    std::memset(&rv.grasp_feedback, 0, sizeof rv.grasp_feedback);
    dJointSetFeedback(rv.grasp, &rv.grasp_feedback);
    // + deflection = the beam slid toward the gripper's +y
    rv.grasp_slide_sign = probe_sign(b.body, ay, [&] { return dJointGetPUPosition(rv.grasp); });
    rv.grasped_beam = beam_id;
    b.where = "carried";
  }

  void relax_wrists() {
    for (int r = 0; r < core::kRoverCount; ++r) {
      Rover& rv = rovers[static_cast<std::size_t>(r)];
      const double yaw = dJointGetPRAngle(rv.extend_yaw);
      dJointSetPRParam(rv.extend_yaw, dParamLoStop2, -dInfinity);
      dJointSetPRParam(rv.extend_yaw, dParamHiStop2, dInfinity);
      dJointSetPRParam(rv.extend_yaw, dParamLoStop2, yaw);
      dJointSetPRParam(rv.extend_yaw, dParamHiStop2, yaw);
      if (rv.grasp != nullptr) {
        const int beam = rv.grasped_beam;
        dJointDestroy(rv.grasp);
        rv.grasp = nullptr;
        attach(r, beam);
      }
    }
  }

  // ---------------------------------------------------------------- commands
  void set_wheels(int r, const core::WheelCommand& cmd) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    for (int i = 0; i < 4; ++i) {
      rv.wheels[static_cast<std::size_t>(i)].steer_target_rad = cmd.steer_rad[static_cast<std::size_t>(i)];
      rv.wheels[static_cast<std::size_t>(i)].speed_target_radps = cmd.speed_radps[static_cast<std::size_t>(i)];
    }
  }

  void set_body_velocity(int r, const core::BodyVelocityCommand& v) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    core::WheelCommand cmd;
    for (int i = 0; i < 4; ++i) {
      const Wheel& wh = rv.wheels[static_cast<std::size_t>(i)];
      const double vx = v.vx_mps - v.yaw_rate_radps * wh.y_m;
      const double vy = v.vy_mps + v.yaw_rate_radps * wh.x_m;
      double speed = std::hypot(vx, vy);
      double steer = wh.steer_target_rad;
      if (speed > 1e-7) {
        // of the two steer angles that give this velocity (the other one rolls backward), take
        // the one nearer the current target: a crab left after a crab right reverses the wheels
        // instead of turning them through 180°
        steer = std::atan2(vy, vx);
        const double flipped = wrap_angle(steer + M_PI);
        if (std::abs(wrap_angle(flipped - wh.steer_target_rad)) <
            std::abs(wrap_angle(steer - wh.steer_target_rad)) - 1e-9) {
          steer = flipped;
          speed = -speed;
        }
      } else {
        speed = 0.0;
      }
      cmd.steer_rad[static_cast<std::size_t>(i)] = steer;
      cmd.speed_radps[static_cast<std::size_t>(i)] = speed / rv.cfg.wheel_radius_m;
    }
    set_wheels(r, cmd);
  }

  // ---------------------------------------------------------------- stepping
  void apply_controls() {
    for (Rover& rv : rovers) {
      const RoverConfig& c = rv.cfg;
      // Steering: position servo (gain, rate limit) on the steering angle; the per-run offset
      // error means the wheel points steer_offset_rad away from what the rover commands.
      bool steering_settled = true;
      for (Wheel& wh : rv.wheels) {
        const double target = wh.steer_target_rad + rv.steer_offset_rad;
        const double error = wrap_angle(target - wh.steer_rad);
        if (std::abs(error) > kSteerSettleRad) steering_settled = false;
        const double rate = std::clamp(c.steer_gain_per_s * error, -c.steer_rate_limit_radps,
                                       c.steer_rate_limit_radps);
        wh.steer_rad = wrap_angle(wh.steer_rad + rate * dt);
      }
      // Wheels wait for the steering before they roll (as the rovers' motion layer does).
      for (Wheel& wh : rv.wheels) wh.spin_radps = steering_settled ? wh.speed_target_radps : 0.0;

      // Rolling resistance of sand at each wheel: C_rr·N against the rolling velocity.
      const Eigen::Matrix3d R = rotation_of(rv.chassis);
      for (Wheel& wh : rv.wheels) {
        const Vector3d d = R * Vector3d(std::cos(wh.steer_rad), std::sin(wh.steer_rad), 0.0);
        const Vector3d p = to_eigen(dBodyGetPosition(rv.chassis)) +
                           R * Vector3d(wh.x_m, wh.y_m, wh.z_m - wh.radius_m);
        dVector3 v;
        dBodyGetPointVel(rv.chassis, p.x(), p.y(), p.z(), v);
        const double roll = to_eigen(v).dot(d);
        const Vector3d f = -cfg.terrain.rolling_resistance * wh.static_load_n *
                           std::tanh(roll / 1e-3) * d;
        dBodyAddForceAtPos(rv.chassis, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
      }

      // Arm position servos: each joint holds a setpoint with a stiff stop (lo = hi) that moves
      // toward the target at most arm_speed_mps (the rate limit). A stop row corrects position
      // error every step; a velocity motor under QuickStep's unconverged solution let the arm sag.
      auto servo = [&](dJointID j, auto set_param, auto get_param, double& setpoint, double target,
                       double lo, double hi, double sign) {
        const double goal = std::clamp(target, lo, hi);
        const double max_step = c.arm_speed_mps * dt;
        setpoint += std::clamp(goal - setpoint, -max_step, max_step);
        const double raw = sign * setpoint;
        if (raw >= get_param(j, dParamHiStop)) {  // keep lo <= hi while moving both
          set_param(j, dParamHiStop, raw);
          set_param(j, dParamLoStop, raw);
        } else {
          set_param(j, dParamLoStop, raw);
          set_param(j, dParamHiStop, raw);
        }
      };
      servo(rv.lift_joint, dJointSetSliderParam, dJointGetSliderParam, rv.lift_setpoint,
            rv.arm_target.lift_m, c.lift_min_m, c.lift_max_m, rv.lift_sign);
      servo(rv.extend_yaw, dJointSetPRParam, dJointGetPRParam, rv.extend_setpoint,
            rv.arm_target.extend_m, c.extend_min_m, c.extend_max_m, rv.extend_sign);
    }
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    static_cast<Impl*>(data)->collide(a, b);
  }

  bool cone_in_hole(dGeomID cone, const Beam& lower) const {
    if (!lower.has_holes) return false;
    const Vector3d c = to_eigen(dGeomGetPosition(cone));
    const core::Pose3& p = lower.static_pose;
    for (double hy : lower.hole_y) {
      const Vector3d hole = p.position_m + p.orientation * Vector3d(0.0, hy, 0.0);
      if (std::hypot(c.x() - hole.x(), c.y() - hole.y()) < cfg.beam.capture_tolerance_m) return true;
    }
    return false;
  }

  void collide(dGeomID a, dGeomID b) {
    dBodyID ba = dGeomGetBody(a);
    dBodyID bb = dGeomGetBody(b);
    if (ba == bb) return;
    const bool a_active = ba != nullptr && dBodyIsEnabled(ba);
    const bool b_active = bb != nullptr && dBodyIsEnabled(bb);
    if (!a_active && !b_active) return;
    auto* ia = static_cast<GeomInfo*>(dGeomGetData(a));
    auto* ib = static_cast<GeomInfo*>(dGeomGetData(b));
    if (ia == nullptr || ib == nullptr) return;
    if (ia->kind == GeomKind::kWheel || ib->kind == GeomKind::kWheel) return;  // see wheel_contacts
    // beams (box, cones) against terrain, supports and other beams
    if (ia->kind == GeomKind::kBeamCone && ib->kind == GeomKind::kBeamBox &&
        cone_in_hole(a, *beams[static_cast<std::size_t>(ib->beam)])) return;
    if (ib->kind == GeomKind::kBeamCone && ia->kind == GeomKind::kBeamBox &&
        cone_in_hole(b, *beams[static_cast<std::size_t>(ia->beam)])) return;
    dContactGeom geoms[kMaxBeamContacts];
    const int n = dCollide(a, b, kMaxBeamContacts, geoms, sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) {
      dContact c{};
      c.geom = geoms[i];
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = 0.6;
      c.surface.soft_erp = beam_contact.erp;
      c.surface.soft_cfm = beam_contact.cfm;
      dJointID j = dJointCreateContact(world, contacts, &c);
      dJointAttach(j, ba, bb);
    }
  }

  /// Wheel–sand contact, computed from the height map rather than ODE's heightfield collider
  /// (which let a sphere fall through at some cell edges): one contact per wheel at the point
  /// below the wheel centre along the local terrain normal (bumps are much wider than a wheel).
  int terrain_contact(const Wheel& wh, const Rover& rv, dContactGeom* out) const {
    const Vector3d c = to_eigen(dBodyGetPosition(rv.chassis)) +
                       rotation_of(rv.chassis) * Vector3d(wh.x_m, wh.y_m, wh.z_m);
    const double e = 0.5 * height->spacing_m();
    const double hx = (ground(c.x() + e, c.y()) - ground(c.x() - e, c.y())) / (2 * e);
    const double hy = (ground(c.x(), c.y() + e) - ground(c.x(), c.y() - e)) / (2 * e);
    const Vector3d n = Vector3d(-hx, -hy, 1.0).normalized();
    const double clearance = (c.z() - ground(c.x(), c.y())) * n.z();
    const double depth = wh.radius_m - clearance;
    if (depth <= 0.0) return 0;
    const Vector3d p = c - n * (wh.radius_m - 0.5 * depth);
    *out = dContactGeom{};
    for (int k = 0; k < 3; ++k) {
      out->pos[k] = p[k];
      out->normal[k] = n[k];  // points from the ground into the wheel (body1)
    }
    out->depth = depth;
    out->g1 = wh.geom;
    out->g2 = terrain;
    return 1;
  }

  void wheel_contacts(int rover, int wheel) {
    Rover& rv = rovers[static_cast<std::size_t>(rover)];
    Wheel& wh = rv.wheels[static_cast<std::size_t>(wheel)];
    dContactGeom geoms[kMaxWheelContacts];
    const int n = terrain_contact(wh, rv, geoms);
    if (n == 0) return;
    const Eigen::Matrix3d R = rotation_of(rv.chassis);
    const Vector3d roll_dir = R * Vector3d(std::cos(wh.steer_rad), std::sin(wh.steer_rad), 0.0);
    const Vector3d axle = R * Vector3d(-std::sin(wh.steer_rad), std::cos(wh.steer_rad), 0.0);
    const double surface_speed = wh.spin_radps * wh.radius_m;  // actual radius: the error
    const TerrainConfig& t = cfg.terrain;
    // ODE slip is a velocity per unit force; the n contacts of a wheel act in parallel.
    const double per_n = std::abs(surface_speed) / wh.static_load_n * n;
    const double traction_mu =
        std::min(t.friction_mu, rv.cfg.wheel_torque_limit_nm / (wh.radius_m * wh.static_load_n));
    const double slip = time >= rv.traction_from_s && time < rv.traction_until_s ? rv.traction_scale : 1.0;
    for (int i = 0; i < n; ++i) {
      dContact c{};
      c.geom = geoms[i];
      const Vector3d normal = to_eigen(c.geom.normal);
      Vector3d f1 = axle - axle.dot(normal) * normal;
      if (f1.norm() < 1e-6) f1 = normal.unitOrthogonal();
      f1.normalize();
      const Vector3d f2 = normal.cross(f1);  // ODE's second friction direction
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1 |
                       dContactMu2 | dContactSlip1 | dContactSlip2 | dContactMotion2;
      c.surface.mu = t.friction_mu * slip;     // along the axle (sideways)
      c.surface.mu2 = traction_mu * slip;      // along the rolling direction: drive torque limit
      c.surface.soft_erp = wheel_contact.erp;
      c.surface.soft_cfm = wheel_contact.cfm * n;
      c.surface.slip1 = t.lateral_slip_per_traction * per_n;
      c.surface.slip2 = t.slip_per_traction * per_n;
      // surface velocity of the wheel (body1) relative to the sand along f2 (checked by the
      // tests: a forward command drives forward at the commanded speed less slip)
      c.surface.motion2 = surface_speed * f2.dot(roll_dir);
      c.fdir1[0] = f1.x();
      c.fdir1[1] = f1.y();
      c.fdir1[2] = f1.z();
      dJointID j = dJointCreateContact(world, contacts, &c);
      dJointAttach(j, rv.chassis, nullptr);
    }
  }

  void step_once() {
    init_ode_for_this_thread();
    apply_controls();
    for (int r = 0; r < core::kRoverCount; ++r) {
      for (int i = 0; i < core::kWheelCount; ++i) wheel_contacts(r, i);
    }
    dSpaceCollide(dynamic_space, this, &near_callback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(dynamic_space), reinterpret_cast<dGeomID>(static_space),
                   this, &near_callback);
    dRandSetSeed(ode_seed);
    dWorldQuickStep(world, dt);
    ode_seed = dRandGetSeed();
    dJointGroupEmpty(contacts);
    time += dt;
    ++steps;
    update_odometry();
    max_joint_force = 0.0;
    for (const Rover& rv : rovers) {
      max_joint_force = std::max(max_joint_force, to_eigen(rv.lift_feedback.f1).norm());
      if (rv.grasp) max_joint_force = std::max(max_joint_force, to_eigen(rv.grasp_feedback.f1).norm());
    }
  }

  /// Wheel odometry: the encoders (spin, steering) with the nominal radius and no knowledge of
  /// the steering offset, least squares for the chassis velocity, integrated.
  void update_odometry() {
    for (Rover& rv : rovers) {
      double sx = 0, sy = 0, sw = 0, sr2 = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        Wheel& wh = rv.wheels[i];
        wh.spin_angle_rad += wh.spin_radps * dt;
        const double steer = wh.steer_rad - rv.steer_offset_rad;
        const double v = wh.spin_radps * rv.cfg.wheel_radius_m;
        const double vx = v * std::cos(steer), vy = v * std::sin(steer);
        sx += vx;
        sy += vy;
        sw += -wh.y_m * vx + wh.x_m * vy;
        sr2 += wh.x_m * wh.x_m + wh.y_m * wh.y_m;
        rv.odom.wheel_angle_rad[i] = wh.spin_angle_rad;
        rv.odom.steer_rad[i] = steer;
      }
      const double vx = sx / 4.0, vy = sy / 4.0, w = sw / sr2;
      const double c = std::cos(rv.odom.yaw_rad), s = std::sin(rv.odom.yaw_rad);
      rv.odom.x_m += (c * vx - s * vy) * dt;
      rv.odom.y_m += (s * vx + c * vy) * dt;
      rv.odom.yaw_rad = wrap_angle(rv.odom.yaw_rad + w * dt);
      rv.odom.distance_m += std::hypot(vx, vy) * dt;
      rv.odom.arm_position_m = {rv.lift_sign * dJointGetSliderPosition(rv.lift_joint),
                                rv.extend_sign * dJointGetPRPosition(rv.extend_yaw)};
    }
  }

  void reset_odometry(int r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    rv.odom.x_m = rv.odom.y_m = rv.odom.yaw_rad = rv.odom.distance_m = 0.0;
  }

  // ---------------------------------------------------------------- sensing
  core::Wrench true_wrench(int r) const {
    const Rover& rv = rovers[static_cast<std::size_t>(r)];
    core::Wrench w;
    if (rv.grasp == nullptr) return w;
    // Force and torque the grasp joint applies to the wrist (body1): the load the beam puts on
    // the gripper. ODE gives the torque about body1's centre, which is the sensor origin; both
    // are then expressed in the sensor (wrist) frame.
    const Eigen::Matrix3d R = rotation_of(rv.wrist);
    w.force_n = R.transpose() * to_eigen(rv.grasp_feedback.f1);
    w.torque_nm = R.transpose() * to_eigen(rv.grasp_feedback.t1);
    return w;
  }

  core::Wrench read_wrench(int r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    core::Wrench w = true_wrench(r);
    const FtSensorConfig& s = cfg.ft_sensor;
    for (int k = 0; k < 3; ++k) {
      w.force_n[k] = std::clamp(w.force_n[k] + rv.bias.force_n[k] + s.force_noise_n * rv.noise.normal(),
                                -s.force_range_n, s.force_range_n);
      w.torque_nm[k] =
          std::clamp(w.torque_nm[k] + rv.bias.torque_nm[k] + s.torque_noise_nm * rv.noise.normal(),
                     -s.torque_range_nm, s.torque_range_nm);
    }
    return w;
  }

  bool grip(int r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    if (rv.grasp != nullptr) return true;
    const Vector3d g = grasp_point(rv);
    const double G = cfg.beam.grasp_spacing_m() / 2.0;
    double best = cfg.wrist.grasp_reach_m;
    int best_id = -1;
    for (const auto& b : beams) {
      if (b->body == nullptr) continue;
      const core::Pose3 p = pose_of(b->body);
      for (double side : {G, -G}) {
        const double d = (p.position_m + p.orientation * Vector3d(0, side, 0) - g).norm();
        if (d < best) { best = d; best_id = b->id; }
      }
    }
    if (best_id < 0) return false;
    attach(r, best_id);
    return true;
  }

  void release(int r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    if (rv.grasp == nullptr) return;
    dJointDestroy(rv.grasp);
    rv.grasp = nullptr;
    const int id = rv.grasped_beam;
    rv.grasped_beam = -1;
    const bool still_held = std::any_of(rovers.begin(), rovers.end(),
                                        [&](const Rover& o) { return o.grasped_beam == id; });
    if (!still_held) beams[static_cast<std::size_t>(id)]->where = "free";
  }

  // ---------------------------------------------------------------- truth
  core::BeamState beam_state(const Beam& b) const {
    core::BeamState s;
    s.id = b.id;
    s.where = b.where;
    s.course = b.course;
    s.pose = b.body ? pose_of(b.body) : b.static_pose;
    if (b.where == "structure") {
      s.seated = true;
    } else if (b.where == "free") {
      const core::BeamGeometry& g = cfg.beam;
      const double yc = g.length_m / 2.0 - g.cone_inset_m;
      for (const auto& lower : beams) {
        if (!lower->has_holes) continue;
        const core::Pose3& lp = lower->static_pose;
        const double gap = (s.pose.position_m.z() - g.height_m / 2.0) -
                           (lp.position_m.z() + g.height_m / 2.0);
        if (std::abs(gap) > 0.004) continue;
        bool all = true;
        for (double cy : {yc, -yc}) {
          const Vector3d cone = s.pose.position_m + s.pose.orientation * Vector3d(0, cy, 0);
          bool found = false;
          for (double hy : lower->hole_y) {
            const Vector3d hole = lp.position_m + lp.orientation * Vector3d(0, hy, 0);
            found = found || std::hypot(cone.x() - hole.x(), cone.y() - hole.y()) <
                                 g.capture_tolerance_m;
          }
          all = all && found;
        }
        if (all) {
          s.seated = true;
          s.course = lower->course + 1;
        }
      }
    }
    return s;
  }

  core::PlantTruth truth() const {
    core::PlantTruth t;
    t.time_s = time;
    double energy = 0.0;
    for (int r = 0; r < core::kRoverCount; ++r) {
      const Rover& rv = rovers[static_cast<std::size_t>(r)];
      core::RoverTruth& rt = t.rovers[static_cast<std::size_t>(r)];
      rt.chassis = pose_of(rv.chassis);
      rt.linear_velocity_mps = to_eigen(dBodyGetLinearVel(rv.chassis));
      rt.angular_velocity_radps = to_eigen(dBodyGetAngularVel(rv.chassis));
      rt.gripper = pose_of(rv.wrist);
      rt.wrist_wrench = true_wrench(r);
      rt.wrist_deflection = {rv.grasp ? rv.grasp_slide_sign * dJointGetPUPosition(rv.grasp) : 0.0,
                             dJointGetPRAngle(rv.extend_yaw)};
      rt.gripping = rv.grasp != nullptr;
      rt.wheel_radius_error = rv.radius_error;
      rt.steering_offset_rad = rv.steer_offset_rad;
      for (dBodyID b : {rv.chassis, rv.extension, rv.wrist}) energy += kinetic_energy(b);
    }
    for (const auto& b : beams) {
      t.beams.push_back(beam_state(*b));
      if (b->body && dBodyIsEnabled(b->body)) energy += kinetic_energy(b->body);
    }
    t.kinetic_energy_j = energy;
    t.max_joint_force_n = max_joint_force;
    return t;
  }

  static double kinetic_energy(dBodyID b) {
    dMass m;
    dBodyGetMass(b, &m);
    const Vector3d v = to_eigen(dBodyGetLinearVel(b));
    const Eigen::Matrix3d R = rotation_of(b);
    const Vector3d w = R.transpose() * to_eigen(dBodyGetAngularVel(b));
    Eigen::Matrix3d I;
    I << m.I[0], m.I[1], m.I[2], m.I[4], m.I[5], m.I[6], m.I[8], m.I[9], m.I[10];
    return 0.5 * m.mass * v.squaredNorm() + 0.5 * w.dot(I * w);
  }
};

// ------------------------------------------------------------------ World

namespace {
int index_of(RoverId rover) {
  const int r = static_cast<int>(rover);
  if (r < 0 || r >= core::kRoverCount) throw std::invalid_argument("unknown rover id " + std::to_string(r));
  return r;
}
}  // namespace

World::World(const WorldConfig& config, double physics_dt_s)
    : impl_(std::make_unique<Impl>(config, physics_dt_s)) {}
World::~World() = default;

void World::command_body_velocity(RoverId rover, const core::BodyVelocityCommand& command) {
  impl_->set_body_velocity(index_of(rover), command);
}
void World::command_wheels(RoverId rover, const core::WheelCommand& command) {
  impl_->set_wheels(index_of(rover), command);
}
void World::command_arm(RoverId rover, const core::ArmCommand& command) {
  impl_->rovers[static_cast<std::size_t>(index_of(rover))].arm_target = command;
}
bool World::grip(RoverId rover) { return impl_->grip(index_of(rover)); }
void World::release(RoverId rover) { impl_->release(index_of(rover)); }

void World::step(double dt_s) {
  if (std::abs(dt_s - impl_->dt) > 1e-12) {
    throw std::invalid_argument("World::step(" + core::format_value(dt_s) +
                                "): the world was built for physics_dt_s = " +
                                core::format_value(impl_->dt));
  }
  impl_->step_once();
}
double World::time_s() const { return impl_->time; }

void World::set_traction_scale(RoverId rover, double scale, double from_s, double until_s) {
  Rover& rv = impl_->rovers[static_cast<std::size_t>(index_of(rover))];
  rv.traction_scale = std::clamp(scale, 0.0, 1.0);
  rv.traction_from_s = from_s;
  rv.traction_until_s = until_s;
}

core::Wrench World::read_wrench(RoverId rover) { return impl_->read_wrench(index_of(rover)); }
core::WheelOdometry World::odometry(RoverId rover) const {
  return impl_->rovers[static_cast<std::size_t>(index_of(rover))].odom;
}
void World::reset_odometry(RoverId rover) { impl_->reset_odometry(index_of(rover)); }
core::Pose3 World::chassis_pose(RoverId rover) const {
  return pose_of(impl_->rovers[static_cast<std::size_t>(index_of(rover))].chassis);
}
std::vector<core::BeamState> World::beams() const {
  std::vector<core::BeamState> out;
  for (const auto& b : impl_->beams) out.push_back(impl_->beam_state(*b));
  return out;
}
core::PlantTruth World::truth() const { return impl_->truth(); }
const WorldConfig& World::config() const { return impl_->cfg; }
double World::physics_dt_s() const { return impl_->dt; }
double World::terrain_height(double x_m, double y_m) const { return impl_->ground(x_m, y_m); }
core::Pose3 World::structure_slot_pose(int course) const { return impl_->wall_pose(0, course); }
core::Wrench World::true_wrench(RoverId rover) const { return impl_->true_wrench(index_of(rover)); }
std::int64_t World::step_count() const { return impl_->steps; }

namespace {
void mix(std::uint64_t& h, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 8; ++i) {
    h ^= (bits >> (8 * i)) & 0xffu;
    h *= 1099511628211ull;
  }
}
void mix(std::uint64_t& h, const core::Pose3& p) {
  for (int k = 0; k < 3; ++k) mix(h, p.position_m[k]);
  mix(h, p.orientation.w());
  mix(h, p.orientation.x());
  mix(h, p.orientation.y());
  mix(h, p.orientation.z());
}
}  // namespace

std::uint64_t hash_truth(const core::PlantTruth& t, std::uint64_t h) {
  mix(h, t.time_s);
  for (const core::RoverTruth& r : t.rovers) {
    mix(h, r.chassis);
    mix(h, r.gripper);
    for (int k = 0; k < 3; ++k) {
      mix(h, r.linear_velocity_mps[k]);
      mix(h, r.angular_velocity_radps[k]);
      mix(h, r.wrist_wrench.force_n[k]);
      mix(h, r.wrist_wrench.torque_nm[k]);
    }
    mix(h, r.wrist_deflection[0]);
    mix(h, r.wrist_deflection[1]);
  }
  for (const core::BeamState& b : t.beams) {
    mix(h, b.pose);
    mix(h, b.seated ? 1.0 : 0.0);
  }
  mix(h, t.kinetic_energy_j);
  return h;
}

}  // namespace rcc::sim
