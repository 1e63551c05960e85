// The order in which to glue the milled blocks together, and whether each block can slide into
// place (docs/fabrication.md, "Assembly").
//
// A block milled along d has its flat base on the side of -d and its carved surface facing +d.
// It is put in place the way a milling cutter reaches it when it can: it slides in along -d,
// base first, onto the blocks already placed, and its sides slide past their neighbours; when
// placed blocks are in that way and not in the other, it slides in along +d, surface first
// (a lid onto the box it closes). Processing took each box whole before the boxes after it (a
// later block is what remains around the earlier ones), so the default order is the inverse
// of the processing order: the later, surrounding blocks first, the ones carved out of them
// after.
//
// The sweep test: block A sliding in along -d collides with a placed block P when P has
// material above A (along d) over some patch of A's footprint, i.e. some face of P lies higher
// than some upward-facing face of A over a common patch of their projections along d. Patches
// narrower than the tolerance and height differences within it count as contact, not overlap.
// Sliding along +d is the same test along -d, where A's only upward-facing face is its base.
#pragma once

#include <vector>

#include "hfb/blocks/blocks.hpp"

namespace hfb {

/// Whether `moving`, slid in along -direction from infinitely far, would pass through `placed`
/// (both in the milling frame). Exact when every line along the axis meets `moving` in one
/// segment: a height field along `direction` or along its opposite, as every block is.
/// `tolerance` is in model units (> 0).
bool blocks_insertion(const Mesh& moving, Direction direction, const Mesh& placed,
                      double tolerance);

struct AssemblyStep {
  int block = -1;  ///< index into the blocks
  /// The way it slides into place (milling frame): opposite to its milling direction (base
  /// first) unless fewer blocks are in the way along the milling direction (surface first).
  Direction insertion = Direction::neg_z;
  std::vector<int> blocked_by;  ///< blocks placed before it that it cannot slide past
};

struct AssemblyPlan {
  double tolerance = 0.0;  ///< model units
  /// The inverse of the processing order (Block::order descending, then block index), checked.
  std::vector<AssemblyStep> inverse_processing;
  /// The recommended order: the inverse processing order when nothing blocks it; otherwise a
  /// topological order of "A must come before P" (A cannot slide past P), taking blocks as
  /// early as the inverse processing order allows; blocks on a cycle of that graph (locked
  /// between each other) follow in the inverse processing order and keep their blockers.
  std::vector<AssemblyStep> order;
  [[nodiscard]] bool collision_free() const;
};

/// `tolerance` in model units (> 0); blocks in the milling frame.
AssemblyPlan plan_assembly(const std::vector<Block>& blocks, double tolerance);

}  // namespace hfb
