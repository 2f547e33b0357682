// The F/T averager (§3.2.2): "the sensor is sampled at 20 times the action selection rate and
// averaged". Samples arrive at timing.ft_samples_per_action × the action rate; every
// `samples_per_tick`-th sample completes an action tick, whose mean wrench (the arithmetic mean
// of exactly those samples, componentwise) is then available until the next tick completes.
//
//   FtAverager averager(config.timing.ft_samples_per_action);   // 20
//   on every F/T sample:  if (averager.add(sample)) pi.step(averager.mean());
//
// Ticks do not overlap: sample k·N … k·N+N−1 form tick k. reset() discards a partial tick (start
// of a motion, after a stop). A non-finite sample is not dropped: it makes that tick's mean
// non-finite, which the PI law holds on (and the safety monitor trips on the sample itself).
//
// add(), mean(), pending() and reset() are RT safe: fixed-size state, no allocation, no
// exceptions. The constructor validates and may throw.
#pragma once

#include <Eigen/Core>

#include "rcc/core/params.h"
#include "rcc/core/wrench.h"

namespace rcc::core {

class FtAverager {
 public:
  /// Throws ConfigError unless samples_per_tick is in the range of timing.ft_samples_per_action.
  explicit FtAverager(int samples_per_tick);

  /// Adds one sample; true when it completed a tick (mean() is then that tick's mean).
  bool add(const Wrench& sample) noexcept;
  /// Mean of the last completed tick; zero before the first one.
  const Wrench& mean() const noexcept { return mean_; }
  /// Samples of the tick in progress (0 … samples_per_tick − 1).
  int pending() const noexcept { return count_; }
  /// Completed ticks since construction or reset().
  long ticks() const noexcept { return ticks_; }
  int samples_per_tick() const noexcept { return samples_per_tick_; }
  /// Discards the tick in progress and the last mean; the tick count restarts at 0.
  void reset() noexcept;

 private:
  int samples_per_tick_;
  int count_ = 0;
  long ticks_ = 0;
  Eigen::Vector3d force_sum_n_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_sum_nm_ = Eigen::Vector3d::Zero();
  Wrench mean_;
};

}  // namespace rcc::core
