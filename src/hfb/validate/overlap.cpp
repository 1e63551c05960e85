// Pairwise overlap of blocks by exact corefinement. Blocks normally touch along shared
// faces; CGAL's corefinement gives an empty intersection for those. Where the intersection
// is not a manifold (pieces meeting along an edge) another boolean measures the same volume.
// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's self-intersection test that
// corefinement instantiates with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#pragma GCC diagnostic pop
#include <algorithm>
#include <array>
#include <cassert>
#include <optional>
#include <vector>

#include <tbb/parallel_for.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

using cgal::ExactMesh;
using ExactNumber = cgal::Epeck::FT::ET;

/// Six times the volume of an exactly computed mesh, in exact arithmetic: it does not depend on
/// how CGAL triangulated the faces, which depends on memory addresses (and so on the thread
/// count), as a sum in doubles would. Its coordinates are evaluated exactly in any case
/// (cgal::rounded).
ExactNumber six_volume(const ExactMesh& mesh) {
  ExactNumber sum = 0;
  std::vector<cgal::Epeck::Point_3> loop;
  for (auto f : mesh.faces()) {
    loop.clear();
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) loop.push_back(mesh.point(v));
    const auto& a = CGAL::exact(loop[0]);
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      const auto& b = CGAL::exact(loop[i]);
      const auto& c = CGAL::exact(loop[i + 1]);
      sum += a.x() * (b.y() * c.z() - b.z() * c.y()) + a.y() * (b.z() * c.x() - b.x() * c.z()) +
             a.z() * (b.x() * c.y() - b.y() * c.x());
    }
  }
  return sum;
}

/// An exact volume (from six_volume) rounded to the nearest double.
double volume_in_doubles(const ExactNumber& six_volume) {
  const auto bounds = CGAL::to_interval(six_volume / 6);
  return bounds.first == bounds.second ? bounds.first : 0.5 * (bounds.first + bounds.second);
}

enum class Boolean { intersection, difference, union_ };

/// A closed surface mesh with valid connectivity, as corefinement requires of its inputs
/// (checked by CGAL only in debug builds; a release build crashes instead).
bool valid_closed(const ExactMesh& mesh) {
  return CGAL::is_valid_polygon_mesh(mesh) && CGAL::is_closed(mesh);
}

/// One corefinement boolean on copies of `a` and `b`; nullopt when CGAL cannot produce a
/// manifold result. CGAL can report success with a result that is no valid polygon mesh
/// (seen clipping two blocks of a turned, faceted torus to their common box): such a result
/// is refused too, so that it never becomes the input of another boolean.
std::optional<ExactMesh> boolean(ExactMesh a, ExactMesh b, Boolean op) {
  if (!valid_closed(a) || !valid_closed(b)) return std::nullopt;
  ExactMesh result;
  bool ok = false;
  switch (op) {
    case Boolean::intersection:
      ok = PMP::corefine_and_compute_intersection(a, b, result);
      break;
    case Boolean::difference:
      ok = PMP::corefine_and_compute_difference(a, b, result);
      break;
    case Boolean::union_:
      ok = PMP::corefine_and_compute_union(a, b, result);
      break;
  }
  if (!ok || !valid_closed(result)) return std::nullopt;
  return result;
}

/// vol(A n B) from whichever boolean CGAL can produce as a manifold, exactly, then rounded.
std::optional<double> overlap_by_booleans(const ExactMesh& a, const ExactMesh& b) {
  if (const auto r = boolean(a, b, Boolean::intersection)) return volume_in_doubles(six_volume(*r));
  if (const auto r = boolean(a, b, Boolean::difference))
    return volume_in_doubles(six_volume(a) - six_volume(*r));
  if (const auto r = boolean(b, a, Boolean::difference))
    return volume_in_doubles(six_volume(b) - six_volume(*r));
  if (const auto r = boolean(a, b, Boolean::union_))
    return volume_in_doubles(six_volume(a) + six_volume(b) - six_volume(*r));
  return std::nullopt;
}

/// Makes sums of box volumes in doubles upper bounds of the exact sums: each term and each
/// addition errs by at most a relative 2^-53, far less than this over any realistic count.
constexpr double volume_bound_rounding = 1.0 + 1e-9;

