// Room: the terrain — the sand pit's shape and its soil (internal to rcc_sim).
//
// Shape: a seeded height map whose power spectral density falls as n^−w (n the spatial
// frequency, w = psd_exponent; ISO 8608's form, w = 2 for natural ground) between the longest
// and the shortest wavelength, down to below the wheels' contact length. It is built as a sum of
// octaves of a smooth random field (wavelength λ_k = λ_max / 2^k, amplitude ∝ λ_k^((w−1)/2), so
// each octave carries the band power of the n^−w law), scaled to roughness_rms_m, and flattened
// on pads under the structure and the storage.
//
// Furrows (FurrowConfig): a groomed pit's ridges along one heading. A one-dimensional seeded
// profile of the distance across the furrows, s = −x·sin ψ + y·cos ψ, built from octaves of equal
// power between the furrows' longest and shortest wavelength, scaled to its own RMS and added to
// the isotropic height before the pads are flattened.
//
// Soil: a second seeded smooth field, the sand's looseness u(x, y) ~ N(0, 1): where it is loose
// a wheel slips more, meets more rolling resistance and sinks deeper (factors exp(σ·u), see
// SoilConfig). Read per wheel at its contact point.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "random.h"
#include "rcc/sim/world_config.h"

namespace rcc::sim::detail {

struct Pad {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

/// The furrows' heading of one pit: heading_rad + heading_sigma_rad · N(0, 1) drawn from `seed`
/// (the world's kStreamFurrowHeading); heading_rad itself, nothing drawn, when the σ is 0.
double furrow_heading_rad(const FurrowConfig& furrows, std::uint64_t seed);

class HeightMap {
 public:
  HeightMap(const TerrainConfig& config, const FurrowConfig& furrows, std::uint64_t seed,
            std::uint64_t furrow_seed, const std::vector<Pad>& pads);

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

/// The soil factors at one point (1 = the nominal sand of TerrainConfig).
struct SoilFactors {
  double slip = 1.0;
  double rolling_resistance = 1.0;
  double stiffness = 1.0;
};

class SoilMap {
 public:
  SoilMap(const SoilConfig& config, double size_m, std::uint64_t seed);
  SoilFactors at(double x_m, double y_m) const;

 private:
  SoilConfig cfg_;
  std::unique_ptr<SmoothField> field_;
  double inv_rms_ = 1.0;
};

}  // namespace rcc::sim::detail
