// Room: the ground a rigid wheel stands on (internal to rcc_sim; contact.cc).
//
// A rigid wheel of radius r bridges bumps shorter than its contact. Its ground is the envelope
//   z = max over s ∈ {0, ±r/4, ±r/2} of h(c + s·d) + √(r² − s²) − r
// (c the wheel centre's ground point, d the rolling direction, unit, horizontal). A tyre of
// width w > 0 stands on the highest point under its footprint: the envelope also takes the points
// c + s·d ± (w/2)·a, a = d turned +90° in the ground plane (the axle). w = 0 takes the five
// points along d only, in this order: the zero-width wheel's doubles exactly.
#pragma once

#include <algorithm>
#include <cmath>

namespace rcc::sim::detail {

/// The envelope above; `ground(x, y)` is the height map's height at a world point.
template <class Ground>
double wheel_ground_z(const Ground& ground, double cx, double cy, double dx, double dy, double r,
                      double width_m) {
  const double half = 0.5 * width_m;
  double z = -1e9;
  for (double f : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
    const double s = f * r;
    const double lift = std::sqrt(r * r - s * s) - r;
    z = std::max(z, ground(cx + s * dx, cy + s * dy) + lift);
    if (half > 0.0) {
      for (double side : {-half, half}) {
        z = std::max(z, ground(cx + s * dx - side * dy, cy + s * dy + side * dx) + lift);
      }
    }
  }
  return z;
}

}  // namespace rcc::sim::detail
