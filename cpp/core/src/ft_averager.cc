// The F/T averager (see ft_averager.h).
#include "rcc/core/ft_averager.h"

#include "rcc/core/control_config.h"
#include "rcc/core/params.h"

namespace rcc::core {

FtAverager::FtAverager(int samples_per_tick) : samples_per_tick_(samples_per_tick) {
  TimingConfig timing;  // the range is declared once, in TimingConfig::visit
  timing.ft_samples_per_action = samples_per_tick;
  validate_fields(timing, "timing");
}

bool FtAverager::add(const Wrench& sample) noexcept {
  force_sum_n_ += sample.force_n;
  torque_sum_nm_ += sample.torque_nm;
  if (++count_ < samples_per_tick_) return false;
  const double n = static_cast<double>(samples_per_tick_);
  mean_.force_n = force_sum_n_ / n;
  mean_.torque_nm = torque_sum_nm_ / n;
  force_sum_n_.setZero();
  torque_sum_nm_.setZero();
  count_ = 0;
  ++ticks_;
  return true;
}

void FtAverager::reset() noexcept {
  force_sum_n_.setZero();
  torque_sum_nm_.setZero();
  count_ = 0;
  ticks_ = 0;
  mean_ = Wrench{};
}

}  // namespace rcc::core
