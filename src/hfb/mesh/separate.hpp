// Closed parts that touch along shared edges or at shared vertices, taken apart. Models built of
// parts laid against each other (voxels, an assembly of bodies exported together) share the
// corners where they touch: once coincident vertices are merged, four faces meet at an edge,
// and no closed 2-manifold remains. Pairing the faces around each such edge by the solid
// between them gives each part its own copy of the vertices; the parts then touch face to face,
// and unite.hpp unites them.
#pragma once

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct SeparatedParts {
  Mesh mesh;                ///< the same faces, in the same order, over vertices copied per part
  int edges_separated = 0;  ///< edges with more than two faces whose faces were paired
  int vertices_copied = 0;  ///< vertices given a copy for each further part that uses them
};

/// Around each edge with more than two faces, pairs every face that runs along it with the face
/// next to it on the side of the solid it bounds (sorted by angle around the edge; faces in one
/// half-plane, as where parts touch face to face, tied by exact predicates), so that the pairs
/// split the solid's wedges apart; then gives each group of faces joined across edges its own
/// vertices. An edge whose faces do not pair up (not alternating in direction, or ambiguous) is
/// left as it is, for check_solid to report. Faces must not repeat a vertex (repair_solid
/// removes those). The result is what the input bounds only when its parts, now apart, are
/// united again (unite_intersecting_parts).
SeparatedParts separate_touching_parts(const Mesh& mesh);

}  // namespace hfb
