// Model fit and selection (see model_fit.h).
#include "rcc/vision/model_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "rcc/vision/camera_model.h"

namespace rcc::vision {
namespace {

struct LineFit {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
  double scale = 0.0;
  double residual = 0.0;
};

LineFit fit_line(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& s) {
  const double n = static_cast<double>(p.size());
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero();
  double s_mean = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p_mean += p[i] / n;
    s_mean += s[i] / n;
  }
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  double den = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    num += (s[i] - s_mean) * (p[i] - p_mean);
    den += (s[i] - s_mean) * (s[i] - s_mean);
  }
  LineFit f;
  const Eigen::Vector3d u_raw = num / den;
  f.scale = u_raw.norm();
  f.direction = u_raw / f.scale;
  f.origin = p_mean - s_mean * f.direction;
  double sq = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) sq += (p[i] - f.origin - s[i] * f.direction).squaredNorm();
  f.residual = std::sqrt(sq / n);
  return f;
}

std::string mm(double m) { return core::format_value(std::round(m * 1.0e4) / 10.0) + " mm"; }
std::string pct(double x) { return core::format_value(std::round(x * 1.0e4) / 100.0) + "%"; }

bool shares_candidate(const Detection& d, const GroupFit& a, const GroupFit& b) {
  for (int i : a.matches) {
    for (int j : b.matches) {
      if (d.matches[i].left == d.matches[j].left || d.matches[i].right == d.matches[j].right) return true;
    }
  }
  return false;
}

}  // namespace

ModelFitter::ModelFitter(core::BeamGeometry geometry, core::ModelConfig config,
                         core::StereoCameraConfig camera)
    : geometry_(geometry), config_(config), camera_(camera) {
  core::validate_fields(geometry_, "beam");
  core::validate_fields(config_, "vision.model");
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return geometry_.fiducial_inset_m[a] < geometry_.fiducial_inset_m[b];
  });
  for (int k = 0; k < 3; ++k) inset_[k] = geometry_.fiducial_inset_m[order_[k]];
  const double g01 = inset_[1] - inset_[0];
  const double g12 = inset_[2] - inset_[1];
  if (std::abs(g01 - g12) < 4.0 * config_.gap_tolerance_m || g01 < 4.0 * config_.gap_tolerance_m) {
    throw core::ConfigError("beam.fiducial_inset_*_m = (" + core::format_value(inset_[0]) + ", " +
                            core::format_value(inset_[1]) + ", " + core::format_value(inset_[2]) +
                            "): the gaps must differ by more than 4 x vision.model.gap_tolerance_m"
                            " so that the end and a missing disc are recognisable");
  }
}

double ModelFitter::tolerance_scale(double depth_m) const {
  return std::clamp(depth_m * depth_m, 1.0, config_.max_tolerance_scale);
}

