// [world.terrain], [world.furrows], [world.soil] and [world.ruts]: the sand pit's parameters
// (cpp/sim/src/terrain.h, ruts.h), declared once with key, range and unit (rcc/core/params.h);
// world_config.h gathers them into WorldConfig. This header includes no ODE.
#pragma once

#include "rcc/core/params.h"

namespace rcc::sim {

/// The sand pit: a seeded heightfield with a power-law roughness spectrum and the wheel–sand
/// contact. The height's power spectral density falls as (spatial frequency)^−psd_exponent
/// between the longest and shortest wavelengths (ISO 8608's form; exponent 2 for natural
/// ground), scaled to roughness_rms_m over that band.
struct TerrainConfig {
  double size_m = 16.0;             // square, centred on the world origin
  double resolution_m = 0.025;      // heightfield sample spacing (≤ shortest_wavelength_m / 2)
  double roughness_rms_m = 0.002;   // RMS height over the band
  double longest_wavelength_m = 3.2;
  double shortest_wavelength_m = 0.05;
  double psd_exponent = 2.0;
  /// Radius of the flattened pads under the structure and the storage.
  double pad_radius_m = 1.8;
  double friction_mu = 0.8;
  /// Soft contact per wheel contact: normal spring and damper (sinkage a few mm under a wheel).
  double contact_stiffness_n_per_m = 4.0e4;
  double contact_damping_ns_per_m = 1.5e3;
  /// Force-dependent slip, as a slip ratio per unit traction coefficient: ODE's slip (m/s per N)
  /// is set per wheel to slip_per_traction · |wheel surface speed| / static wheel load, so the
  /// slip velocity is a speed-independent fraction of the rolling speed, as on sand. [world.soil]
  /// varies it along the path and per wheel.
  double slip_per_traction = 0.1;          // along the rolling direction (dContactSlip2)
  // Along the axle (dContactSlip1): loose sand lets a wheel skid sideways (fitted with V_B and the
  // soil to Table I's delayed drives, docs/world.md "Side slip").
  double lateral_slip_per_traction = 0.08;
  double rolling_resistance = 0.25;  // C_rr of sand: resisting force C_rr · N on every wheel

  template <class V>
  void visit(V& v) {
    v.real("size_m", size_m, {4.0, 100.0}, "m");
    v.real("resolution_m", resolution_m, {0.01, 1.0}, "m");
    v.real("roughness_rms_m", roughness_rms_m, {0.0, 0.1}, "m");
    v.real("longest_wavelength_m", longest_wavelength_m, {0.1, 20.0}, "m");
    v.real("shortest_wavelength_m", shortest_wavelength_m, {0.02, 5.0}, "m");
    v.real("psd_exponent", psd_exponent, {0.0, 4.0});
    v.real("pad_radius_m", pad_radius_m, {0.0, 10.0}, "m");
    v.real("friction_mu", friction_mu, {0.0, 5.0});
    v.real("contact_stiffness_n_per_m", contact_stiffness_n_per_m, {1.0e2, 1.0e8}, "N/m");
    v.real("contact_damping_ns_per_m", contact_damping_ns_per_m, {0.0, 1.0e6}, "N·s/m");
    v.real("slip_per_traction", slip_per_traction, {0.0, 10.0});
    v.real("lateral_slip_per_traction", lateral_slip_per_traction, {0.0, 10.0});
    v.real("rolling_resistance", rolling_resistance, {0.0, 1.0});
  }
};

/// Furrows left by grooming the pit: ridges along one heading (heading_rad from world x,
/// counter-clockwise, + N(0, heading_sigma_rad) drawn per pit from the seed's own stream), the
/// height varying across them only: a seeded 1-D profile, equal power per octave between the
/// longest and the shortest wavelength, scaled to rms_m, added to [world.terrain]'s roughness and
/// flattened on its pads. Along the furrows a wheel meets no bump; across them the rover rolls
/// and pitches. rms_m = 0 turns the furrows off.
struct FurrowConfig {
  double rms_m = 0.004;  // fitted to Table II's no-delay σ (docs/world.md)
  double heading_rad = 0.0;
  double heading_sigma_rad = 0.0;  // 0: every pit raked along heading_rad
  double longest_wavelength_m = 0.8;
  double shortest_wavelength_m = 0.2;

  template <class V>
  void visit(V& v) {
    v.real("rms_m", rms_m, {0.0, 0.05}, "m");
    v.real("heading_rad", heading_rad, {-3.2, 3.2}, "rad");
    v.real("heading_sigma_rad", heading_sigma_rad, {0.0, 3.2}, "rad");
    v.real("longest_wavelength_m", longest_wavelength_m, {0.05, 10.0}, "m");
    v.real("shortest_wavelength_m", shortest_wavelength_m, {0.05, 10.0}, "m");
  }
};

/// Sand that is looser in some places than in others: one seeded, smooth "looseness" field
/// u(x, y) ~ N(0, 1) with the given correlation length. Where the sand is loose (u > 0) a wheel
/// slips more, rolls against more resistance and sinks deeper, each factor exp(σ·u) (the
/// contact stiffness exp(−σ·u)). Each wheel reads the field where it stands, so slip and
/// sinkage vary along the path and from wheel to wheel.
struct SoilConfig {
  double correlation_length_m = 1.5;
  double slip_log_sigma = 0.15;               // σ of ln(slip factor)
  double rolling_resistance_log_sigma = 0.2;  // σ of ln(rolling-resistance factor)
  double sinkage_log_sigma = 0.3;             // σ of ln(1 / contact-stiffness factor)

  template <class V>
  void visit(V& v) {
    v.real("correlation_length_m", correlation_length_m, {0.05, 10.0}, "m");
    v.real("slip_log_sigma", slip_log_sigma, {0.0, 2.0});
    v.real("rolling_resistance_log_sigma", rolling_resistance_log_sigma, {0.0, 2.0});
    v.real("sinkage_log_sigma", sinkage_log_sigma, {0.0, 2.0});
  }
};

/// Ruts: the sand a loaded wheel has rolled over stays compacted. Each pass sinks it by a share
/// of what is left to compact, so after n passes the rut is z_n = f·z_max·(1 − (1 − z_1/z_max)^n)
/// (z_1 = depth_m, z_max = max_depth_m; f the soil's sinkage factor where the wheel rolls) and the
/// wheels stand in it (cpp/sim/src/ruts.h). depth_m = 0 turns the ruts off.
struct RutConfig {
  double depth_m = 0.0;       // the first pass's sinkage (ours); 0: no ruts
  double max_depth_m = 0.01;  // where the passes saturate (ours); at least depth_m

  template <class V>
  void visit(V& v) {
    v.real("depth_m", depth_m, {0.0, 0.05}, "m");
    v.real("max_depth_m", max_depth_m, {0.0001, 0.1}, "m");
  }
};

}  // namespace rcc::sim
