// Stage 5 of the pipeline (paper 4.3): from the chosen, possibly overlapping boxes to a
// processing order in which subtracting the earlier boxes from each box leaves a valid
// height-field block. Cycles of the conflict graph are broken by splitting boxes; the order is
// Kahn's algorithm on the reversed graph, smallest block first.
#pragma once

#include <cstddef>
#include <vector>

#include "hfb/resolve/conflict.hpp"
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
};

/// A box in processing order: block i is the solid inside box i minus boxes 0..i-1.
struct ResolvedBox {
  Box box;
  Direction direction = Direction::pos_z;
  int source = -1;  ///< index of the input box it is (a piece of)
};

struct ResolveStats {
  SnapStats snap;
  int conflict_edges = 0;      ///< edges of the initial conflict graph
  std::size_t cycles = 0;      ///< elementary cycles of the initial graph (capped)
  bool cycles_capped = false;  ///< the enumeration stopped at max_reported_cycles
  int splits = 0;              ///< boxes split to break cycles
};

struct ResolveResult {
  std::vector<ResolvedBox> order;
  ResolveStats stats;
};

/// Material volume of `box` minus the union of `removed`, estimated with `volume`.
double region_material_volume(const Box& box, const std::vector<Box>& removed,
                              const MaterialVolume& volume);

/// Snaps and shrinks the boxes when `snap` is given (checking every move against it), then
/// orders them, splitting boxes on cycles.
ResolveResult resolve_overlaps(const std::vector<PlacedBox>& boxes, const MaterialProbe& material,
                               const MaterialVolume& volume, const ResolveOptions& options = {},
                               const SnapContext* snap = nullptr);

}  // namespace hfb
