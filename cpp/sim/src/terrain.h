// The sand pit's height map: seeded, band-limited random bumps of a given RMS and correlation
// length, flattened on pads (under the structure and the storage). Internal to rcc_sim.
#pragma once

#include <cstdint>
#include <vector>

#include "rcc/sim/world_config.h"

namespace rcc::sim::detail {

struct Pad {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

class HeightMap {
 public:
  HeightMap(const TerrainConfig& config, std::uint64_t seed, const std::vector<Pad>& pads);

  int samples() const { return n_; }
  double spacing_m() const { return spacing_; }
  double size_m() const { return size_; }
  /// Sample (ix, iy) at world (-size/2 + ix·spacing, -size/2 + iy·spacing).
  double at(int ix, int iy) const { return h_[static_cast<std::size_t>(iy) * n_ + ix]; }
  /// Bilinear height at a world point (clamped to the map).
  double height(double x_m, double y_m) const;

 private:
  int n_ = 0;
  double spacing_ = 0.0;
  double size_ = 0.0;
  std::vector<double> h_;
};

/// splitmix64: derives independent stream seeds from the one world seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

/// A portable seeded Gaussian source (xoshiro-free: splitmix64 + Box–Muller), so the same seed
/// gives the same numbers with any standard library.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : state_(seed) {}
  double uniform();  // (0, 1)
  double normal();   // N(0, 1)

 private:
  std::uint64_t state_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rcc::sim::detail