/// The closed, outward surface of a box.
Mesh box_mesh(const Box& box) {
  Mesh mesh;
  for (int corner = 0; corner < 8; ++corner) {
    mesh.vertices.emplace_back((corner & 1) ? box.hi.x() : box.lo.x(),
                               (corner & 2) ? box.hi.y() : box.lo.y(),
                               (corner & 4) ? box.hi.z() : box.lo.z());
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int u = 1 << ((axis + 1) % 3);  // corner bits of the two in-plane axes, in
    const int v = 1 << ((axis + 2) % 3);  // right-handed order with the normal axis
    for (int side = 0; side < 2; ++side) {
      const int base = side ? 1 << axis : 0;
      std::array<int, 4> quad = {base, base + u, base + u + v,
                                 base + v};  // counter-clockwise seen from +axis
      if (side == 0) std::reverse(quad.begin(), quad.end());
      mesh.faces.push_back({quad[0], quad[1], quad[2]});
      mesh.faces.push_back({quad[0], quad[2], quad[3]});
    }
  }
  return mesh;
}

// What CGAL's corefinement requires of its inputs, and crashes or loops without: a closed
// 2-manifold without degenerate faces or self-intersections. Snapping coordinates together
// can break this in a block that passed its own checks.
bool corefinable(const Mesh& mesh) {
  return check_solid(mesh).usable();
}

/// `blocks` with the coordinates that agree within `tolerance` on an axis made equal, so
/// that contact faces moved off their common plane by a few ulps (rotation round trips,
/// rounding of exact booleans) are exactly coplanar again: exact corefinement of nearly
/// coplanar faces is orders of magnitude slower. `kept[b]` tells whether block b's snapped copy
/// can be measured (is corefinable); it is only worked out for the blocks `needed`.
struct SnappedBlocks {
  std::vector<Mesh> meshes;
  std::vector<char> kept;
};

SnappedBlocks snap_coordinates(const std::vector<Mesh>& blocks, double tolerance,
                               const std::vector<char>& needed) {
  SnappedBlocks snapped{blocks, std::vector<char>(blocks.size(), 0)};
  if (tolerance > 0.0) snap_close_coordinates(snapped.meshes, tolerance);
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t b) {
    if (needed[b]) snapped.kept[b] = corefinable(snapped.meshes[b]);
  });
  return snapped;
}

/// `mesh` (bounding box `own`) clipped to `box`; only the sides of `box` inside `own` cut,
/// so that the box faces do not lie on the mesh's own extreme faces (overlaying them costs
/// time for nothing). nullopt when the result is not a manifold.
std::optional<ExactMesh> clipped(const ExactMesh& mesh, const Box& own, const Box& box) {
  Box cutter = box;
  bool cuts = false;
  for (int axis = 0; axis < 3; ++axis) {
    const double margin = own.extent()[axis] + 1.0;
    if (cutter.lo[axis] <= own.lo[axis]) {
      cutter.lo[axis] = own.lo[axis] - margin;
    } else {
      cuts = true;
    }
    if (cutter.hi[axis] >= own.hi[axis]) {
      cutter.hi[axis] = own.hi[axis] + margin;
    } else {
      cuts = true;
    }
  }
  if (!cuts) return mesh;
  auto result =
      boolean(mesh, cgal::to_surface_mesh<ExactMesh>(box_mesh(cutter)), Boolean::intersection);
  // The clip becomes the input of the overlap's booleans, which crash on a self-intersecting
  // mesh; CGAL produced one clipping a block of a turned, faceted torus.
  if (result && PMP::does_self_intersect(*result)) return std::nullopt;
  return result;
}

// A block as given, or with its rounding noise welded when corefinement cannot take it as
// given (a block rotated into the milling frame can fold where its vertices lie a few ulps
// apart; the weld moves them by at most 4096 ulps, far below the overlap tolerance); nullopt
// when neither is corefinable.
std::optional<Mesh> measurable(const Mesh& given) {
  if (corefinable(given)) return given;
  return mend_rounding_noise(given);
}

// The two blocks of a pair as they are bounded and measured: both snapped when both snapped
// copies are kept, else both as given. Never one of each: snapping moves a contact face by up
// to the tolerance, and a block snapped against one as given overlaps it there (a turned,
// faceted torus: 1e-9 of its volume, where the blocks as given overlap by 1e-16).
struct PairInOneFrame {
  const Mesh& first;
  const Mesh& second;
  bool snapped;
};

PairInOneFrame in_one_frame(const SnappedBlocks& snapped, const std::vector<Mesh>& given,
                            const OverlapPair& pair) {
  if (snapped.kept[pair.first] && snapped.kept[pair.second]) {
    return {snapped.meshes[pair.first], snapped.meshes[pair.second], true};
  }
  return {given[pair.first], given[pair.second], false};
}

