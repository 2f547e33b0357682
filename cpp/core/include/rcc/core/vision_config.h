// [vision]: parameters of the synthetic stereo camera (render), of fiducial detection (detect)
// and of the model fit that validates an observation (model): plain structs (rcc/core/params.h),
// read by rcc_config and used by rcc_vision. config/vision.toml restates every default with its
// reason.
//
// Grey levels are 8-bit levels (0..255). Tolerances that grow with range are given at 1 m and
// scaled by (Z / 1 m)^2, Z the depth of the fiducial group, never below their 1 m value: stereo
// depth error grows with Z^2 (dZ = Z^2 / (f B) · d_disparity).
#pragma once

#include <string>

#include "rcc/core/params.h"

namespace rcc::core {

/// [vision.render]: the simulated sensor and scene lighting.
struct RenderConfig {
  double background_level = 10.0;        // dark ambient scene (sand at night / in shade)
  double face_level = 6.0;               // beam face above background (diffuse, ambient lit)
  double disc_level_at_1m = 320.0;       // retro-reflective disc under the rover's flash, at 1 m
  double falloff_exponent = 2.0;         // flash irradiance ~ 1 / d^2
  double blur_sigma_px = 0.8;            // optics + focus
  double noise_sigma = 1.5;              // read noise, grey levels (1 sigma)
  double shot_noise_gain = 0.02;         // variance added per grey level of signal
  int supersample = 8;                   // sub-samples per pixel side on disc edges
  int noise_frames = 4;                  // pre-generated unit-Gaussian frames, used at offsets
  int clutter_image_spots = 3;           // random bright spots per image (glints), unmatched
  int clutter_world_spots = 3;           // random bright 3-D spots seen by both cameras
  double max_range_m = 5.0;              // discs farther than this are not drawn
  double max_obliqueness_rad = 1.3090;   // 75°: discs seen more edge-on are not drawn

  template <class V>
  void visit(V& v) {
    v.real("background_level", background_level, {0.0, 255.0}, "grey level");
    v.real("face_level", face_level, {0.0, 255.0}, "grey level");
    v.real("disc_level_at_1m", disc_level_at_1m, {0.0, 1.0e4}, "grey level");
    v.real("falloff_exponent", falloff_exponent, {0.0, 4.0});
    v.real("blur_sigma_px", blur_sigma_px, {0.0, 5.0}, "px");
    v.real("noise_sigma", noise_sigma, {0.0, 50.0}, "grey level");
    v.real("shot_noise_gain", shot_noise_gain, {0.0, 10.0}, "grey level");
    v.integer("supersample", supersample, {1, 16});
    v.integer("noise_frames", noise_frames, {1, 64});
    v.integer("clutter_image_spots", clutter_image_spots, {0, 1000});
    v.integer("clutter_world_spots", clutter_world_spots, {0, 1000});
    v.real("max_range_m", max_range_m, {0.1, 100.0}, "m");
    v.real("max_obliqueness_rad", max_obliqueness_rad, {0.0, 1.5708}, "rad");
  }
};

/// [vision.detect]: candidates in one image and left-right matching.
struct DetectConfig {
  double min_contrast_levels = 12.0;     // threshold at least this far above the background
  double threshold_sigmas = 6.0;         // ... and this many noise sigmas above it
  double weight_floor_sigmas = 3.0;      // pixels below bg + this many sigmas get no weight
  int min_area_px = 5;                   // smaller blobs are noise
  int max_area_px = 20000;               // larger blobs are not fiducials
  double min_axis_ratio = 0.3;           // minor/major axis: fiducials up to ~70° oblique
  double min_fill = 0.6;                 // blob area / area of its moment ellipse
  double max_plateau_spread = 0.15;      // a disc is evenly bright: (p95 - p25) of its plateau
  double plateau_spread_sigmas = 4.0;    //   over p95, or over the noise sigma (whichever is
                                         //   larger) beyond this: a glint overlaps it
  int border_margin_px = 2;              // blobs touching this margin are cut by the border
  double saturation_level = 250.0;       // a pixel this bright counts as saturated
  double max_saturated_fraction = 0.05;  // more saturated pixels: a bad (washed-out) image
  double max_background_level = 200.0;  // a brighter median: a bad (washed-out) image
  double min_background_level = 2.0;    // a darker median: a bad (black) image
  int halo_px = 2;                       // contour dilation that takes in the blurred rim
  double epipolar_tolerance_px = 1.5;    // |v_left - v_right| after undistortion
  double min_range_m = 0.2;              // disparity search window: depth from ...
  double max_range_m = 5.0;              // ... to
  double max_area_ratio = 2.0;           // left/right blob areas of one disc agree within this
  int max_candidates = 200;              // more candidates per image: a bad (cluttered) image

