// The fixed-rate loop of the executive (docs/design.md §3): both rovers' stacks against the plant.
//
//   every physics step (timing.physics_dt_s):       plant.step
//   every physics_steps_per_ft_sample() steps:      the F/T sampling step (ft_sampling.h): each
//                                                   rover's sample, its faults, telemetry and
//                                                   statistics, the safety check (a trip stops
//                                                   that rover's wheels at once); then the world
//                                                   keeps pace (a Pacer, or the lockstep)
//   every ft_samples_per_action samples:            the action tick (action_tick.h): the leader's
//                                                   action goes over the inter-rover link, each
//                                                   stack's motion executor runs and commands its
//                                                   wheels, telemetry; then the end-of-motion
//                                                   judgement (motion_end.h)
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
// motion.motion_timeout_factor × its nominal duration + motion.motion_timeout_margin_s. The
// world then settles 0.5 s with the wheels at zero before it freezes. The outcome's statistics
// (wrench_statistics.h) cover the ticks from the leader's start + motion.stats_settle_time_s to
// the leader's deceleration (or the end, or the first trip, whichever is first).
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
#include "rcc/executive/action_tick.h"
#include "rcc/executive/believed_geometry.h"
#include "rcc/executive/ft_sampling.h"
#include "rcc/executive/inter_rover_link.h"
#include "rcc/executive/lockstep.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/motion_state.h"
#include "rcc/executive/pacer.h"
#include "rcc/executive/rover_stack.h"
#include "rcc/executive/team.h"
#include "rcc/executive/telemetry.h"
#include "rcc/executive/wrench_statistics.h"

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
  void publish_truth() noexcept;
  /// Hands the wheel_slip faults to the plant's fault port (a real plant has none).
  void apply_wheel_slip() const;
  bool watchdog_expired(const Interrupts& interrupts) const noexcept;
  /// --fast: waits while the supervisor lags (lockstep.h). True if it was declared dead.
  bool wait_for_supervisor(Lockstep& lockstep, const Interrupts& interrupts) const noexcept;
  Team team() noexcept { return Team{*plant_, stacks_, telemetry_}; }

  // The steps of run(), in order.
  MotionState begin_motion(const MotionRequest& request, Pacer* pacer, Lockstep& lockstep);
  /// fault injection: the executive dies as on a crash when an executive_abort is due.
  void abort_if_due(double now_s) const noexcept;
  /// After the F/T step: the Pacer's deadline, or (--fast) the wait for the supervisor; a
  /// supervisor declared dead stops both rovers at once (the next tick records the failure).
  void keep_pace(MotionState& motion, const Interrupts& interrupts, Pacer* pacer, Lockstep& lockstep,
                 double now_s) noexcept;
  /// The end-of-motion judgement of this tick (motion_end.h); an ending motion stops both rovers.
  void judge_end(MotionState& motion, const Interrupts& interrupts, const Lockstep& lockstep,
                 double now_s) noexcept;
  /// Truth at its rate and on the last tick, the I/O thread woken when records were left. True
  /// on the last tick (the world has settled after the end).
  bool publish_tick(const MotionState& motion, double now_s) noexcept;
  MotionOutcome finish_motion(const MotionRequest& request, MotionState& motion);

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
  ActionTick action_tick_;
  WrenchBatcher wrench_batches_;
  WrenchStatistics statistics_;  // of the running motion
  core::RoverId leader_ = core::RoverId::kSrr;
  int64_t steps_ = 0;
  int64_t samples_ = 0;
  int64_t ticks_ = 0;
  int64_t motion_id_ = 0;
};

}  // namespace rcc::executive