// The pairs of blocks whose bounding boxes share interior points: the only ones that can
// overlap.
std::vector<OverlapPair> pairs_with_overlapping_boxes(const std::vector<Mesh>& blocks) {
  std::vector<Box> boxes;
  boxes.reserve(blocks.size());
  for (const Mesh& block : blocks) boxes.push_back(bounding_box(block));
  std::vector<OverlapPair> pairs;
  for (int i = 0; i < static_cast<int>(blocks.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(blocks.size()); ++j) {
      if (boxes[i].overlaps_interior(boxes[j])) pairs.push_back({i, j, {}});
    }
  }
  return pairs;
}

// corefined_intersection_volume of two corefinable meshes.
OverlapVolume corefined_volume(const Mesh& a, const Mesh& b) {
  const Box box_a = bounding_box(a);
  const Box box_b = bounding_box(b);
  if (!box_a.overlaps_interior(box_b)) return {0.0, true};
  const Box common = box_a.intersection(box_b);
  const ExactMesh exact_a = cgal::to_surface_mesh<ExactMesh>(a);
  const ExactMesh exact_b = cgal::to_surface_mesh<ExactMesh>(b);
  // A n B lies in the common box. Clipping to it first is exact and avoids overlaying the
  // contact faces of touching blocks, which usually lie on its boundary, with each other:
  // CGAL 5.5 takes seconds for two differently triangulated copies of a large flat face.
  const auto a_in_box = clipped(exact_a, box_a, common);
  const auto b_in_box = clipped(exact_b, box_b, common);
  if (a_in_box && b_in_box) {
    if (a_in_box->is_empty() || b_in_box->is_empty()) return {0.0, true};
    if (const auto v = overlap_by_booleans(*a_in_box, *b_in_box)) return {*v, true};
  }
  if (const auto v = overlap_by_booleans(exact_a, exact_b)) return {*v, true};
  return {0.0, false};
}

// The overlap of a pair in one frame: snapped (corefinable, as kept), else as given.
OverlapVolume measured(const PairInOneFrame& pair) {
  if (pair.snapped) return corefined_volume(pair.first, pair.second);
  const auto a = measurable(pair.first);
  const auto b = measurable(pair.second);
  return a && b ? corefined_volume(*a, *b) : OverlapVolume{0.0, false};
}

// The volume of the boxes overlap_regions leaves for a pair, `max_splits` levels deep, rounded
// up: an upper bound of the pair's overlap.
double region_bound(const PairInOneFrame& pair, int max_splits) {
  double bound = 0.0;
  for (const Box& region : overlap_regions(pair.first, pair.second, max_splits))
    bound += region.volume();
  return bound * volume_bound_rounding;
}

/// How deep overlap_regions splits the pairs its first bound (2 levels) leaves too large, before
/// any is measured by corefinement. 12 levels bounded the pairs of a turned, coarse hollow sphere
/// of 1.7 mm^3 (blocks lying a few ulps into each other, that no boolean could measure) to
/// 1.5e-15 mm^3 at most, in 0.1 s a pair, and halved the validation of its 262 blocks, which
/// had spent 6 of its 8 s measuring pairs (docs/validate.md).
constexpr int deep_splits = 12;

// Whether the pairs' volumes together stay within the tolerance (with a margin, so that the
// relative figure derived from the total stays within the relative tolerance too).
bool within(const std::vector<OverlapPair>& pairs, double volume_tolerance) {
  double total = 0.0;
  for (const OverlapPair& pair : pairs) total += pair.overlap.volume;
  return total * volume_bound_rounding <= volume_tolerance / volume_bound_rounding;
}

// The bounded pairs (indices into `pairs`), largest bound first (then by index), up to where
// the bounds after them sum to at most `allowance` (model units^3).
std::vector<std::size_t> largest_bounds(const std::vector<OverlapPair>& pairs, double allowance) {
  std::vector<std::size_t> bounded;
  double left = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!pairs[k].overlap.upper_bound) continue;
    bounded.push_back(k);
    left += pairs[k].overlap.volume;
  }
  std::stable_sort(bounded.begin(), bounded.end(), [&](std::size_t a, std::size_t b) {
    return pairs[a].overlap.volume > pairs[b].overlap.volume;
  });
  std::size_t count = 0;
  while (count < bounded.size() && left * volume_bound_rounding > allowance) {
    left -= pairs[bounded[count]].overlap.volume;
    ++count;
  }
  bounded.resize(count);
  return bounded;
}

