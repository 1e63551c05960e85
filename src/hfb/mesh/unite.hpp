// Closed parts that pass through each other, united. Many models are built from overlapping
// shells (a figure whose arms are separate closed meshes pushed into its body, a part exported
// as several bodies): they bound the union of their parts, which no later stage can read from
// surfaces that cross. An exact boolean union (CGAL corefinement) gives that solid one boundary.
#pragma once

#include <optional>
#include <vector>

#include "hfb/mesh/check.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// The mesh bounds the union of its parts: it passes every check but the intersection test,
/// every intersecting pair of faces lies in two different components, and every component
/// that meets another is outward (a cavity's wall that crosses a part leaves the solid
/// undefined). The precondition of unite_intersecting_parts, on check_solid's result.
bool parts_can_be_united(const SolidCheck& check);

/// The union of `parts` (at least one), computed exactly (CGAL corefinement on exact numbers)
/// and rounded to double once, at the end; nullopt when CGAL cannot make it a 2-manifold (parts
/// touching along an edge or at a point) or fails a precondition. Each part must be a closed,
/// outward 2-manifold that does not cross itself: corefinement can loop forever on a pinched
/// vertex.
std::optional<Mesh> exact_union(const std::vector<const Mesh*>& parts);

struct UnitedParts {
  Mesh mesh;             ///< a usable solid
  SolidCheck check;      ///< check_solid(mesh)
  int parts_united = 0;  ///< components that were taken into a union with others
  int unions = 0;        ///< groups of components that intersect, each now one boundary
};

/// `mesh` with each group of components that intersect each other replaced by their union,
/// computed exactly (CGAL corefinement on exact numbers), rounded to double and mended where
/// the rounding leaves near-coincident vertices (mend_rounding_noise); the other components are
/// kept as they are. Requires parts_can_be_united(check), check = check_solid(mesh). nullopt
/// when a union is not a 2-manifold, its volume is not between the largest part's and the
/// parts' sum, or the result is not a usable solid.
std::optional<UnitedParts> unite_intersecting_parts(const Mesh& mesh, const SolidCheck& check);

}  // namespace hfb
