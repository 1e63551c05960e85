// Closed meshes of unions of axis-aligned boxes, for tests that need exact solids and exact
// pieces of them (the validator's hand-built decompositions).
#pragma once

#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb::test {

/// The outward triangulated boundary of the union of `boxes`, on the rectilinear grid of all
/// their coordinates (so no T-junctions). Closed and manifold as long as no two parts of
/// the union touch only along an edge or at a vertex.
Mesh union_of_boxes(const std::vector<Box>& boxes);

/// Shorthand for a box from its corners.
inline Box box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Vec3(x0, y0, z0), Vec3(x1, y1, z1)};
}

/// `mesh` with every vertex mapped by p -> rotation * p.
Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& rotation);

/// The faces of `parts` in one mesh (vertices not merged).
Mesh concatenated(const std::vector<Mesh>& parts);

}  // namespace hfb::test
