// Room: the terrain (see terrain.h for the physics).
#include "terrain.h"

#include <algorithm>
#include <cmath>

namespace rcc::sim::detail {

HeightMap::HeightMap(const TerrainConfig& config, std::uint64_t seed, const std::vector<Pad>& pads)
    : spacing_(config.resolution_m), size_(config.size_m) {
  n_ = static_cast<int>(std::lround(config.size_m / config.resolution_m)) + 1;
  h_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
  if (config.roughness_rms_m <= 0.0) return;

  Gaussian gauss(seed);
  const double w = config.psd_exponent;
  for (double lambda = config.longest_wavelength_m; lambda >= config.shortest_wavelength_m * 0.999;
       lambda /= 2.0) {
    // A smooth field of cell c has most of its power at wavelengths of 2–4 cells.
    const SmoothField octave(lambda / 3.0, config.size_m, gauss);
    const double amplitude = std::pow(lambda, 0.5 * (w - 1.0));
    for (int iy = 0; iy < n_; ++iy) {
      for (int ix = 0; ix < n_; ++ix) {
        h_[static_cast<std::size_t>(iy) * n_ + ix] +=
            amplitude * octave.at(-size_ / 2.0 + ix * spacing_, -size_ / 2.0 + iy * spacing_);
      }
    }
  }

  double sum = 0.0, sum2 = 0.0;
  for (double value : h_) {
    sum += value;
    sum2 += value * value;
  }
  const double mean = sum / static_cast<double>(h_.size());
  const double rms = std::sqrt(std::max(sum2 / static_cast<double>(h_.size()) - mean * mean, 0.0));
  const double scale = rms > 0.0 ? config.roughness_rms_m / rms : 0.0;
  for (int iy = 0; iy < n_; ++iy) {
    for (int ix = 0; ix < n_; ++ix) {
      const double x = -size_ / 2.0 + ix * spacing_;
      const double y = -size_ / 2.0 + iy * spacing_;
      double weight = 1.0;
      for (const Pad& pad : pads) {
        const double r = std::hypot(x - pad.x_m, y - pad.y_m) / std::max(pad.radius_m, 1e-9);
        // flat inside 0.7 radius, full roughness outside the radius, smooth between
        const double t = std::clamp((r - 0.7) / 0.3, 0.0, 1.0);
        weight = std::min(weight, t * t * (3.0 - 2.0 * t));
      }
      double& h = h_[static_cast<std::size_t>(iy) * n_ + ix];
      h = (h - mean) * scale * weight;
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

SoilMap::SoilMap(const SoilConfig& config, double size_m, std::uint64_t seed) : cfg_(config) {
  Gaussian gauss(seed);
  field_ = std::make_unique<SmoothField>(config.correlation_length_m, size_m, gauss);
  // The interpolated lattice has less variance between its nodes than at them: measure the
  // field's RMS on a fine grid and divide by it, so u has unit variance.
  const int n = static_cast<int>(size_m / (config.correlation_length_m / 4.0));
  double sum2 = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double v = field_->at(-size_m / 2.0 + (i + 0.5) * size_m / n,
                                  -size_m / 2.0 + (j + 0.5) * size_m / n);
      sum2 += v * v;
    }
  }
  inv_rms_ = n > 0 && sum2 > 0.0 ? 1.0 / std::sqrt(sum2 / (static_cast<double>(n) * n)) : 1.0;
}

SoilFactors SoilMap::at(double x_m, double y_m) const {
  const double u = field_->at(x_m, y_m) * inv_rms_;
  SoilFactors f;
  f.slip = std::exp(cfg_.slip_log_sigma * u);
  f.rolling_resistance = std::exp(cfg_.rolling_resistance_log_sigma * u);
  f.stiffness = std::exp(-cfg_.sinkage_log_sigma * u);
  return f;
}

}  // namespace rcc::sim::detail
