// Bilinear interpolation on the pit's square grid: `samples`² nodes `spacing_m` apart from
// (−size/2, −size/2) (size = (samples − 1)·spacing); a point outside it reads the nearest edge.
// at(i, j) is the value at node (i, j) (i along x, j along y). The height map and the rut map
// share the grid, so a rut lies exactly under the sand it lowers.
#pragma once

#include <algorithm>

namespace rcc::sim::detail {

template <class At>
double bilinear(double x_m, double y_m, double size_m, double spacing_m, int samples, const At& at) {
  const double u = std::clamp((x_m + size_m / 2.0) / spacing_m, 0.0, samples - 1.000001);
  const double v = std::clamp((y_m + size_m / 2.0) / spacing_m, 0.0, samples - 1.000001);
  const int i = static_cast<int>(u);
  const int j = static_cast<int>(v);
  const double fu = u - i;
  const double fv = v - j;
  return (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) + (1 - fu) * fv * at(i, j + 1) +
         fu * fv * at(i + 1, j + 1);
}

}  // namespace rcc::sim::detail
