// Room: the terrain (see terrain.h for the physics).
#include "terrain.h"

#include "grid_interpolation.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace rcc::sim::detail {

namespace {

/// Mean and RMS about the mean of a field's samples.
std::pair<double, double> mean_and_rms(const std::vector<double>& values) {
  double sum = 0.0, sum2 = 0.0;
  for (double value : values) {
    sum += value;
    sum2 += value * value;
  }
  const double n = static_cast<double>(values.size());
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(sum2 / n - mean * mean, 0.0))};
}

}  // namespace

double furrow_heading_rad(const FurrowConfig& furrows, std::uint64_t seed) {
  if (!(furrows.heading_sigma_rad > 0.0)) return furrows.heading_rad;
  Gaussian gauss(seed);
  return furrows.heading_rad + furrows.heading_sigma_rad * gauss.normal();
}

HeightMap::HeightMap(const TerrainConfig& config, const FurrowConfig& furrows, std::uint64_t seed,
                     std::uint64_t furrow_seed, const std::vector<Pad>& pads)
    : spacing_(config.resolution_m), size_(config.size_m) {
  n_ = static_cast<int>(std::lround(config.size_m / config.resolution_m)) + 1;
  h_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
  const bool isotropic = config.roughness_rms_m > 0.0;
  const bool furrowed = furrows.rms_m > 0.0;
  if (!isotropic && !furrowed) return;
  auto world_x = [&](int ix) { return -size_ / 2.0 + ix * spacing_; };
  auto world_y = [&](int iy) { return -size_ / 2.0 + iy * spacing_; };

  double mean = 0.0, scale = 0.0;
  if (isotropic) {
    Gaussian gauss(seed);
    const double w = config.psd_exponent;
    for (double lambda = config.longest_wavelength_m; lambda >= config.shortest_wavelength_m * 0.999;
         lambda /= 2.0) {
      // A smooth field of cell c has most of its power at wavelengths of 2–4 cells.
      const SmoothField octave(lambda / 3.0, config.size_m, gauss);
      const double amplitude = std::pow(lambda, 0.5 * (w - 1.0));
      for (int iy = 0; iy < n_; ++iy) {
        for (int ix = 0; ix < n_; ++ix) {
          h_[static_cast<std::size_t>(iy) * n_ + ix] += amplitude * octave.at(world_x(ix), world_y(iy));
        }
      }
    }
    double rms = 0.0;
    std::tie(mean, rms) = mean_and_rms(h_);
    scale = rms > 0.0 ? config.roughness_rms_m / rms : 0.0;
  }

  // The furrows' profile across their heading: s = −x·sin ψ + y·cos ψ, read from a field on a
  // square large enough for the map's diagonal.
  std::vector<double> furrow(h_.size(), 0.0);
  if (furrowed) {
    Gaussian gauss(furrow_seed);
    const double sin_psi = std::sin(furrows.heading_rad);
    const double cos_psi = std::cos(furrows.heading_rad);
    for (double lambda = furrows.longest_wavelength_m;
         lambda >= furrows.shortest_wavelength_m * 0.999; lambda /= 2.0) {
      const SmoothField octave(lambda / 3.0, config.size_m * 1.5, gauss);
      for (int iy = 0; iy < n_; ++iy) {
        for (int ix = 0; ix < n_; ++ix) {
          const double s = -world_x(ix) * sin_psi + world_y(iy) * cos_psi;
          furrow[static_cast<std::size_t>(iy) * n_ + ix] += octave.at(s, 0.0);
        }
      }
    }
    const auto [furrow_mean, furrow_rms] = mean_and_rms(furrow);
    const double furrow_scale = furrow_rms > 0.0 ? furrows.rms_m / furrow_rms : 0.0;
    for (double& value : furrow) value = (value - furrow_mean) * furrow_scale;
  }

  for (int iy = 0; iy < n_; ++iy) {
    for (int ix = 0; ix < n_; ++ix) {
      double weight = 1.0;
      for (const Pad& pad : pads) {
        if (pad.radius_m <= 0.0) continue;  // no pad
        const double r = std::hypot(world_x(ix) - pad.x_m, world_y(iy) - pad.y_m) / pad.radius_m;
        // flat inside 0.7 radius, full roughness outside the radius, smooth between
        const double t = std::clamp((r - 0.7) / 0.3, 0.0, 1.0);
        weight = std::min(weight, t * t * (3.0 - 2.0 * t));
      }
      const std::size_t k = static_cast<std::size_t>(iy) * n_ + ix;
      h_[k] = ((h_[k] - mean) * scale + furrow[k]) * weight;
    }
  }
}

double HeightMap::height(double x_m, double y_m) const {
  return bilinear(x_m, y_m, size_, spacing_, n_, [this](int i, int j) { return at(i, j); });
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
