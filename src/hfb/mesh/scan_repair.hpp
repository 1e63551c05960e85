// Repairs for raw scans that change the solid a little, so they are asked for
// (LoadOptions::repair_scan), never done on their own: a surface that folds through itself
// where the reconstruction went wrong, and specks, tiny closed shells of noise left inside or
// beside the model (the Stanford dragon has 206 intersecting pairs of faces within its one part,
// and specks inside it).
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

/// Removes the self-intersections of `mesh` (a 2-manifold without degenerate faces) by CGAL's
/// local repair (Polygon_mesh_processing::experimental::remove_self_intersections): the faces
/// around intersecting pairs are removed and the holes refilled and smoothed, the genus being
/// free to change. Returns true when CGAL reports success; `mesh` is left unchanged otherwise.
/// Nothing else is checked: callers check the result.
bool remove_self_intersections(Mesh& mesh);

}  // namespace hfb
