// Holes: loops of edges that only one face uses, as scans and exported surfaces often have
// (an open base, a missing patch). Closing one changes the solid, so it is asked for
// (LoadOptions::fill_holes), never done on its own.
#pragma once

#include <functional>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// The holes of `mesh`, each as its boundary vertices in the order in which the faces that
/// close it must run along them (against the faces around it). Only holes whose boundary is a
/// simple loop are listed: a boundary that passes a vertex twice (two holes touching at a
/// corner, or a hole pinched there) is left out, as is any edge whose faces disagree.
std::vector<std::vector<int>> simple_holes(const Mesh& mesh);

/// What fill_holes did.
struct HoleFilling {
  int holes_filled = 0;  ///< holes closed
  int faces_added = 0;   ///< triangles that close them
  int holes_left = 0;    ///< simple holes no triangulation found closes (collinear corners, say)
};

/// How fill_holes closes a hole.
enum class HolePatch {
  /// Triangles on the boundary's vertices only: flat for a planar boundary, spanning a curved
  /// one like a drum. For holes in a model (an open base, a missing patch).
  spanning,
  /// The same triangles refined to the size of the faces around them, then faired (CGAL
  /// triangulate_refine_and_fair_hole: the new vertices minimise a bi-Laplacian energy, so the
  /// patch continues the surface's curvature across the hole). For holes cut out of a curved
  /// surface; when fairing fails the refined patch is kept as it is.
  faired,
};

/// Closes every hole simple_holes lists that `select` accepts (all when it is empty; it is
/// given the hole's boundary vertices) by a triangulation of its boundary that adds no edge the
/// mesh has already and minimises the largest dihedral angle, then the area (Liepa; CGAL
/// triangulate_hole: the 3D Delaunay triangulation of the boundary is searched first, then, for
/// holes of up to 1000 edges, every triangulation), oriented as the faces around it, and shaped
/// as `patch` says (new vertices are appended). Nothing is checked: a patch may cross the
/// surface, which check_solid then reports as a self-intersection. Holes whose boundary passes
/// a vertex twice stay open, as do all holes of a mesh the halfedge structure cannot hold
/// (non-manifold).
HoleFilling fill_holes(Mesh& mesh, HolePatch patch = HolePatch::spanning,
                       const std::function<bool(const std::vector<int>&)>& select = {});

}  // namespace hfb
