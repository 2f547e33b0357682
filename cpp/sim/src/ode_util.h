// Small ODE helpers shared by the rooms of the world (internal to rcc_sim): conversions between
// ODE's arrays and Eigen, and the one rule for every spring in the world.
//
// Springs: a physical spring k and damper c become ODE's ERP/CFM for the step h as
//   erp = h·k / (h·k + c),   cfm = 1 / (h·k + c),
// exact for ODE's implicit step: the constraint force after the step is −k·x_new − c·v_new, with
// x_new and v_new the position and velocity at the end of the step. So a spring's force can be
// read back from its deflection (what a strain-gauge sensor does) without the solver's residual.
#pragma once

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <mutex>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "rcc/core/plant.h"

namespace rcc::sim::detail {

struct Softness {
  double erp = 0.2;
  double cfm = 1e-5;
};

inline Softness soft(double k, double c, double h) {
  const double d = h * k + c;
  return {h * k / d, 1.0 / d};
}

inline Eigen::Vector3d to_eigen(const dReal* v) { return {v[0], v[1], v[2]}; }

inline Eigen::Matrix3d rotation_of(dBodyID body) {
  const dReal* r = dBodyGetRotation(body);
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

inline void set_rotation(dBodyID body, const Eigen::Matrix3d& m) {
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0, m(1, 0), m(1, 1), m(1, 2), 0,
                m(2, 0), m(2, 1), m(2, 2), 0};
  dBodySetRotation(body, r);
}

inline core::Pose3 pose_of(dBodyID body) {
  core::Pose3 pose;
  pose.position_m = to_eigen(dBodyGetPosition(body));
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  return pose;
}

inline Eigen::Matrix3d yaw_matrix(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

inline double wrap_angle(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a < -M_PI) a += 2.0 * M_PI;
  return a;
}

/// ODE's "LCP internal error" messages (dWorldStep's Dantzig solver gave up and zeroed the rows
/// it had not solved) counted on the calling thread, the one that steps the world.
inline std::int64_t& lcp_failure_counter() {
  thread_local std::int64_t count = 0;
  return count;
}

/// ODE's message handler: LCP failures are counted (World::solver_failed_steps reports them);
/// every other message is printed as ODE's default handler prints it.
inline void count_or_print_ode_message(int errnum, const char* msg, va_list ap) {
  if (errnum == d_ERR_LCP) {
    ++lcp_failure_counter();
    return;
  }
  std::fprintf(stderr, "ODE Message %d: ", errnum);
  std::vfprintf(stderr, msg, ap);
  std::fprintf(stderr, "\n");
}

/// ODE's global init once per process, and its per-thread collision data once per thread that
/// builds or steps a world (the executive steps on its own control thread).
inline void init_ode_for_this_thread() {
  static std::once_flag flag;
  std::call_once(flag, [] {
    dInitODE2(0);
    dSetMessageHandler(&count_or_print_ode_message);
  });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

inline dBodyID make_box_body(dWorldID world, const Eigen::Vector3d& p, const Eigen::Matrix3d& rot,
                             double mass, const Eigen::Vector3d& dims) {
  dBodyID b = dBodyCreate(world);
  dMass m;
  dMassSetBoxTotal(&m, mass, dims.x(), dims.y(), dims.z());
  dBodySetMass(b, &m);
  dBodySetPosition(b, p.x(), p.y(), p.z());
  set_rotation(b, rot);
  return b;
}

/// A joint axis held at `at` (lo = hi stop) with the softness of a spring: the spring's rest
/// position is `at`.
template <class SetParam>
void set_spring_stop(dJointID j, SetParam set, int group, Softness s, double at = 0.0) {
  set(j, group + dParamLoStop, -dInfinity);
  set(j, group + dParamHiStop, dInfinity);
  set(j, group + dParamLoStop, at);
  set(j, group + dParamHiStop, at);
  set(j, group + dParamStopERP, s.erp);
  set(j, group + dParamStopCFM, s.cfm);
  set(j, group + dParamBounce, 0.0);
}

/// Sign of ODE's reading of a joint position when `body` moves along +axis (moves it 1 mm and
/// back; no step is taken).
template <class Read>
double probe_sign(dBodyID body, const Eigen::Vector3d& axis, Read read) {
  const Eigen::Vector3d p = to_eigen(dBodyGetPosition(body));
  const double before = read();
  const Eigen::Vector3d q = p + 1e-3 * axis;
  dBodySetPosition(body, q.x(), q.y(), q.z());
  const double after = read();
  dBodySetPosition(body, p.x(), p.y(), p.z());
  return after > before ? 1.0 : -1.0;
}

}  // namespace rcc::sim::detail