std::vector<GroupFit> ModelFitter::fit_groups(const Detection& d, std::string* why,
                                              ReasonCode* code) const {
  const auto& m = d.matches;
  const double g01 = inset_[1] - inset_[0];
  const double g12 = inset_[2] - inset_[1];
  const double g02 = inset_[2] - inset_[0];
  const double half = geometry_.length_m / 2.0;
  const double max_tilt = std::sin(config_.max_tilt_rad);
  std::vector<GroupFit> groups;
  double best_fail = 1e30;
  std::string fail_text;

  auto radius_ok = [&](const StereoMatch& sm) {
    const double r_left = d.left[sm.left].major_px * sm.depth_m / camera_.fx_px;
    const double r_right = d.right[sm.right].major_px * sm.depth_m / camera_.fx_px;
    const double r = 0.5 * (r_left + r_right);
    return std::abs(r / geometry_.fiducial_radius_m - 1.0) <= config_.radius_tolerance;
  };
  std::vector<char> radius_good(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) radius_good[i] = radius_ok(m[i]) ? 1 : 0;
  auto distinct = [&](int i, int j) { return m[i].left != m[j].left && m[i].right != m[j].right; };

  for (int a = 0; a < static_cast<int>(m.size()); ++a) {
    if (!radius_good[a]) continue;
    const double k = tolerance_scale(m[a].depth_m);
    const double tol = config_.gap_tolerance_m * k + config_.scale_tolerance * k * g02;
    for (int c = 0; c < static_cast<int>(m.size()); ++c) {
      if (c == a || !radius_good[c] || !distinct(a, c)) continue;
      const double d_ac = (m[c].point_m - m[a].point_m).norm();
      if (std::abs(d_ac - g02) > tol) continue;
      for (int b = 0; b < static_cast<int>(m.size()); ++b) {
        if (b == a || b == c || !radius_good[b] || !distinct(a, b) || !distinct(b, c)) continue;
        if (std::abs((m[b].point_m - m[a].point_m).norm() - g01) > tol) continue;
        if (std::abs((m[c].point_m - m[b].point_m).norm() - g12) > tol) continue;
        // The three discs of one end look alike: the same 3-D size (blob major axis · Z / f),
        // per image the same area · Z^2 and an equally even plateau. A glint merged with one
        // disc (often in one image only) breaks this, and its centroid shift would tilt the
        // heading by more than the line fit can show. Each measure is scored against its limit
        // (1 = at the limit); any score above 1, or their sum above consistency_sum_max, rejects.
        double r_min = 1e30, r_max = 0.0;
        for (int q : {a, b, c}) {
          const double r3 = 0.5 * (d.left[m[q].left].major_px + d.right[m[q].right].major_px) * m[q].depth_m;
          r_min = std::min(r_min, r3);
          r_max = std::max(r_max, r3);
        }
        const double size_score = (r_max / r_min - 1.0) / config_.size_consistency;
        double plateau_score = 0.0;
        double area_score = 0.0;
        for (int side = 0; side < 2; ++side) {
          const std::vector<Candidate>& cands = side == 0 ? d.left : d.right;
          const double sigma = side == 0 ? d.left_stats.noise_sigma : d.right_stats.noise_sigma;
          std::vector<double> spread;  // of the unsaturated discs (a clipped plateau is flat)
          double area_min = 1e30, area_max = 0.0, px_min = 1e30;
          for (int q : {a, b, c}) {
            const Candidate& cand = cands[side == 0 ? m[q].left : m[q].right];
            if (!cand.saturated) spread.push_back(cand.plateau_spread);
            const double scaled = cand.area_px * m[q].depth_m * m[q].depth_m;  // area ~ Z^-2
            area_min = std::min(area_min, scaled);
            area_max = std::max(area_max, scaled);
            px_min = std::min(px_min, cand.area_px);
          }
          std::sort(spread.begin(), spread.end());
          if (spread.size() >= 2) {
            const double top = spread.back();
            const double next = spread[spread.size() - 2];
            plateau_score = std::max(plateau_score, (top - next) /
                                                        ((config_.plateau_consistency - 1.0) * next + 3.0 * sigma));
          }
          // The 0.5 / sqrt(area) term is the rim's pixel-count noise.
          area_score = std::max(area_score, (area_max / area_min - 1.0) /
                                                (config_.area_consistency + 0.5 / std::sqrt(std::max(px_min, 1.0))));
        }
        const double consistency = size_score + plateau_score + area_score;
        if (size_score > 1.0 || plateau_score > 1.0 || area_score > 1.0 ||
            consistency > config_.consistency_sum_max) {
          if (best_fail > 1.0 + 1e-9) {
            fail_text = "the three discs of a fiducial group do not look alike (size " +
                        core::format_value(std::round(size_score * 100) / 100) + ", plateau " +
                        core::format_value(std::round(plateau_score * 100) / 100) + ", area " +
                        core::format_value(std::round(area_score * 100) / 100) +
                        " of their limits): a glint over a disc?";
            best_fail = 1.0 + 1e-9;
          }
          continue;
        }
        const bool left_end = (m[c].point_m - m[a].point_m).y() < 0.0;
        const double sign = left_end ? 1.0 : -1.0;
        const std::vector<Eigen::Vector3d> pts{m[a].point_m, m[b].point_m, m[c].point_m};
        const std::vector<double> s{sign * (half - inset_[0]), sign * (half - inset_[1]),
                                    sign * (half - inset_[2])};
        const LineFit f = fit_line(pts, s);
        const double depth = (m[a].depth_m + m[b].depth_m + m[c].depth_m) / 3.0;
        const double kk = tolerance_scale(depth);
        const double scale_err = std::abs(f.scale - 1.0);
        const double scale_tol = config_.scale_tolerance * kk;
        const double res_tol = config_.residual_max_m * kk;
        const double badness = std::max(scale_err / scale_tol, f.residual / res_tol);
        if (badness > 1.0 || std::abs(f.direction.z()) > max_tilt) {
          if (badness < best_fail) {
            best_fail = badness;
            fail_text = "closest fiducial group at " + mm(depth) + " depth: residual " +
                        mm(f.residual) + " (limit " + mm(res_tol) + "), span off the model by " +
                        pct(f.scale - 1.0) + " (limit " + pct(scale_tol) +
                        ") — a wrong baseline or focal length in the camera config shows as a span error";
            if (std::abs(f.direction.z()) > max_tilt) fail_text += ", tilted beyond max_tilt_rad";
          }
          continue;
        }
        GroupFit g;
        g.left_end = left_end;
        g.matches = {a, b, c};
        g.origin = f.origin;
        g.direction = f.direction;
        g.residual_m = f.residual;
        g.scale = f.scale;
        g.depth_m = depth;
        g.consistency = consistency;
        g.grasp_point_m = f.origin + sign * (half - geometry_.grasp_inset_m) * f.direction;
        groups.push_back(g);
      }
    }
  }

  // Ambiguity: groups sharing a candidate must describe the same fiducials.
  std::vector<char> keep(groups.size(), 1);
  std::string ambiguity;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      if (!shares_candidate(d, groups[i], groups[j])) continue;
      const double apart = (groups[i].grasp_point_m - groups[j].grasp_point_m).norm();
      if (groups[i].left_end == groups[j].left_end && apart <= config_.ambiguity_m) {
        // The same group found twice (e.g. a clutter spot merged into one disc's neighbour):
        // keep the better fit.
        if (groups[i].residual_m <= groups[j].residual_m) keep[j] = 0; else keep[i] = 0;
      } else {
        ambiguity = "two fiducial groups share a blob but disagree by " + mm(apart);
        keep[i] = 0;
        keep[j] = 0;
      }
    }
  }
  std::vector<GroupFit> kept;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (keep[i]) kept.push_back(groups[i]);
  }
  // Join the two ends of one beam.
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (!kept[i].left_end || kept[i].partner >= 0) continue;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      if (kept[j].left_end || kept[j].partner >= 0) continue;
      std::vector<Eigen::Vector3d> pts;
      std::vector<double> s;
      for (const GroupFit* g : {&kept[i], &kept[j]}) {
        const double sign = g->left_end ? 1.0 : -1.0;
        for (int q = 0; q < 3; ++q) {
          pts.push_back(m[g->matches[q]].point_m);
          s.push_back(sign * (half - inset_[q]));
        }
      }
      const LineFit f = fit_line(pts, s);
      const double kk = tolerance_scale(std::max(kept[i].depth_m, kept[j].depth_m));
      if (f.residual <= 1.5 * config_.residual_max_m * kk &&
          std::abs(f.scale - 1.0) <= config_.scale_tolerance * kk) {
        kept[i].partner = static_cast<int>(j);
        kept[j].partner = static_cast<int>(i);
        for (GroupFit* g : {&kept[i], &kept[j]}) {
          const double sign = g->left_end ? 1.0 : -1.0;
          g->origin = f.origin;
          g->direction = f.direction;
          g->residual_m = f.residual;
          g->scale = f.scale;
          g->grasp_point_m = f.origin + sign * (half - geometry_.grasp_inset_m) * f.direction;
        }
        break;
      }
    }
  }

  if (kept.empty()) {
    int usable_left = 0, usable_right = 0, border = 0;
    for (const Candidate& c : d.left) {
      usable_left += c.touches_border ? 0 : 1;
      border += c.touches_border ? 1 : 0;
    }
    for (const Candidate& c : d.right) {
      usable_right += c.touches_border ? 0 : 1;
      border += c.touches_border ? 1 : 0;
    }
    if (usable_left == 0 || usable_right == 0) {
      *code = border > 0 ? ReasonCode::kOutOfView : ReasonCode::kNoCandidates;
      *why = std::string(border > 0 ? "fiducials cut by the image border; " : "") +
             "no fiducial candidates in the " + (usable_left == 0 ? "left" : "right") +
             " image (threshold grey " +
             core::format_value(usable_left == 0 ? d.left_stats.threshold : d.right_stats.threshold) + ")";
    } else if (!ambiguity.empty()) {
      *code = ReasonCode::kModelMismatch;
      *why = "ambiguous: " + ambiguity;
    } else if (!fail_text.empty()) {
      *code = ReasonCode::kResidualTooLarge;
      *why = fail_text;
    } else if (border > 0) {
      *code = ReasonCode::kOutOfView;
      *why = "no complete fiducial group: " + std::to_string(border) +
             " blob(s) cut by the image border, " + std::to_string(m.size()) + " stereo matches";
    } else {
      *code = ReasonCode::kModelMismatch;
      *why = "no three stereo matches fit the model of three fiducials per end (" +
             std::to_string(usable_left) + " left, " + std::to_string(usable_right) +
             " right candidates, " + std::to_string(m.size()) + " matches)";
    }
  }
  return kept;
}

