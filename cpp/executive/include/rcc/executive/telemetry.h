// What the control thread hands to the LCM I/O thread: fixed-size records pushed into SPSC rings
// (no allocation, no blocking on the control path). The I/O thread turns them into LCM messages
// (lcm_types/) and publishes them; a full ring drops records and counts them.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "rcc/core/plant.h"
#include "rcc/core/safety_monitor.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/spsc_ring.h"

namespace rcc::executive {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z

inline Vec3 to_vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Simulated seconds to the messages' utime (µs, rounded to the nearest).
inline int64_t to_utime(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

/// A wrench as plain numbers (Eigen types are not trivially copyable).
struct WrenchValues {
  Vec3 force_n{};
  Vec3 torque_nm{};
  static WrenchValues of(const core::Wrench& w) { return {to_vec3(w.force_n), to_vec3(w.torque_nm)}; }
};

enum class Role : int8_t { kLeader = 0, kFollower = 1 };  // = rover_status_t::ROLE_*

/// rover_status_t::MODE_*
enum class RoverMode : int8_t {
  kIdle = 0, kDrive = 1, kCrab = 2, kTurn = 3, kIndependentDrive = 4, kArm = 5,
  kWaitingStart = 6, kStopped = 7, kIndependentCrab = 8,
  kIndependentTurn = 9,
};

/// The F/T samples of one rover during one action tick (or kMaxSamples of them).
struct WrenchBatchRecord {
  static constexpr int kMaxSamples = 50;
  int8_t rover;
  int64_t first_sample_index;
  int n;
  std::array<int64_t, kMaxSamples> utime;
  std::array<WrenchValues, kMaxSamples> wrench;
  std::array<bool, kMaxSamples> saturated;
};

struct RoverStatusRecord {
  int64_t utime;
  int8_t rover;
  Role role;
  RoverMode mode;
  int64_t tick;
  double base_velocity_mps;
  double commanded_velocity_mps;
  double actual_velocity_mps;
  double pi_error;
  double pi_integral;
  double pi_output_mps;
  WrenchValues mean;
  double reference_force_y_n;
  double reference_torque_z_nm;
  double odometry_m;
  bool tripped;
  core::SafetyStop stop;
};

struct SafetyRecord {
  int64_t utime;
  int8_t rover;
  core::SafetyStop stop;
};

/// Truth of the world, copied into fixed arrays at the truth rate.
struct TruthRecord {
  static constexpr int kMaxBodies = 24;
  int64_t utime;
  int64_t step;
  int n_bodies;
  std::array<std::array<char, 24>, kMaxBodies> names;
  std::array<Vec3, kMaxBodies> position_m;
  std::array<Quat, kMaxBodies> quaternion_wxyz;
  std::array<Vec3, kMaxBodies> linear_velocity_mps;
  std::array<Vec3, kMaxBodies> angular_velocity_radps;
  std::array<bool, kMaxBodies> seated;  // beams: seated in the structure (core::BeamState::seated)
  static constexpr int kMaxContacts = 8;  // the latest episodes; contact_episodes counts them all
  int contact_episodes;
  int n_contacts;
  std::array<std::array<char, 48>, kMaxContacts> contact_pairs;  // "body|other"
  std::array<double, kMaxContacts> contact_start_s;
  std::array<double, kMaxContacts> contact_peak_force_n;
};

/// The rings, sized for several seconds of --fast running between two drains.
struct Telemetry {
  SpscRing<WrenchBatchRecord> wrenches{1 << 11};
  SpscRing<RoverStatusRecord> statuses{1 << 11};
  SpscRing<SafetyRecord> safety{64};
  SpscRing<TruthRecord> truth{256};
  /// Wakes the I/O thread once records are in (io_wakeup.h): set before the control thread
  /// runs; the control thread calls pushed() at the end of each action tick and on a trip.
  using WakeHook = void (*)(void* context) noexcept;
  WakeHook wake = nullptr;
  void* wake_context = nullptr;
  void pushed() const noexcept {
    if (wake != nullptr) wake(wake_context);
  }

  int64_t dropped() const {
    return wrenches.dropped() + statuses.dropped() + safety.dropped() + truth.dropped();
  }
};

}  // namespace rcc::executive