  template <class V>
  void visit(V& v) {
    v.real("min_contrast_levels", min_contrast_levels, {1.0, 255.0}, "grey level");
    v.real("threshold_sigmas", threshold_sigmas, {0.0, 100.0});
    v.real("weight_floor_sigmas", weight_floor_sigmas, {0.0, 100.0});
    v.integer("min_area_px", min_area_px, {1, 100000});
    v.integer("max_area_px", max_area_px, {1, 10000000});
    v.real("min_axis_ratio", min_axis_ratio, {0.0, 1.0});
    v.real("min_fill", min_fill, {0.0, 1.0});
    v.real("max_plateau_spread", max_plateau_spread, {0.0, 1.0});
    v.real("plateau_spread_sigmas", plateau_spread_sigmas, {0.0, 100.0});
    v.integer("border_margin_px", border_margin_px, {0, 100});
    v.real("saturation_level", saturation_level, {1.0, 255.0}, "grey level");
    v.real("max_saturated_fraction", max_saturated_fraction, {0.0, 1.0});
    v.real("max_background_level", max_background_level, {0.0, 255.0}, "grey level");
    v.real("min_background_level", min_background_level, {0.0, 255.0}, "grey level");
    v.integer("halo_px", halo_px, {0, 20});
    v.real("epipolar_tolerance_px", epipolar_tolerance_px, {0.01, 50.0}, "px");
    v.real("min_range_m", min_range_m, {0.01, 100.0}, "m");
    v.real("max_range_m", max_range_m, {0.1, 1000.0}, "m");
    v.real("max_area_ratio", max_area_ratio, {1.0, 100.0});
    v.integer("max_candidates", max_candidates, {3, 100000});
  }
};

/// [vision.model]: the three-fiducials-per-end model fit that accepts or rejects an observation.
struct ModelConfig {
  double gap_tolerance_m = 0.002;        // each disc-to-disc distance vs the model, at 1 m
  double residual_max_m = 0.0008;        // RMS of the line fit, at 1 m
  double scale_tolerance = 0.0025;       // |fitted span / model span - 1|, at 1 m
  double radius_tolerance = 0.5;         // disc radius from blob size vs model, fraction
  double size_consistency = 0.05;        // the group's three radii (major axis · Z / f) agree:
                                         // max / min - 1 (a disc merged with a glint is bigger)
  double plateau_consistency = 1.5;      // per image, the largest plateau spread of a group's
                                         // discs <= this x the median + 3 noise sigmas
  double area_consistency = 0.10;        // per image, blob areas · Z^2 of a group: max / min - 1
                                         // <= this + 0.5 / sqrt(smallest area in px)
  double consistency_sum_max = 1.8;      // the three scores (1 = at its limit) may not add up
                                         // beyond this
  double max_tilt_rad = 0.35;            // 20°: the fiducial line must be near level
  double max_tolerance_scale = 16.0;     // cap of the (Z / 1 m)^2 growth (4 m)
  double ambiguity_m = 0.003;            // two conflicting fits farther apart: ambiguous
  // Rover-frame z above which a group is not the structure (the carried beam's own fiducials).
  double ignore_above_z_m = 0.15;

  template <class V>
  void visit(V& v) {
    v.real("gap_tolerance_m", gap_tolerance_m, {1.0e-5, 0.1}, "m");
    v.real("residual_max_m", residual_max_m, {1.0e-5, 0.1}, "m");
    v.real("scale_tolerance", scale_tolerance, {1.0e-5, 0.5});
    v.real("radius_tolerance", radius_tolerance, {0.01, 10.0});
    v.real("size_consistency", size_consistency, {0.001, 10.0});
    v.real("plateau_consistency", plateau_consistency, {1.0, 100.0});
    v.real("area_consistency", area_consistency, {0.0, 10.0});
    v.real("consistency_sum_max", consistency_sum_max, {0.0, 100.0});
    v.real("max_tilt_rad", max_tilt_rad, {0.0, 1.5708}, "rad");
    v.real("max_tolerance_scale", max_tolerance_scale, {1.0, 1.0e4});
    v.real("ambiguity_m", ambiguity_m, {1.0e-5, 1.0}, "m");
    v.real("ignore_above_z_m", ignore_above_z_m, {-10.0, 10.0}, "m");
  }
};

/// [vision.occlusion]: fault injection (simulation only). Over the simulated-time window
/// [start_s, start_s + duration_s) of the world's clock, both rovers' cameras are washed out (dust
/// on the lenses, glare): the rendered images become a uniform grey before detection, so the real
/// detector finds no fiducial and the observation is "not visible". duration_s = 0: no fault.
struct OcclusionConfig {
  double start_s = 0.0;
  double duration_s = 0.0;
  int grey_level = 200;  // 8-bit grey of a washed-out image

  bool covers(double time_s) const { return duration_s > 0.0 && time_s >= start_s && time_s < start_s + duration_s; }

  template <class V>
  void visit(V& v) {
    v.real("start_s", start_s, {0.0, 1.0e6}, "s");
    v.real("duration_s", duration_s, {0.0, 1.0e6}, "s");
    v.integer("grey_level", grey_level, {0, 255});
  }
};

/// [vision]
struct VisionConfig {
  /// Observations taken before the executive reports "not visible" (§3.2.1: "repeating
  /// observations as necessary").
  int max_attempts = 3;
  RenderConfig render;
  DetectConfig detect;
  ModelConfig model;
  OcclusionConfig occlusion;

  template <class V>
  void visit(V& v) {
    v.integer("max_attempts", max_attempts, {1, 100});
    v.section("render", render);
    v.section("detect", detect);
    v.section("model", model);
    v.section("occlusion", occlusion);
  }

  /// Field ranges, then the cross-field rules. Throws ConfigError naming the keys.
  void validate(const std::string& prefix = "vision") const {
    validate_fields(*this, prefix);
    if (detect.min_range_m >= detect.max_range_m) {
      throw ConfigError(prefix + ".detect.min_range_m = " + format_value(detect.min_range_m) +
                        " must be below detect.max_range_m = " + format_value(detect.max_range_m));
    }
    if (detect.min_area_px >= detect.max_area_px) {
      throw ConfigError(prefix + ".detect.min_area_px = " + std::to_string(detect.min_area_px) +
                        " must be below detect.max_area_px = " + std::to_string(detect.max_area_px));
    }
  }
};

}  // namespace rcc::core
