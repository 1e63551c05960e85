// Pairwise overlap of blocks by exact corefinement. Blocks normally touch along shared
// faces; CGAL's corefinement gives an empty intersection for those. Where the intersection
// is not a manifold (pieces meeting along an edge) another boolean measures the same volume.
// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's self-intersection test that
// corefinement instantiates with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#pragma GCC diagnostic pop
#include <algorithm>

#include <tbb/parallel_for.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

/// Volume of an exactly computed mesh, evaluated on its coordinates rounded to doubles
/// (relative error about 1e-15 of the pieces' size; summing lazy exact numbers instead would
/// build an expression as deep as the mesh is large).
double volume_of(const cgal::ExactMesh& mesh) {
  return mesh.is_empty() ? 0.0 : signed_volume(cgal::from_surface_mesh(mesh));
}

enum class Boolean { intersection, difference, union_ };

/// Runs one corefinement boolean on fresh exact copies; nullopt when CGAL cannot produce a
/// manifold result.
std::optional<double> boolean_volume(const Mesh& a, const Mesh& b, Boolean op) {
  auto exact_a = cgal::to_surface_mesh<cgal::ExactMesh>(a);
  auto exact_b = cgal::to_surface_mesh<cgal::ExactMesh>(b);
  cgal::ExactMesh result;
  bool ok = false;
  switch (op) {
    case Boolean::intersection:
      ok = PMP::corefine_and_compute_intersection(exact_a, exact_b, result);
      break;
    case Boolean::difference:
      ok = PMP::corefine_and_compute_difference(exact_a, exact_b, result);
      break;
    case Boolean::union_:
      ok = PMP::corefine_and_compute_union(exact_a, exact_b, result);
      break;
  }
  if (!ok) return std::nullopt;
  return volume_of(result);
}

}  // namespace

OverlapVolume intersection_volume(const Mesh& a, const Mesh& b) {
  if (const auto v = boolean_volume(a, b, Boolean::intersection)) return {std::max(0.0, *v), true};
  // Rounding of the differences below may leave a few ulps of negative volume.
  if (const auto v = boolean_volume(a, b, Boolean::difference)) {
    return {std::max(0.0, signed_volume(a) - *v), true};
  }
  if (const auto v = boolean_volume(b, a, Boolean::difference)) {
    return {std::max(0.0, signed_volume(b) - *v), true};
  }
  if (const auto v = boolean_volume(a, b, Boolean::union_)) {
    return {std::max(0.0, signed_volume(a) + signed_volume(b) - *v), true};
  }
  return {0.0, false};
}

OverlapReport check_overlaps(const std::vector<Mesh>& blocks) {
  std::vector<Box> boxes;
  boxes.reserve(blocks.size());
  for (const Mesh& block : blocks) boxes.push_back(bounding_box(block));
  std::vector<OverlapPair> candidates;
  for (int i = 0; i < static_cast<int>(blocks.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(blocks.size()); ++j) {
      if (boxes[i].overlaps_interior(boxes[j])) candidates.push_back({i, j, {}});
    }
  }
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
    candidates[k].overlap =
        intersection_volume(blocks[candidates[k].first], blocks[candidates[k].second]);
  });

  OverlapReport report;
  report.pairs_tested = static_cast<int>(candidates.size());
  for (const OverlapPair& pair : candidates) {
    report.total_volume += pair.overlap.volume;
    if (!pair.overlap.computed) ++report.pairs_not_computed;
    if (pair.overlap.volume > 0.0 || !pair.overlap.computed) report.pairs.push_back(pair);
  }
  return report;
}

}  // namespace hfb
