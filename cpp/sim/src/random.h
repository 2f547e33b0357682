// Seeded randomness of the world (internal to rcc_sim). Every random number of a run comes from
// the one WorldConfig::seed: mix_seed() derives an independent stream per use (terrain, soil,
// kinematic errors, drive ripple, each sensor), so adding a stream never changes another's.
#pragma once

#include <cstdint>
#include <vector>

namespace rcc::sim::detail {

/// splitmix64: derives independent stream seeds from the one world seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

/// The streams of one world, fixed forever (a test run's numbers depend on them).
enum Stream : std::uint64_t {
  kStreamTerrain = 1,
  kStreamKinematic = 2,
  kStreamSensorBias = 3,
  kStreamSensorNoiseSrr = 4,
  kStreamSensorNoiseSrr2k = 5,
  kStreamOde = 6,
  kStreamSoil = 7,
  kStreamDriveRipple = 8,
  kStreamFurrows = 9,
  kStreamGyro = 10,           // 10 + 100·r and 11 + 100·r: rover r's bias and noise
  kStreamFurrowHeading = 13,  // the pit's drawn furrow heading (FurrowConfig::heading_sigma_rad)
};

/// A portable seeded Gaussian source (splitmix64 + Box–Muller), so the same seed gives the same
/// numbers with any standard library.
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

/// A smooth random field on the plane: unit-variance Gaussian values on a square lattice of
/// spacing cell_m over [-size/2, size/2]², interpolated with a cubic Hermite blend. Its
/// correlation length is about the cell size; its spectrum has most power at 2–4 cells.
class SmoothField {
 public:
  SmoothField(double cell_m, double size_m, Gaussian& gauss);
  /// Value at a world point (clamped to the lattice).
  double at(double x_m, double y_m) const;

 private:
  double cell_ = 1.0;
  double half_ = 0.0;
  int m_ = 0;
  std::vector<double> lattice_;
};

}  // namespace rcc::sim::detail