Observation ModelFitter::estimate(const Detection& d, EndSelection end,
                                  ObserveTarget target) const {
  const bool storage = target == ObserveTarget::kStorage;
  auto with_counts = [&](Observation o, int groups) {
    o.n_left_candidates = static_cast<int>(d.left.size());
    o.n_right_candidates = static_cast<int>(d.right.size());
    o.n_matches = static_cast<int>(d.matches.size());
    o.n_groups = groups;
    return o;
  };
  if (d.problem != ReasonCode::kNone) {
    return with_counts(Observation::invalid(d.problem, d.problem_text), 0);
  }
  std::string why;
  ReasonCode code = ReasonCode::kNone;
  const std::vector<GroupFit> groups = fit_groups(d, &why, &code);
  if (groups.empty()) return with_counts(Observation::invalid(code, why), 0);

  auto mean_z = [&](const GroupFit& g) {
    double z = 0.0;
    for (int q : g.matches) z += d.matches[q].point_m.z() / 3.0;
    return z;
  };
  std::vector<int> eligible;
  double top = -1e30;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (!storage && mean_z(groups[i]) > config_.ignore_above_z_m) continue;
    eligible.push_back(static_cast<int>(i));
    top = std::max(top, mean_z(groups[i]));
  }
  if (eligible.empty()) {
    return with_counts(Observation::invalid(ReasonCode::kOutOfView,
                                            "only fiducials above vision.model.ignore_above_z_m "
                                            "are in view (a carried beam or a stored one), none "
                                            "of the structure's"),
                       static_cast<int>(groups.size()));
  }
  int best = -1;
  for (int i : eligible) {
    const GroupFit& g = groups[i];
    if (!storage && mean_z(g) < top - 0.5 * geometry_.height_m) continue;
    if (end == EndSelection::kLeft && !g.left_end) continue;
    if (end == EndSelection::kRight && g.left_end) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const GroupFit& held = groups[best];
    // Storage: the nearest stored beam; structure: the end laterally nearest the rover.
    const bool better = storage ? g.grasp_point_m.x() < held.grasp_point_m.x()
                                : std::abs(g.grasp_point_m.y()) < std::abs(held.grasp_point_m.y());
    if (better) best = i;
  }
  if (best < 0) {
    return with_counts(
        Observation::invalid(ReasonCode::kOutOfView,
                             std::string("the ") + (end == EndSelection::kLeft ? "left" : "right") +
                                 (storage ? " end of a stored beam is not in view (another end is)"
                                          : " end of the structure's top beam is not in view (the other end is)")),
        static_cast<int>(groups.size()));
  }
  const GroupFit& g = groups[best];
  // Hidden top course: an unexplained blob where the fiducials of the course above would be.
  if (!storage) {
    std::vector<char> explained(d.left.size(), 0);
    for (const GroupFit& other : groups) {
      for (int q : other.matches) explained[d.matches[q].left] = 1;
    }
    const Eigen::Isometry3d cam_from_rover =
        (camera_.calibration() * camera_.chassis_from_camera(core::StereoSide::kLeft)).inverse();
    const double sign = g.left_end ? 1.0 : -1.0;
    const double s_outer = sign * (geometry_.length_m / 2.0 - inset_[0]);
    const double s_inner = sign * (geometry_.length_m / 2.0 - inset_[2]);
    const double s_lo = std::min(s_outer, s_inner) - 0.2;
    const double s_hi = std::max(s_outer, s_inner) + 0.2;
    const double r_px = camera_.fx_px * geometry_.fiducial_radius_m / g.depth_m;
    std::vector<Eigen::Vector2d> band;
    bool band_cut = false;     // the image border cuts the band
    bool band_hidden = false;  // a beam seen above ignore_above_z_m covers it
    for (int k = 0; k <= 40; ++k) {
      const double s = s_lo + (s_hi - s_lo) * k / 40.0;
      const Eigen::Vector3d p = g.origin + s * g.direction + Eigen::Vector3d(0, 0, geometry_.height_m);
      Eigen::Vector2d uv;
      const bool projected = project(camera_, cam_from_rover * p, &uv);
      if (projected) band.push_back(uv);
      // The core of the band (the group's span ± 0.1 m, where an alternately offset course
      // above would carry its discs) must be in the image, or the top cannot be confirmed.
      const bool core = s >= std::min(s_outer, s_inner) - 0.1 && s <= std::max(s_outer, s_inner) + 0.1;
      if (core && (!projected || uv.x() < r_px || uv.y() < r_px || uv.x() > camera_.width_px - 1 - r_px ||
                   uv.y() > camera_.height_px - 1 - r_px)) {
        band_cut = true;
      }
    }
    // A beam whose fiducials we see above ignore_above_z_m (the carried beam) may hide the band
    // behind its face: then the top cannot be confirmed either.
    for (const GroupFit& other : groups) {
      if (mean_z(other) <= config_.ignore_above_z_m || other.depth_m >= g.depth_m) continue;
      const double half_len = geometry_.length_m / 2.0;
      const double half_h = geometry_.height_m / 2.0;
      std::vector<cv::Point2f> face;
      for (const auto& [sl, zh] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
        const Eigen::Vector3d p = other.origin + sl * half_len * other.direction +
                                  Eigen::Vector3d(0.0, 0.0, zh * half_h);
        Eigen::Vector2d uv;
        if (project(camera_, cam_from_rover * p, &uv)) face.emplace_back(uv.x(), uv.y());
      }
      if (face.size() < 4) continue;
      for (const Eigen::Vector2d& q : band) {
        if (cv::pointPolygonTest(face, cv::Point2f(q.x(), q.y()), true) > -r_px) {
          band_hidden = true;
          break;
        }
      }
    }
    if (band_cut || band_hidden) {
      const char* reason =
          band_cut ? "the view above the best fit is cut by the image border: cannot confirm it is "
                     "the top of the structure"
                   : "the view above the best fit is hidden by a nearer beam seen above "
                     "vision.model.ignore_above_z_m: cannot confirm it is the top of the structure";
      return with_counts(Observation::invalid(ReasonCode::kOutOfView, reason),
                         static_cast<int>(groups.size()));
    }
    // Too small to hide a disc, or triangulated behind the band: explained.
    const Eigen::Vector3d band_a = g.origin + s_lo * g.direction + Eigen::Vector3d(0, 0, geometry_.height_m);
    const Eigen::Vector3d band_b = g.origin + s_hi * g.direction + Eigen::Vector3d(0, 0, geometry_.height_m);
    std::vector<char> elsewhere(d.left.size(), 0);
    std::vector<char> near_band(d.left.size(), 0);
    for (const StereoMatch& sm : d.matches) {
      const Eigen::Vector3d ab = band_b - band_a;
      const double t = std::clamp((sm.point_m - band_a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const double dist = (band_a + t * ab - sm.point_m).norm();
      // Only a blob behind the band cannot hide it; one in front can, wherever it is.
      (dist > 0.05 && sm.depth_m > g.depth_m ? elsewhere : near_band)[sm.left] = 1;
    }
    for (std::size_t k = 0; k < d.left.size(); ++k) {
      // Behind the band, and no bigger than one disc (a blob that swallowed discs triangulates
      // anywhere): explained.
      if (elsewhere[k] && !near_band[k] && d.left[k].major_px < 1.5 * r_px) explained[k] = 1;
      // (A blob cut by the border may be a fragment of a disc: never explained by its size.)
      if (d.left[k].major_px < 0.8 * r_px && !d.left[k].touches_border) explained[k] = 1;
    }
    for (std::size_t k = 0; k < d.left.size(); ++k) {
      if (explained[k]) continue;
      const Candidate& c = d.left[k];
      const Eigen::Vector2d q(c.u_px, c.v_px);
      double nearest = 1e30;
      for (std::size_t i = 0; i + 1 < band.size(); ++i) {
        const Eigen::Vector2d a = band[i];
        const Eigen::Vector2d ab = band[i + 1] - a;
        const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
        nearest = std::min(nearest, (a + t * ab - q).norm());
      }
      if (nearest < c.major_px + 1.5 * r_px + 2.0) {
        return with_counts(
            Observation::invalid(ReasonCode::kModelMismatch,
                                 "a blob at (" + core::format_value(std::round(c.u_px)) + ", " +
                                     core::format_value(std::round(c.v_px)) +
                                     ") px lies where the fiducials of a course above the best fit "
                                     "would be: the top of the structure may be hidden"),
            static_cast<int>(groups.size()));
      }
    }
  }
  Observation o;
  o.valid = true;
  o.reason_code = ReasonCode::kNone;
  o.reason = "ok";
  fill_from_line(geometry_, g.origin, g.direction, g.left_end, g.partner >= 0, &o);
  o.residual_m = g.residual_m;
  o.consistency = g.consistency;
  std::vector<const GroupFit*> used{&g};
  if (g.partner >= 0) used.push_back(&groups[g.partner]);
  for (const GroupFit* u : used) {
    for (int q : u->matches) {
      o.points_m.push_back(d.matches[q].point_m);
      o.match_indices.push_back(q);
    }
  }
  return with_counts(o, static_cast<int>(groups.size()));
}

}  // namespace rcc::vision
