// The solid inside a region, computed exactly without artificial vertices: the solid's
// triangles are split by the region's grid planes into convex pieces, the pieces in the
// region's cells are kept, and the region's boundary faces are capped where they lie inside
// the solid. Every output vertex is a solid vertex, a solid edge meeting a grid plane, a solid
// triangle meeting a grid line, or a grid corner inside the solid, so rounding to doubles moves
// no vertex onto another one merely because of how the result was triangulated (see
// docs/blocks.md). Internal to the blocks stage; includes CGAL, so include it only from .cpp
// files.
#pragma once

#include <memory>
#include <vector>

#include "hfb/blocks/region.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// What keeps a clipped solid from being a closed 2-manifold with distinct double vertices.
/// All counts are zero for a usable result.
struct ClipDefects {
  int boundary_edges = 0;           ///< edges with one face (never expected from a valid solid)
  int non_manifold_edges = 0;       ///< edges with more than two faces, or two running the same way
  int non_manifold_vertices = 0;    ///< vertices whose faces form several fans
  int failed_caps = 0;              ///< planes whose cap could not be triangulated
  int degenerate_faces = 0;         ///< faces whose rounded corners are collinear
  int self_intersecting_pairs = 0;  ///< pairs of faces rounding made cross (counted last)

  /// The cut itself succeeded: no cap failed (which only a self-touching solid causes).
  [[nodiscard]] bool cut_ok() const { return failed_caps == 0; }
  /// The rounded mesh is closed, manifold, without zero-area faces or self-intersections.
  [[nodiscard]] bool ok() const {
    return cut_ok() && boundary_edges == 0 && non_manifold_edges == 0 &&
           non_manifold_vertices == 0 && degenerate_faces == 0 && self_intersecting_pairs == 0;
  }
};

/// The solid inside a region: an exact closed mesh rounded to doubles, with the exact
/// coordinates of its vertices. Where rounding put several exact vertices on one point they
/// are one vertex (the first one's exact coordinates are kept) and the faces between them are
/// dropped; faces that rounding made collinear are repaired by edge flips. When that still
/// leaves a defect (rounding folded the surface where it grazes a grid line), vertices closer
/// than the snap tolerance are welded too, if that removes every defect.
struct ClippedSolid {
  std::vector<cgal::Epeck::Point_3> exact_vertices;
  Mesh mesh;  ///< the rounded mesh; faces outward
  /// Per face: it lies on the solid's surface (1) or on the region's boundary inside the
  /// solid (0, a cap).
  std::vector<char> on_solid;
  ClipDefects defects;      ///< of the rounded mesh, after the repairs
  int welded_vertices = 0;  ///< exact vertices merged into another one by rounding or welding
  /// Faces left with two equal corners by the welding, and zero-area faces that cancel each
  /// other (a face and its reverse) after the flips.
  int dropped_faces = 0;
  int flipped_edges = 0;  ///< flips that repaired faces made collinear by rounding
};

/// The solid as the clipper needs it (defined in region_clip.cpp).
struct PreparedSolid;

/// Clips one closed, outward, self-intersection-free solid by any number of regions. The
/// constructor prepares the solid once (face boxes, an exact point-location tree); clip() is
/// const and may run concurrently; its result depends only on the solid and the region.
class RegionClipper {
 public:
  /// `snap_tolerance`: solid vertex coordinates this close to a grid plane of the region are
  /// moved onto it before clipping, so that the result has no slivers a few ulps wide.
  /// Fraction of the solid's bounding-box diagonal, [0, 1e-9], default 1e-12.
  explicit RegionClipper(const Mesh& solid, double snap_tolerance = 1e-12);
  ~RegionClipper();
  RegionClipper(const RegionClipper&) = delete;
  RegionClipper& operator=(const RegionClipper&) = delete;

  [[nodiscard]] ClippedSolid clip(const Region& region) const;

 private:
  std::unique_ptr<PreparedSolid> prepared_;
};

}  // namespace hfb