// The pairs still bounded (computed, upper bound) that are not in `measured`.
std::vector<std::size_t> bounded_left(const std::vector<OverlapPair>& pairs,
                                      const std::vector<std::size_t>& measured) {
  std::vector<char> done(pairs.size(), 0);
  for (std::size_t k : measured) done[k] = 1;
  std::vector<std::size_t> left;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!done[k] && pairs[k].overlap.computed && pairs[k].overlap.upper_bound) left.push_back(k);
  }
  return left;
}

}  // namespace

OverlapVolume intersection_volume(const Mesh& a, const Mesh& b) {
  if (interiors_disjoint_by_planes(a, b)) return {0.0, true};
  return corefined_intersection_volume(a, b);
}

OverlapVolume corefined_intersection_volume(const Mesh& a, const Mesh& b) {
  if (!bounding_box(a).overlaps_interior(bounding_box(b))) return {0.0, true};
  if (!corefinable(a) || !corefinable(b)) return {0.0, false};
  return corefined_volume(a, b);
}

OverlapReport check_overlaps(const std::vector<Mesh>& given_blocks, double snap_tolerance,
                             double volume_tolerance, const std::vector<Mesh>& written) {
  assert(written.empty() || written.size() == given_blocks.size());
  const std::vector<OverlapPair> tested = pairs_with_overlapping_boxes(given_blocks);
  // First the exact plane filter on the blocks as given: a proven pair overlaps by exactly 0.
  // Only the pairs it cannot prove are snapped (snapping can move a contact face a few ulps
  // into its neighbour), filtered again and, if need be, measured.
  std::vector<char> proven(tested.size(), 0);
  tbb::parallel_for(std::size_t{0}, tested.size(), [&](std::size_t k) {
    proven[k] =
        interiors_disjoint_by_planes(given_blocks[tested[k].first], given_blocks[tested[k].second]);
  });
  std::vector<OverlapPair> candidates;
  for (std::size_t k = 0; k < tested.size(); ++k) {
    if (!proven[k]) candidates.push_back(tested[k]);
  }
  std::vector<char> needed(given_blocks.size(), 0);
  for (const OverlapPair& pair : candidates) needed[pair.first] = needed[pair.second] = 1;
  const SnappedBlocks snapped = snap_coordinates(given_blocks, snap_tolerance, needed);
  // The snapped pairs: proven ones overlap by exactly 0, any other by at most the volume of
  // the boxes left unproven.
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
    const double bound = region_bound(in_one_frame(snapped, given_blocks, candidates[k]), 2);
    candidates[k].overlap = {bound, true, bound > 0.0};
  });
  // Bounds too large together are made tighter, on solids the regions can be found on, and
  // only then are pairs measured exactly by corefinement, the largest bounds first, until the
  // bounds left are within half the tolerance (all of them when the verdict needs it). A pair
  // that no boolean can measure in either frame keeps its deep bound (not computed).
  std::vector<char> deep(candidates.size(), 0);
  if (!within(candidates, volume_tolerance)) {
    tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
      const PairInOneFrame pair = in_one_frame(snapped, given_blocks, candidates[k]);
      if (!candidates[k].overlap.upper_bound || !corefinable(pair.first) ||
          !corefinable(pair.second))
        return;
      const double bound = region_bound(pair, deep_splits);
      candidates[k].overlap = {bound, true, bound > 0.0};
      deep[k] = 1;
    });
  }
  const auto measure = [&](const std::vector<std::size_t>& pairs) {
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t i) {
      OverlapPair& pair = candidates[pairs[i]];
      const OverlapVolume bound = pair.overlap;
      pair.overlap = measured(in_one_frame(snapped, given_blocks, pair));
      if (!pair.overlap.computed && !written.empty())
        pair.overlap = corefined_intersection_volume(written[pair.first], written[pair.second]);
      if (!pair.overlap.computed && deep[pairs[i]]) pair.overlap = {bound.volume, false, true};
    });
  };
  if (!within(candidates, volume_tolerance)) {
    const std::vector<std::size_t> largest = largest_bounds(candidates, volume_tolerance / 2);
    measure(largest);
    if (!within(candidates, volume_tolerance)) measure(bounded_left(candidates, largest));
  }

  OverlapReport report;
  report.pairs_tested = static_cast<int>(tested.size());
  for (const OverlapPair& pair : candidates) {
    report.total_volume += pair.overlap.volume;
    if (!pair.overlap.computed) ++report.pairs_not_computed;
    if (pair.overlap.upper_bound) ++report.pairs_bounded;
    if (pair.overlap.volume > 0.0 || !pair.overlap.computed) report.pairs.push_back(pair);
  }
  if (report.pairs_bounded > 0) report.total_volume *= volume_bound_rounding;
  return report;
}

}  // namespace hfb
