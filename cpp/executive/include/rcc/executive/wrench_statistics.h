// The wrench statistics of one motion (Tables I and II): per rover, mean and sample standard
// deviation of the averaged wrench over the motion's steady window, and of the raw F/T samples
// behind those averages.
//
//   every raw F/T sample:  add_raw      T_Z − T_Z0 and F_Y − F_Y0 of the sample
//   every action tick:     close_tick   the tick's averaged T_Z − T_Z0, F_Y − F_Y0 and Eq. 5's
//                                       E_D = T_Z − T_Z0 − l·F_Y, with the raw samples since the
//                                       previous tick
//   at the end:            finish       over the ticks with window_start_s <= t <= window_end_s;
//                                       the peaks of |T_Z| and |F_Y| over every tick
//
// Everything is relative to the rover's formation reference (the paper zeroes forces and torques
// before setting the references to the initial values, §4.1). σ is the sample standard deviation
// (n − 1 in the denominator, 1 when n = 1), from the sums of values and of their squares:
// σ = sqrt(max(0, (Σx² − n·mean²) / max(1, n − 1))). A rover with no tick in the window keeps
// WrenchStats' zeros; its raw σ is computed whenever the window holds raw samples.
//
// RT safe after construction (which reserves room for max_ticks ticks per rover): add_raw,
// close_tick, finish and clear do not allocate until a motion runs longer than max_ticks ticks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rcc/core/formation_error.h"
#include "rcc/core/plant.h"
#include "rcc/core/wrench.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

/// Sums of raw F/T samples relative to the formation reference (N·m and N).
struct RawSums {
  int64_t n = 0;
  double torque_z = 0.0, torque_z_sq = 0.0, force_y = 0.0, force_y_sq = 0.0;

  void add(double torque_z_nm, double force_y_n) noexcept {
    ++n;
    torque_z += torque_z_nm;
    torque_z_sq += torque_z_nm * torque_z_nm;
    force_y += force_y_n;
    force_y_sq += force_y_n * force_y_n;
  }
  RawSums& operator+=(const RawSums& other) noexcept {
    n += other.n;
    torque_z += other.torque_z;
    torque_z_sq += other.torque_z_sq;
    force_y += other.force_y;
    force_y_sq += other.force_y_sq;
    return *this;
  }
};

/// One action tick of one rover, relative to its formation reference.
struct TickSample {
  double time_s;
  double torque_z_nm;     // the tick's averaged wrench
  double force_y_n;
  double drive_error_nm;  // Eq. 5's E_D of the tick's averaged wrench
  double abs_torque_z_nm; // |T_Z| and |F_Y| of the averaged wrench itself (for the peaks)
  double abs_force_y_n;
  RawSums raw;            // the tick's raw samples
};

class WrenchStatistics {
 public:
  static constexpr std::size_t kDefaultMaxTicks = 200000;  // 5.5 h of action ticks at 10 Hz

  /// Not RT safe: reserves max_ticks ticks per rover.
  explicit WrenchStatistics(std::size_t max_ticks = kDefaultMaxTicks);

  /// A new motion: no ticks, no raw samples.
  void clear() noexcept;

  /// One raw F/T sample of `rover` (a dropped-out sample is not added).
  void add_raw(core::RoverId rover, const core::Wrench& sample,
               const core::FormationReference& reference) noexcept;

  /// Closes `rover`'s tick at time_s with its averaged wrench `mean`; the raw samples added since
  /// the previous tick go with it. `lever_arm_m` is Eq. 5's l.
  void close_tick(core::RoverId rover, double time_s, const core::Wrench& mean,
                  const core::FormationReference& reference, double lever_arm_m) noexcept;

  /// Both rovers' statistics over the ticks inside [window_start_s, window_end_s].
  std::array<WrenchStats, core::kRoverCount> finish(double window_start_s,
                                                    double window_end_s) const noexcept;

  const std::vector<TickSample>& ticks(core::RoverId rover) const noexcept {
    return ticks_[static_cast<std::size_t>(rover)];
  }

 private:
  WrenchStats finish_rover(const std::vector<TickSample>& ticks, double window_start_s,
                           double window_end_s) const noexcept;

  std::array<std::vector<TickSample>, core::kRoverCount> ticks_;
  std::array<RawSums, core::kRoverCount> raw_since_tick_{};
};

}  // namespace rcc::executive
