// Repairs for raw scans that change the solid a little, so they are asked for
// (LoadOptions::repair_scan), never done on their own: a surface that folds through itself
// where the reconstruction went wrong, specks, tiny closed shells of noise left inside or
// beside the model (the Stanford dragon has 206 intersecting pairs of faces within its one part,
// and specks inside it), and non-manifold spots that decimation leaves (edges with four faces,
// pinched vertices: 34 edges in the dragon decimated to 11,000 faces).
#pragma once

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// What remove_specks did.
struct SpeckRemoval {
  int specks_removed = 0;  ///< components removed
  int faces_removed = 0;   ///< their faces
};

/// Removes every component (faces joined across edges) whose enclosed volume, in absolute
/// value, is below `fraction` of the largest component's (a fraction in [0, 1)), with the
/// vertices only they use. Faces with a repeated index belong to no component and stay.
SpeckRemoval remove_specks(Mesh& mesh, double fraction);

/// What cut_out_non_manifold did.
struct NonManifoldCut {
  int edges = 0;            ///< non-manifold and misoriented edges at the start
  int vertices = 0;         ///< non-manifold vertices at the start (ends of those edges aside)
  int faces_removed = 0;    ///< faces cut out around them, and those of the pockets
  int pockets_removed = 0;  ///< closed pockets the cut freed, removed
  int holes_filled = 0;     ///< holes the cut left, closed again
  int faces_added = 0;      ///< triangles that close them
  bool complete = false;    ///< no non-manifold edge or vertex is left
};

/// Cuts the faces around every non-manifold or misoriented edge and every non-manifold vertex
/// out of `mesh` (faces without a repeated index), again around the pinches the cut itself
/// leaves, for up to `rounds` rounds (>= 1), then closes the holes the cut made by faired
/// patches (fill_holes, HolePatch::faired); holes the mesh had before stay open unless a cut
/// reaches them. Components the cut reached that enclose under 0.1 % of the largest one's
/// volume are removed: pockets of folded surface that the cut frees. Vertices left unused are
/// removed. Nothing else is checked: a patch may cross
/// the surface (remove_self_intersections), and the mesh may still not be closed.
NonManifoldCut cut_out_non_manifold(Mesh& mesh, int rounds = 4);

/// Removes the self-intersections of `mesh` (a 2-manifold without degenerate faces) by CGAL's
/// local repair (Polygon_mesh_processing::experimental::remove_self_intersections): the faces
/// around intersecting pairs are removed and the holes refilled and smoothed, the genus being
/// free to change. Returns true when CGAL reports success; `mesh` is left unchanged otherwise.
/// Nothing else is checked: callers check the result.
bool remove_self_intersections(Mesh& mesh);

}  // namespace hfb
