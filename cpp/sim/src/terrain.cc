// Height map of the sand pit (see terrain.h).
#include "terrain.h"

#include <algorithm>
#include <cmath>

namespace rcc::sim::detail {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Gaussian::uniform() {
  state_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double Gaussian::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  have_spare_ = true;
  return r * std::cos(a);
}

HeightMap::HeightMap(const TerrainConfig& config, std::uint64_t seed, const std::vector<Pad>& pads)
    : spacing_(config.resolution_m), size_(config.size_m) {
  n_ = static_cast<int>(std::lround(config.size_m / config.resolution_m)) + 1;
  h_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
  if (config.roughness_rms_m <= 0.0) return;

  // Coarse Gaussian lattice at the correlation length, smoothly (cubic Hermite) interpolated,
  // plus a finer octave at a third of it with a third of the amplitude: rolling sand ripples.
  Gaussian gauss(seed);
  auto octave = [&](double cell_m, double weight) {
    const int m = static_cast<int>(std::ceil(config.size_m / cell_m)) + 2;
    std::vector<double> lattice(static_cast<std::size_t>(m) * m);
    for (double& value : lattice) value = gauss.normal();
    auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
    for (int iy = 0; iy < n_; ++iy) {
      for (int ix = 0; ix < n_; ++ix) {
        const double u = ix * spacing_ / cell_m;
        const double v = iy * spacing_ / cell_m;
        const int i0 = std::min(static_cast<int>(u), m - 2);
        const int j0 = std::min(static_cast<int>(v), m - 2);
        const double fu = smooth(u - i0);
        const double fv = smooth(v - j0);
        auto L = [&](int i, int j) { return lattice[static_cast<std::size_t>(j) * m + i]; };
        const double value = (1 - fu) * (1 - fv) * L(i0, j0) + fu * (1 - fv) * L(i0 + 1, j0) +
                             (1 - fu) * fv * L(i0, j0 + 1) + fu * fv * L(i0 + 1, j0 + 1);
        h_[static_cast<std::size_t>(iy) * n_ + ix] += weight * value;
      }
    }
  };
  octave(config.correlation_length_m, 1.0);
  octave(config.correlation_length_m / 3.0, 1.0 / 3.0);

  double sum2 = 0.0;
  for (double value : h_) sum2 += value * value;
  const double rms = std::sqrt(sum2 / static_cast<double>(h_.size()));
  const double scale = rms > 0.0 ? config.roughness_rms_m / rms : 0.0;
  for (int iy = 0; iy < n_; ++iy) {
    for (int ix = 0; ix < n_; ++ix) {
      const double x = -size_ / 2.0 + ix * spacing_;
      const double y = -size_ / 2.0 + iy * spacing_;
      double w = 1.0;
      for (const Pad& pad : pads) {
        const double r = std::hypot(x - pad.x_m, y - pad.y_m) / std::max(pad.radius_m, 1e-9);
        // flat inside 0.7 radius, full roughness outside the radius, smooth between
        const double t = std::clamp((r - 0.7) / 0.3, 0.0, 1.0);
        w = std::min(w, t * t * (3.0 - 2.0 * t));
      }
      h_[static_cast<std::size_t>(iy) * n_ + ix] *= scale * w;
    }
  }
}

double HeightMap::height(double x_m, double y_m) const {
  const double u = std::clamp((x_m + size_ / 2.0) / spacing_, 0.0, n_ - 1.000001);
  const double v = std::clamp((y_m + size_ / 2.0) / spacing_, 0.0, n_ - 1.000001);
  const int i = static_cast<int>(u);
  const int j = static_cast<int>(v);
  const double fu = u - i;
  const double fv = v - j;
  return (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) +
         (1 - fu) * fv * at(i, j + 1) + fu * fv * at(i + 1, j + 1);
}

}  // namespace rcc::sim::detail
