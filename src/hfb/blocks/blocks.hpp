// Stage 6 of the pipeline (paper 4.3, "CSG operations"): the block meshes. Block i is the
// solid inside box i minus the boxes processed before it, clipped exactly (region_clip.hpp)
// and rounded to doubles; every connected piece that carries input surface is a block.
#pragma once

#include <vector>

#include "hfb/core/progress.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/resolve/resolve.hpp"

namespace hfb {

struct Block {
  Mesh mesh;  ///< closed, outward, in the frame of the solid given
  Direction direction = Direction::pos_z;
  double base = 0.0;  ///< coordinate of the base plane along the direction's axis, model units
  Box box;          ///< the region's box it was cut from; merged blocks: the box around both boxes
  int order = -1;   ///< position of its box in the processing order
  int source = -1;  ///< index of the chosen box it comes from (ResolvedBox::source)
  /// Processing positions of the blocks merged into this one (merge.hpp), sorted; empty for
  /// a block cut from one region. The block is then no longer its box minus earlier boxes.
  std::vector<int> merged_orders;
  double volume = 0.0;  ///< model units cubed
  /// Boxes with disjoint interiors in which the solid is exactly this block (its region's
  /// box partition, or for one of several pieces the cells it holds alone); empty when not
  /// known. Merging unites two such blocks by one clip of the solid, not a mesh boolean.
  std::vector<Box> cells;
};

/// A piece whose mean thickness (twice its volume over its area) is under this fraction of the
/// solid's bounding-box diagonal is a film, not a block (1e-9: a nanometre on a metre-sized
/// part). Such films arise in models turned in floating point, whose flat faces lie a few ulps
/// off the box walls; rounded to doubles they are often not even manifold.
constexpr double film_thickness = 1e-9;

struct BlocksStats {
  int empty_regions = 0;      ///< regions with no material
  int inner_pieces = 0;       ///< pieces that carry no input surface (not blocks, Fig. 2)
  double inner_volume = 0.0;  ///< their volume, model units cubed
  /// Pieces thinner than `film_thickness` (films that rounding leaves where a box wall grazes
  /// faces lying nearly in it: nothing to mill, their surface lies on a neighbour's), dropped.
  int films = 0;
  int partitioned_regions = 0;  ///< regions cut into boxes because they were no valid block
  /// Pinched blocks cut again from their box with a face moved off the pinch
  /// (free_pinched_blocks).
  int unpinched_cells = 0;
  int merged = 0;  ///< blocks fewer after merging (merge.hpp)
};

struct BlocksResult {
  std::vector<Block> blocks;  ///< in processing order, then by piece
  /// Blocks cut from each region (index: processing order), before any merging.
  std::vector<int> region_blocks;
  BlocksStats stats;
};

class RegionClipper;  // blocks/region_clip.hpp

/// Cuts the blocks; regions are processed in parallel, the result is deterministic.
/// `counter`, when given, counts the regions done.
BlocksResult build_blocks(const Mesh& solid, const std::vector<ResolvedBox>& order,
                          WorkCounter* counter = nullptr);

/// The same with `clipper`, a RegionClipper of `solid` with the default snap tolerance, made
/// once for several orders of the same solid.
BlocksResult build_blocks(const Mesh& solid, const RegionClipper& clipper,
                          const std::vector<ResolvedBox>& order, WorkCounter* counter = nullptr);

/// Cuts again every block that is no closed 2-manifold and was cut from one box (Block::cells
/// holds one box: a box of a partitioned region, not merged), with the first of the box's faces
/// (x, y, z; low, then high) whose move inwards by contact_clearance (grow/contacts.hpp) leaves
/// a proper mesh moved: the solid touched itself in that face (the bottom edge of a groove or
/// the tip of a cavity in a plane growth could not keep the boxes off), and the layer left
/// between the block and its neighbour is far thinner than the validator's coverage tolerance.
/// Run after merging, which may unite such a block with a neighbour across the pinch instead.
/// `clipper` is a RegionClipper of `solid`, which the blocks were cut from. Returns how many
/// blocks were cut again; the stats count them (unpinched_cells) and their pieces.
int free_pinched_blocks(const Mesh& solid, const RegionClipper& clipper, BlocksResult& blocks);

}  // namespace hfb
