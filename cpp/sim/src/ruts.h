// Room: the ruts — the sand a loaded wheel has compacted (internal to rcc_sim; contact.cc).
//
// Law (ours; the shape of multi-pass sinkage on sand, each pass sinking less than the one before
// as the sand nears its densest packing): a pass of a loaded wheel sinks the sand by a share of
// what is left to compact, so after n passes the rut is
//   z_n = f·z_max·(1 − q^n),   q = 1 − z_1/z_max,
// that is z_max·(1 − exp(−n/n0)) with n0 = −1/ln q: the first pass sinks z_1 (RutConfig::depth_m),
// the k-th z_1·q^(k−1), the rut saturating at z_max (max_depth_m). f is the soil's sinkage factor
// where the wheel rolls (1 / SoilFactors::stiffness, terrain.h): loose sand ruts deeper.
//
// Where: the front half of the wheel's contact compacts. While the wheel's centre rolls ds along
// its rolling direction d, every node of the height map's grid in the band ahead of it —
// 0 ≤ s ≤ r/2 along the way it moves, |a| ≤ w/2 + h across (w the tyre's width, 0 for a disc; h
// the grid spacing) — takes |ds| / (r/2) of a pass. A node the wheel rolls over has taken one
// whole pass when the centre reaches it, and the wheel stands in the rut it leaves: its envelope
// (wheel_envelope.h) reads the compacted sand under and behind it and the fresh sand ahead. The
// spacing h each side puts the footprint's edges on the rut's floor, not on the walls the
// bilinear reading makes between a compacted and a fresh node (ours: a rut a little wider than
// its tyre). A wheel that skids sideways or stands still compacts nothing more; a lifted wheel
// nothing at all.
//
// The depth is kept on the nodes and read bilinearly, beside the pit's own heights (HeightMap),
// which it lowers for the wheels only. The pit is raked under the settled team (the ruts start
// after the world's settling); a new world is a fresh pit.
#pragma once

#include <vector>

#include "rcc/sim/world_config.h"

namespace rcc::sim::detail {

/// One wheel's roll over one step: its centre's ground point (x, y) at the step's end, its unit
/// rolling direction (dx, dy), how far its centre moved along it (m, signed), its radius, the rut's
/// width and the soil's sinkage factor where it rolls.
struct WheelRoll {
  double x_m = 0.0, y_m = 0.0;
  double dx = 1.0, dy = 0.0;
  double travel_m = 0.0;
  double radius_m = 0.0;
  double width_m = 0.0;
  double sinkage_factor = 1.0;
};

class RutMap {
 public:
  /// A grid of `samples`² nodes `spacing_m` apart from (−size/2, −size/2): the height map's.
  RutMap(const RutConfig& config, int samples, double spacing_m, double size_m);

  /// Compacts the band ahead of one wheel by its roll (the law above).
  void compact(const WheelRoll& roll);
  /// The rut's depth at a world point (m, ≥ 0; bilinear in the nodes, clamped to the map).
  double depth_m(double x_m, double y_m) const;

 private:
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * n_ + ix; }

  double max_depth_ = 0.0;
  double q_ = 0.0;  // the share of what is left to compact that a pass leaves
  int n_ = 0;
  double spacing_ = 0.0;
  double size_ = 0.0;
  std::vector<double> depth_;      // m, per node
  std::vector<double> remaining_;  // q^n per node: the share still to compact
};

}  // namespace rcc::sim::detail
