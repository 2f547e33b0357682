// The wrench statistics of one motion (see wrench_statistics.h).
#include "rcc/executive/wrench_statistics.h"

#include <algorithm>
#include <cmath>

namespace rcc::executive {
namespace {

/// Sample standard deviation (n - 1), as a table of mean ± σ reports.
double sample_std(double n, double sum, double sum_sq) noexcept {
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, (sum_sq - n * mean * mean) / std::max(1.0, n - 1.0)));
}

}  // namespace

WrenchStatistics::WrenchStatistics(std::size_t max_ticks) {
  for (auto& ticks : ticks_) ticks.reserve(max_ticks);
}

void WrenchStatistics::clear() noexcept {
  for (auto& ticks : ticks_) ticks.clear();
  raw_since_tick_ = {};
}

void WrenchStatistics::add_raw(core::RoverId rover, const core::Wrench& sample,
                               const core::FormationReference& reference) noexcept {
  raw_since_tick_[static_cast<std::size_t>(rover)].add(sample.torque_nm.z() - reference.torque_z0_nm,
                                                       sample.force_n.y() - reference.force_y0_n);
}

void WrenchStatistics::close_tick(core::RoverId rover, double time_s, const core::Wrench& mean,
                                  const core::FormationReference& reference,
                                  double lever_arm_m) noexcept {
  const auto r = static_cast<std::size_t>(rover);
  ticks_[r].push_back(TickSample{time_s, mean.torque_nm.z() - reference.torque_z0_nm,
                                 mean.force_n.y() - reference.force_y0_n,
                                 core::drive_error_nm(mean, reference, lever_arm_m),
                                 std::abs(mean.torque_nm.z()), std::abs(mean.force_n.y()),
                                 raw_since_tick_[r]});
  raw_since_tick_[r] = RawSums{};
}

std::array<WrenchStats, core::kRoverCount> WrenchStatistics::finish(double window_start_s,
                                                                   double window_end_s) const noexcept {
  std::array<WrenchStats, core::kRoverCount> stats{};
  for (std::size_t r = 0; r < stats.size(); ++r) {
    stats[r] = finish_rover(ticks_[r], window_start_s, window_end_s);
  }
  return stats;
}

WrenchStats WrenchStatistics::finish_rover(const std::vector<TickSample>& ticks,
                                           double window_start_s,
                                           double window_end_s) const noexcept {
  WrenchStats stats;
  stats.window_start_s = window_start_s;
  stats.window_end_s = window_end_s;
  double sum_t = 0, sum_tt = 0, sum_f = 0, sum_ff = 0, sum_e = 0, sum_ee = 0;
  RawSums raw;
  for (const TickSample& s : ticks) {
    stats.peak_torque_z_nm = std::max(stats.peak_torque_z_nm, s.abs_torque_z_nm);
    stats.peak_force_y_n = std::max(stats.peak_force_y_n, s.abs_force_y_n);
    if (s.time_s < window_start_s || s.time_s > window_end_s) continue;
    ++stats.samples;
    sum_t += s.torque_z_nm;
    sum_tt += s.torque_z_nm * s.torque_z_nm;
    sum_f += s.force_y_n;
    sum_ff += s.force_y_n * s.force_y_n;
    sum_e += s.drive_error_nm;
    sum_ee += s.drive_error_nm * s.drive_error_nm;
    raw += s.raw;
  }
  if (raw.n > 0) {
    stats.raw_samples = raw.n;
    stats.torque_z_raw_std_nm = sample_std(static_cast<double>(raw.n), raw.torque_z, raw.torque_z_sq);
    stats.force_y_raw_std_n = sample_std(static_cast<double>(raw.n), raw.force_y, raw.force_y_sq);
  }
  if (stats.samples > 0) {
    const double n = static_cast<double>(stats.samples);
    stats.torque_z_mean_nm = sum_t / n;
    stats.force_y_mean_n = sum_f / n;
    stats.torque_z_std_nm = sample_std(n, sum_t, sum_tt);
    stats.force_y_std_n = sample_std(n, sum_f, sum_ff);
    stats.drive_error_mean_nm = sum_e / n;
    stats.drive_error_std_nm = sample_std(n, sum_e, sum_ee);
  }
  return stats;
}

}  // namespace rcc::executive
