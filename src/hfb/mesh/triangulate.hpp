// Polygons to triangles: the indexed triangle mesh every other stage works on.
#pragma once

#include "hfb/mesh/io.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Triangulates every polygon with more than three vertices: a constrained Delaunay
/// triangulation (CGAL, exact predicates) of its projection onto the coordinate plane it is
/// most parallel to, so non-convex polygons come out right. Vertices are kept as they are,
/// in order. Repeated consecutive corners are dropped first; a polygon with fewer than three
/// distinct corners becomes one degenerate triangle (for the repair to remove or the check to
/// report). Counts the polygons split into `polygons_triangulated` when given.
/// Throws InputError (without a file name) when a polygon cannot be triangulated because its
/// projected outline touches or crosses itself.
Mesh triangulate_polygons(const PolygonSoup& soup, int* polygons_triangulated = nullptr);

}  // namespace hfb
