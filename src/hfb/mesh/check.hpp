// The precondition of every later stage, as a predicate that can be called on its own: is a
// triangle mesh the boundary of a proper solid? Reports every defect with counts; fixes
// nothing (see repair.hpp).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {

/// One edge-connected part of a mesh.
struct ComponentCheck {
  int faces = 0;
  int vertices = 0;
  int edges = 0;
  /// Every edge has exactly two faces running along it in opposite directions, and the faces
  /// around every vertex form a single fan.
  bool closed_manifold = false;
  double signed_volume = 0.0;  ///< model units^3; positive when the faces point outward
  Box box;                     ///< bounding box, model units

  /// Genus of a closed 2-manifold component, from V - E + F = 2 - 2 genus; nullopt otherwise.
  [[nodiscard]] std::optional<int> genus() const;
  /// How many other components it lies inside (0 when nesting was not tested): at an odd
  /// depth it is the wall of a cavity, whose faces point into the cavity.
  int depth = 0;

  /// A closed component whose faces point inside.
  [[nodiscard]] bool inward() const { return closed_manifold && signed_volume < 0.0; }
  /// Inside an odd number of components: the wall of a cavity.
  [[nodiscard]] bool cavity_wall() const { return depth % 2 == 1; }
  /// A closed component oriented against its depth: inward at an even depth (an outer
  /// surface, or a part inside a cavity), outward at an odd one (a cavity's wall).
  [[nodiscard]] bool misoriented() const { return closed_manifold && inward() != cavity_wall(); }
};

/// The edges and vertices that keep the faces of a mesh from forming a closed, consistently
/// oriented 2-manifold. Faces with a repeated vertex take no part.
struct ManifoldDefects {
  int boundary_edges = 0;         ///< edges with a single face: holes
  int non_manifold_edges = 0;     ///< edges with more than two faces
  int misoriented_edges = 0;      ///< edges whose two faces run the same way along them
  int non_manifold_vertices = 0;  ///< vertices whose faces form several fans

  [[nodiscard]] bool none() const {
    return boundary_edges == 0 && non_manifold_edges == 0 && misoriented_edges == 0 &&
           non_manifold_vertices == 0;
  }
};

/// Everything that can keep a triangle mesh from bounding a solid.
struct SolidCheck : ManifoldDefects {
  int faces = 0;
  int vertices = 0;          ///< vertices used by faces
  int degenerate_faces = 0;  ///< faces with a repeated vertex or zero area (exact test)
  /// Where the first manifold defect lies (model units): the midpoint of the first boundary,
  /// non-manifold or misoriented edge, else the first non-manifold vertex; none without one.
  std::optional<Vec3> first_defect_at;
  /// Ordered by their first face; faces with a repeated vertex belong to none.
  std::vector<ComponentCheck> components;
  /// Intersections and nesting are tested on closed 2-manifolds only (they are meaningless
  /// otherwise); nesting only when nothing intersects. False also when CGAL's halfedge mesh
  /// refuses a face, which makes the mesh unusable rather than unchecked.
  bool intersections_tested = false;
  /// Pairs of faces that meet other than in a shared edge or vertex (exact predicates).
  int intersecting_face_pairs = 0;
  /// Of those pairs, the ones whose two faces belong to one component: a part that passes
  /// through itself, which no union of parts mends.
  int intersecting_face_pairs_within_components = 0;
  /// Component pairs (i < j, 0-based) that have intersecting faces.
  std::vector<std::pair<int, int>> intersecting_components;
  /// (inner, outer) component pairs: inner lies inside outer (a cavity's wall, or a part
  /// inside a cavity). Allowed when every component is oriented as its depth says.
  std::vector<std::pair<int, int>> nested_components;

  /// No boundary, non-manifold or misoriented edge and no non-manifold vertex.
  [[nodiscard]] bool closed_manifold() const { return none(); }
  [[nodiscard]] int misoriented_components() const;
  /// The mesh bounds a solid every later stage can work on.
  [[nodiscard]] bool usable() const;
};

/// Checks topology (edges, vertices, components, genus), orientation (outward, cavities'
/// walls into the cavity), degenerate faces, self-intersections (CGAL, exact predicates) and
/// nesting. Faces must index existing vertices and coordinates must be finite
/// (read_polygon_soup guarantees both).
SolidCheck check_solid(const Mesh& mesh);

/// For each component of `mesh` (numbered as `components`), how many others it lies inside,
/// tested with one vertex: exact enough for closed components that do not intersect, which
/// are nested or apart. Components not `closed` are neither tested nor counted. `nested`, when
/// given, receives the (inner, outer) pairs, sorted.
std::vector<int> nesting_depths(const Mesh& mesh, const topology::Components& components,
                                const std::vector<bool>& closed,
                                std::vector<std::pair<int, int>>* nested = nullptr);

/// Counts them, on the indices alone (no coordinate is read): the same counts as check_solid
/// gives, for the meshes that the blocks stage and the validator measure rather than refuse.
ManifoldDefects count_manifold_defects(const Mesh& mesh);

/// The faces form a closed, consistently oriented 2-manifold: every edge has two faces running
/// opposite ways along it and every vertex's faces form one fan (topology only, no
/// intersection test; SolidCheck::closed_manifold without the rest of check_solid). CGAL's
/// corefinement requires it of its inputs: on a pinched vertex it can loop forever.
bool is_closed_manifold(const Mesh& mesh);

/// Pairs of faces (indices, first < second, sorted) that intersect other than in a shared
/// edge or vertex (CGAL, exact predicates); faces with a repeated index are skipped. nullopt
/// when the faces do not form an oriented 2-manifold surface that could be tested.
std::optional<std::vector<std::pair<int, int>>> intersecting_faces(const Mesh& mesh);

/// `mesh` with the defects rounding makes mended, as when a mesh is rotated: near-coincident
/// vertices land on one point or swap sides, and a face whose corner lay a few ulps from its
/// longest edge folds over. Within the smallest of 1, 4, 16, 64, 256 and 4096 rounding units
/// of its largest coordinate that makes it a usable solid (check_solid), vertices that close are
/// welded (weld_close_vertices, the faces between them removed) and, unless the mesh is usable
/// as it is, faces that thin are flipped away (flip_thin_faces). nullopt when nothing is that
/// close, or nothing needs a flip, or no tolerance makes it usable (larger ones could join the
/// two sides of a thin part).
std::optional<Mesh> mend_rounding_noise(const Mesh& mesh);

/// What makes the mesh unusable, with counts and what to do about it ("not a closed
/// 2-manifold: 12 boundary edges; close the holes or remesh"); empty when usable().
std::string describe_problems(const SolidCheck& check);

}  // namespace hfb
