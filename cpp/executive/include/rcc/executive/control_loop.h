// The fixed-rate loop of the executive (docs/design.md §3): both rovers' stacks against the plant.
//
//   every physics step (timing.physics_dt_s):       plant.step
//   every physics_steps_per_ft_sample() steps:      each rover: read its F/T sample, safety check
//                                                   (a trip stops that rover's wheels at once),
//                                                   average
//   every ft_samples_per_action samples:            action tick: the leader's action goes over the
//                                                   inter-rover link, each stack's motion executor
//                                                   runs and commands its wheels, telemetry
//
// Simulated time is the only clock the control code reads. run() executes one motion to its end
// and returns its outcome; between motions nothing steps (the world is frozen), so a seeded run
// is bit-for-bit repeatable in --fast whatever the machine load. With a Pacer (--realtime) each
// F/T period is paced against an absolute wall-clock deadline.
//
// A motion ends when both rovers have finished it; when one rover tripped, the other has
// finished when it tripped too or has come to rest through the beam (its measured speed below
// 2 mm/s for 10 consecutive ticks) — the other rover is never told. It fails on a safety trip,
// the supervisor watchdog, a stop command, shutdown, or when it runs longer than
// motion.motion_timeout_factor × its nominal duration + motion.motion_timeout_margin_s.
//
// RT safe inside run() except where noted (truth snapshots allocate inside the plant).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "rcc/config/rcc_config.h"
#include "rcc/core/fault_schedule.h"
#include "rcc/core/plant.h"
#include "rcc/executive/believed_geometry.h"
#include "rcc/executive/inter_rover_link.h"
#include "rcc/executive/lockstep.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/pacer.h"
#include "rcc/executive/rover_stack.h"
#include "rcc/executive/telemetry.h"

namespace rcc::executive {

/// Set by the I/O thread, read by the control thread every action tick.
struct Interrupts {
  std::atomic<bool> stop{false};       // a STOP command
  std::atomic<bool> shutdown{false};   // SIGINT/SIGTERM
  /// Wall-clock time (steady_clock, ns) of the supervisor's last heartbeat; 0 = never.
  std::atomic<int64_t> supervisor_heartbeat_ns{0};
  double watchdog_timeout_s = 0.5;
};

class ControlLoop {
 public:
  /// Not RT safe. `plant` must outlive the loop. The inter-rover link's loss streams and the
  /// fault schedule's draws are seeded from `world_seed` (the seed of the world `plant` is).
  ControlLoop(core::Plant& plant, const config::RccConfig& config,
              const BelievedGeometry& geometry, uint64_t world_seed, Telemetry& telemetry);

  /// Steps the idle world for `duration_s` (rovers still) and captures both rovers' formation
  /// references from the last averaged wrench (§4.1: references set to the initial values).
  void settle_and_capture(double duration_s);

  /// Moves one rover by (dx_m, dy_m) in its own frame at 1 cm/s with the other still, then lets
  /// the world settle: the imperfect repositioning between repetitions of §4.1 (the references
  /// are not re-captured). Safety and statistics are not run; the F/T stream continues.
  void reposition(core::RoverId rover, double dx_m, double dy_m);

  /// Executes one motion. `pacer` is null in --fast: then the world is held in lockstep with the
  /// supervisor (lockstep.h) and the watchdog acts in simulated time; with a pacer the wall clock
  /// rules and `lockstep` only carries the world's clock.
  MotionOutcome run(const MotionRequest& request, Interrupts& interrupts, Pacer* pacer,
                    Lockstep& lockstep);

  /// Continues with another plant (a rebuilt world from `seed`), keeping both stacks' roles and
  /// references. Everything with a phase or a stream restarts: the step, sample and tick
  /// counters (the F/T sampling and the action ticks keep their phase to the new world's clock),
  /// the averagers and safety monitors, and the inter-rover link (empty, its loss generator
  /// seeded from `seed`). What happens after a reset depends on the reset's seed alone, never on
  /// the motions before it.
  void rebind_plant(core::Plant& plant, uint64_t seed);

  void set_leader(core::RoverId leader) noexcept;
  core::RoverId leader() const noexcept { return leader_; }
  const RoverStack& stack(core::RoverId id) const { return stacks_[static_cast<int>(id)]; }
  int64_t steps() const noexcept { return steps_; }
  int64_t utime() const noexcept;
  const InterRoverLink& link() const noexcept { return link_; }
  /// Injected faults (fault_schedule.h): the config's, and those commanded (KIND_INJECT_FAULT,
  /// added on the control thread between motions). F/T and link faults act inside run(); the
  /// wheel slip through the plant's fault port (core/fault_port.h); vision faults in observe.
  core::FaultSchedule& faults() noexcept { return faults_; }
  const core::FaultSchedule& faults() const noexcept { return faults_; }

  /// Nominal duration of a motion (s), for its timeout.
  double nominal_duration_s(const MotionRequest& request) const;

 private:
  void physics_step() noexcept;
  /// Adds one F/T sample to the rover's batch; pushes the batch when full or when `flush`.
  void record_wrench(int rover, double now_s, const core::Wrench& sample, bool flush) noexcept;
  void publish_truth() noexcept;
  /// Hands the wheel_slip faults to the plant's fault port (a real plant has none).
  void apply_wheel_slip() const;
  bool watchdog_expired(const Interrupts& interrupts) const noexcept;
  /// --fast: waits while the supervisor lags (lockstep.h). True if it was declared dead.
  bool wait_for_supervisor(Lockstep& lockstep, const Interrupts& interrupts) const noexcept;
  void finish_stats(MotionOutcome& outcome, double leader_start_s, double window_end_s) const;

  core::Plant* plant_;
  config::RccConfig config_;
  BelievedGeometry geometry_;
  Telemetry& telemetry_;
  double dt_s_;
  int steps_per_sample_;
  std::array<RoverStack, core::kRoverCount> stacks_;
  InterRoverLink link_;          // leader to follower
  FollowerNoticeLink notices_;   // follower to leader
  core::FaultSchedule faults_;
  core::RoverId leader_ = core::RoverId::kSrr;
  int64_t steps_ = 0;
  int64_t samples_ = 0;
  int64_t ticks_ = 0;
  int64_t motion_id_ = 0;

  // Per-tick averaged wrench of each rover during a motion, relative to its formation reference,
  // for the statistics (preallocated).
  /// Sums of one tick's raw F/T samples relative to the formation reference.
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
  struct TickSample {
    double time_s;
    double torque_z_nm;  // the tick's averaged wrench
    double force_y_n;
    double drive_error_nm;  // Eq. 5's E_D of the tick's averaged wrench
    RawSums raw;         // the tick's raw samples
  };
  std::array<std::vector<TickSample>, core::kRoverCount> tick_samples_;
  std::array<RawSums, core::kRoverCount> raw_tick_{};  // raw samples since the last action tick
  std::array<WrenchBatchRecord, core::kRoverCount> wrench_batches_{};
};

}  // namespace rcc::executive
