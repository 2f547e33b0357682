// Room: the ruts (see ruts.h for the law).
#include "ruts.h"

#include "grid_interpolation.h"

#include <algorithm>
#include <cmath>

namespace rcc::sim::detail {

RutMap::RutMap(const RutConfig& config, int samples, double spacing_m, double size_m)
    : max_depth_(config.max_depth_m),
      q_(std::max(1.0 - config.depth_m / config.max_depth_m, 0.0)),
      n_(samples),
      spacing_(spacing_m),
      size_(size_m),
      depth_(static_cast<std::size_t>(samples) * samples, 0.0),
      remaining_(static_cast<std::size_t>(samples) * samples, 1.0) {}

void RutMap::compact(const WheelRoll& roll) {
  const double lead = 0.5 * roll.radius_m;
  if (!(std::abs(roll.travel_m) > 0.0) || !(lead > 0.0)) return;
  const double kept = std::pow(q_, std::abs(roll.travel_m) / lead);  // q^Δn
  const double sink = roll.sinkage_factor * max_depth_ * (1.0 - kept);
  // u: the way the centre moves (along d or against it); a: across it.
  const double ux = roll.travel_m > 0.0 ? roll.dx : -roll.dx;
  const double uy = roll.travel_m > 0.0 ? roll.dy : -roll.dy;
  const double half_width = 0.5 * roll.width_m + spacing_;
  // The band's bounding box on the grid: its corners are c + s·u ± half_width·a, s ∈ {0, lead}.
  const double front_x = roll.x_m + lead * ux, front_y = roll.y_m + lead * uy;
  const double side_x = half_width * std::abs(uy), side_y = half_width * std::abs(ux);
  auto first = [&](double lo) {
    return std::max(0, static_cast<int>(std::ceil((lo + size_ / 2.0) / spacing_)));
  };
  auto last = [&](double hi) {
    return std::min(n_ - 1, static_cast<int>(std::floor((hi + size_ / 2.0) / spacing_)));
  };
  const int x_begin = first(std::min(roll.x_m, front_x) - side_x);
  const int x_end = last(std::max(roll.x_m, front_x) + side_x);
  const int y_begin = first(std::min(roll.y_m, front_y) - side_y);
  const int y_end = last(std::max(roll.y_m, front_y) + side_y);
  for (int iy = y_begin; iy <= y_end; ++iy) {
    const double py = -size_ / 2.0 + iy * spacing_ - roll.y_m;
    for (int ix = x_begin; ix <= x_end; ++ix) {
      const double px = -size_ / 2.0 + ix * spacing_ - roll.x_m;
      const double s = px * ux + py * uy;
      const double a = -px * uy + py * ux;
      if (s < 0.0 || s > lead || std::abs(a) > half_width) continue;
      const std::size_t k = index(ix, iy);
      depth_[k] += sink * remaining_[k];
      remaining_[k] *= kept;
    }
  }
}

double RutMap::depth_m(double x_m, double y_m) const {
  return bilinear(x_m, y_m, size_, spacing_, n_, [this](int i, int j) { return depth_[index(i, j)]; });
}

}  // namespace rcc::sim::detail
