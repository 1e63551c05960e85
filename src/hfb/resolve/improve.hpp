// Improving the blocks of a processing order (paper 4.4), keeping it valid (no box conflicts
// with a box before it):
// - modified processing order: a box whose block would be tiny or have a narrow feature is
//   moved ahead of the boxes it overlaps, and the move is rolled back unless it makes fewer
//   poor blocks or fewer blocks;
// - post-processing: two boxes with the same direction whose blocks touch are replaced by
//   their bounding box (the higher block's base lowered to the lower's), when the block of that
//   box is still a valid height field and the order stays valid, and the blocks get fewer.
#pragma once

#include <vector>

#include "hfb/resolve/conflict.hpp"
#include "hfb/resolve/measure.hpp"
#include "hfb/resolve/snap.hpp"

namespace hfb {

/// A box in processing order: block i is the solid inside box i minus boxes 0..i-1.
struct ResolvedBox {
  Box box;
  Direction direction = Direction::pos_z;
  /// Index of the input box it is (a piece of); for a merged box, that of its earlier part.
  int source = -1;
};

struct ImproveContext {
  ConflictCache& conflicts;  ///< of the solid's material; shared with the conflict graph
  const MaterialVolume& volume;
  QualityThresholds thresholds;
  /// Obstacles and size limits a merged box must respect; nullptr: no merges.
  const SnapContext* checks = nullptr;
};

struct ImproveSteps {
  bool reorder = true;  ///< move poor blocks ahead of the boxes they overlap
  bool merge = true;    ///< merge same-direction boxes (only with `ImproveContext::checks`)
};

struct ImproveStats {
  int reordered = 0;    ///< poor blocks moved ahead
  int merged = 0;       ///< pairs of boxes merged
  int poor_blocks = 0;  ///< blocks estimated tiny or narrow in the final order
};

/// Paper 4.4 after the order is found: poor blocks moved ahead, then merges of same-direction
/// boxes, best first, then poor blocks ahead again (a merge changes its neighbours' blocks).
/// A merged box may hold obstacles of its direction only inside earlier boxes (they are cut
/// away with them), which later moves respect. Coverage only grows. Assumes and keeps a valid
/// order.
ImproveStats improve_order(std::vector<ResolvedBox>& order, const ImproveContext& context,
                           const ImproveSteps& steps);

}  // namespace hfb
