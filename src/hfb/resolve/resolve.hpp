// Stage 5 of the pipeline (paper 4.3, 4.4): from the chosen, possibly overlapping boxes to a
// processing order in which subtracting the earlier boxes from each box leaves a valid
// height-field block. Boxes are snapped and shrunk, cycles of the conflict graph are broken by
// splitting boxes, the order is Kahn's algorithm on the reversed graph, smallest block first;
// then poor blocks are moved ahead and same-direction boxes merged (docs/resolve.md).
#pragma once

#include <cstddef>
#include <vector>

#include "hfb/resolve/conflict.hpp"
#include "hfb/resolve/improve.hpp"
#include "hfb/resolve/material.hpp"
#include "hfb/resolve/snap.hpp"

namespace hfb {

struct ResolveOptions {
  /// Elementary cycles enumerated for the report (0..1e7); the choice of the edges to split
  /// uses strongly connected components and does not depend on it.
  std::size_t max_reported_cycles = 100000;
  /// Splits allowed before giving up with a SolverError (1..1e6); termination is guaranteed
  /// (paper 4.3), this only guards against bugs.
  int max_splits = 10000;
  /// Also consider cutting a box across its milling direction at the conflicting face (two
  /// pieces instead of up to six; beyond the paper, which cuts only along the direction).
  bool cut_across = true;
  /// Snapping and shrinking before the graph (paper 4.4); needs a SnapContext.
  SnapOptions snap;
  /// A block with less estimated material than this is tiny (paper 4.4); model units cubed,
  /// >= 0 (0: none is). Negative: not set; decompose makes it 8 grid cells (a cube two grid
  /// units wide), resolve_overlaps treats it as 0.
  double tiny_volume = -1.0;
  /// A block whose material, where a subtraction cut it, is thinner than this between opposite
  /// faces has a narrow feature (paper 4.4); model units, >= 0 (0: none has). Negative: not
  /// set; decompose makes it two grid units (the reference's two mean edge lengths),
  /// resolve_overlaps treats it as 0.
  double narrow_width = -1.0;
  /// Move tiny or narrow blocks ahead of the boxes they overlap when that helps (4.4).
  bool reorder = true;
  /// Merge same-direction boxes into their bounding box when that saves blocks (4.4,
  /// post-processing); needs a SnapContext for the validity checks.
  bool merge = true;

  /// These options with the unset grid-based defaults filled in for a grid of `spacing`
  /// (model units per grid unit).
  [[nodiscard]] ResolveOptions with_grid_defaults(double spacing) const;
};

struct ResolveStats {
  SnapStats snap;
  int conflict_edges = 0;      ///< edges of the initial conflict graph
  std::size_t cycles = 0;      ///< elementary cycles of the initial graph (capped)
  bool cycles_capped = false;  ///< the enumeration stopped at max_reported_cycles
  int splits = 0;              ///< boxes split to break cycles
  int reordered = 0;           ///< poor blocks moved ahead of the boxes they overlap
  int merged = 0;              ///< pairs of same-direction boxes merged
  int poor_blocks = 0;         ///< blocks estimated tiny or narrow in the final order
};

struct ResolveResult {
  std::vector<ResolvedBox> order;
  ResolveStats stats;
};

/// Snaps and shrinks the boxes when `snap` is given (checking every move against it), orders
/// them, splitting boxes on cycles, then improves the order (merging only with `snap`).
ResolveResult resolve_overlaps(const std::vector<PlacedBox>& boxes, const MaterialProbe& material,
                               const MaterialVolume& volume, const ResolveOptions& options = {},
                               const SnapContext* snap = nullptr);

}  // namespace hfb
