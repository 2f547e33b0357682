// Seeded randomness of the world (see random.h).
#include "random.h"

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

SmoothField::SmoothField(double cell_m, double size_m, Gaussian& gauss)
    : cell_(cell_m), half_(size_m / 2.0) {
  m_ = static_cast<int>(std::ceil(size_m / cell_m)) + 2;
  lattice_.resize(static_cast<std::size_t>(m_) * m_);
  for (double& value : lattice_) value = gauss.normal();
}

double SmoothField::at(double x_m, double y_m) const {
  const double u = std::clamp((x_m + half_) / cell_, 0.0, m_ - 1.000001);
  const double v = std::clamp((y_m + half_) / cell_, 0.0, m_ - 1.000001);
  const int i0 = std::min(static_cast<int>(u), m_ - 2);
  const int j0 = std::min(static_cast<int>(v), m_ - 2);
  auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double fu = smooth(u - i0);
  const double fv = smooth(v - j0);
  auto L = [&](int i, int j) { return lattice_[static_cast<std::size_t>(j) * m_ + i]; };
  return (1 - fu) * (1 - fv) * L(i0, j0) + fu * (1 - fv) * L(i0 + 1, j0) +
         (1 - fu) * fv * L(i0, j0 + 1) + fu * fv * L(i0 + 1, j0 + 1);
}

}  // namespace rcc::sim::detail
