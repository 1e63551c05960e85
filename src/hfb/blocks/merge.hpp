// Beyond the paper: blocks that touch and whose union is again a strict height-field block
// (every face facing against one milling direction lies in the union's lowest plane along it)
// are replaced by that union. The resolution can only cut boxes apart; this step glues back
// the pieces that never needed to be apart, and absorbs slivers into one or two neighbours.
#pragma once

#include <limits>
#include <vector>

#include "hfb/blocks/blocks.hpp"
#include "hfb/grow/size_limits.hpp"

namespace hfb {

struct MergeRules {
  /// A merged block's bounding box must satisfy the chamber (SizeLimits::admits) for its
  /// direction; the domain is not used (a union of blocks lies inside the solid).
  SizeLimits limits;
  /// Faces overhanging by at most this angle do not face against the direction (as for the
  /// growth, `faces_against`). Degrees, [0, 89], default 0: strict height fields.
  double overhang_degrees = 0.0;
  /// A block with less volume than this that no neighbour takes whole may be cut in two by a
  /// plane along its direction, where the extent of a block it touches ends, when each part
  /// merges into a neighbour. Model units cubed, >= 0; default 0: never.
  double split_below = 0.0;
  /// Budget of the splitting: the faces of the blocks clipped, summed over every plane tried;
  /// a block whose planes would exceed it is not split. Faces, default unlimited.
  std::size_t max_split_work = std::numeric_limits<std::size_t>::max();
};

struct MergeStats {
  int merged = 0;    ///< pairs merged
  int split = 0;     ///< small blocks cut in two parts that two merges took
  int unions = 0;    ///< exact unions computed for pairs that passed the quick tests
  int rejected = 0;  ///< of those, unions that were no valid block once rounded
  int clipped = 0;   ///< of the valid ones, unions clipped from the solid (Block::cells)
  /// Blocks fewer than before.
  [[nodiscard]] int removed() const { return merged + split; }
};

/// Merges pairs of `blocks`, smallest first, until no pair's union is a valid block, then
/// splits one small block into neighbours (`split_below`) and starts again. A pair
/// is merged when the exact union (CGAL corefinement, rounded to doubles; vertices a few ulps
/// apart welded when rounding folded it) is one closed,
/// outward, self-intersection-free 2-manifold without degenerate faces, its volume is the sum
/// of the two, every face facing against some direction d lies in its lowest plane along d,
/// and its bounding box fits the chamber for d. The merged block takes d, the position of the
/// earlier block (`order`, `source`) and records the other's positions in `merged_orders`.
/// Unions are computed in parallel; the result does not depend on the thread count.
/// `solid`, when given, is the solid build_blocks cut the blocks from: a pair whose cells are
/// known (Block::cells) is then united by clipping it, exactly and without the cost of a
/// boolean on their glued faces, falling back to corefinement when that clip is not sound.
MergeStats merge_blocks(std::vector<Block>& blocks, const MergeRules& rules,
                        const Mesh* solid = nullptr);

}  // namespace hfb
