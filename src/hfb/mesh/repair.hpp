// Repairs of harmless defects: each changes the representation, never the solid, and says
// how much it did. Whatever they cannot fix is left for check_solid to report.
#pragma once

#include <functional>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// What repair_solid may change.
enum class RepairMode {
  /// Also remove degenerate faces and flip inward components.
  fix_harmless,
  /// Only merge exactly coincident vertices and drop unused ones (STL files store every
  /// triangle's corners separately); everything else is left for check_solid to report. The
  /// validator reads blocks this way so that defective blocks are caught, not mended.
  strict,
};

/// How much each repair did.
struct RepairReport {
  int polygons_triangulated = 0;          ///< polygons with over three corners split (load_solid)
  int unreferenced_vertices_removed = 0;  ///< vertices no face uses
  int duplicate_vertices_merged = 0;      ///< vertices equal to an earlier one, merged into it
  int degenerate_faces_removed = 0;       ///< repeated-vertex or zero-area faces removed
  int opposite_faces_removed =
      0;                       ///< faces removed with their reverse (walls between touching parts)
  int components_flipped = 0;  ///< closed components turned from inward to outward
  int parts_united = 0;        ///< touching or intersecting components replaced by their union
  int holes_filled = 0;        ///< holes closed (LoadOptions::fill_holes; changes the solid)
  int hole_faces_added = 0;    ///< triangles that close them
  /// Intersecting pairs of faces within one part removed by local remeshing
  /// (LoadOptions::repair_scan; changes the solid)
  int self_intersections_removed = 0;
  int specks_removed = 0;       ///< tiny components removed (LoadOptions::repair_scan)
  int speck_faces_removed = 0;  ///< their faces
  /// Non-manifold edges and vertices whose faces were cut out and the holes closed again
  /// (LoadOptions::repair_scan; changes the solid)
  int non_manifold_cut = 0;
  int cut_faces_removed = 0;  ///< faces cut out, and those of the pockets the cut freed
  int cut_faces_added = 0;    ///< triangles that close the cut

  [[nodiscard]] bool nothing_fixed() const;
};

/// Removes vertices that no face uses, keeping the others in order. Returns how many.
int remove_unreferenced_vertices(Mesh& mesh);

/// Merges vertices with exactly equal coordinates into the first of them and removes the
/// copies. Merging can only close a mesh or expose a touching (unusable) configuration.
/// Returns the number of vertices removed. Coordinates must be finite.
int merge_duplicate_vertices(Mesh& mesh);

/// The chains of vertices closer than `tolerance` (model units, >= 0) on every axis, each
/// vertex joined to all such neighbours: per vertex, the lowest index of its chain.
std::vector<int> close_vertex_chains(const Mesh& mesh, double tolerance);

/// Merges every chain of vertices closer than `tolerance` (model units, >= 0, on every axis)
/// into its lowest-index member and removes the others; faces left with a repeated vertex are
/// for remove_degenerate_faces. Unlike merge_duplicate_vertices this moves vertices (by up to
/// the chain's length) and can change the solid: callers check the result. Returns the number
/// of vertices removed.
int weld_close_vertices(Mesh& mesh, double tolerance);

/// Along each axis, makes vertex coordinates that lie within `tolerance` (model units, >= 0)
/// of the smallest of their run equal to it: walls that rounding tilted off an axis plane
/// become exactly flat again. Moves vertices by at most `tolerance` per axis and can change
/// the solid: callers check the result. Returns the number of coordinates changed.
int snap_close_coordinates(Mesh& mesh, double tolerance);
/// The same across several meshes: coordinates of all of them form the runs, so that faces of
/// different meshes a few ulps off a common plane end on it together.
int snap_close_coordinates(std::vector<Mesh>& meshes, double tolerance);

/// Replaces each face that `thin` selects, A-B-C with A-B its longest edge (so that C projects
/// inside it), by flipping A-B with the face across it, B-A-D: the two become A-D-C and D-B-C,
/// which cover what B-A-D covered when C lies on A-B, as on a face rounding made collinear or
/// folded over. A flip is skipped when C-D is an edge already or `thin` selects a new face;
/// flips repeat until none applies (each removes a thin face). `flipped(f, g)`, when given,
/// hears of each pair of faces rewritten. Returns the number of flips.
int flip_thin_faces(Mesh& mesh, const std::function<bool(const Mesh&, const Triangle&)>& thin,
                    const std::function<void(int, int)>& flipped = {});

/// The zero-area faces (exact test) that form sets whose directed edges cancel each other, as
/// a face and its reverse do: removing them all takes both faces off every edge they touch, so
/// the mesh is never opened. Sorted indices.
std::vector<int> cancelling_zero_area_faces(const Mesh& mesh);

/// Removes each face together with a reverse of it (the same three vertices in the opposite
/// order), as where two parts touch face to face and share the corners there: the wall between
/// them. The solid is unchanged (the two faces bound nothing between them, and every edge keeps
/// as many faces running each way as before), and the touching parts become one. Returns how
/// many faces were removed (twice the pairs).
int remove_opposite_faces(Mesh& mesh);

/// Removes faces with a repeated vertex (their edges cancel) and sets of zero-area faces whose
/// edges cancel each other (exact test), so that no edge loses a face it was paired with:
/// the mesh is never opened. Zero-area faces needed to keep it closed stay. Returns how many
/// faces were removed; vertices left unused stay (see remove_unreferenced_vertices).
int remove_degenerate_faces(Mesh& mesh);

/// Reverses every closed, consistently oriented component whose signed volume is negative and
/// that lies inside an even number of the others (an outer surface, or a part inside a
/// cavity). One inside an odd number is left as it is: facing into the cavity it is a cavity's
/// wall; facing out of it, it may as well be a part left inside the solid, which check_solid
/// refuses rather than guess. Returns the number of components flipped.
int orient_outward(Mesh& mesh);

/// Applies the repairs `mode` allows, in order: unreferenced vertices, duplicate vertices,
/// degenerate faces, unreferenced vertices again, orientation.
RepairReport repair_solid(Mesh& mesh, RepairMode mode = RepairMode::fix_harmless);

}  // namespace hfb
