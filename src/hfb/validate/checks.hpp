// The validator's individual checks, each callable on its own: the project's shared
// invariant checkers. All geometry is in the milling frame, where directions are the axes.
// Tolerances passed here are absolute (model units) unless stated otherwise; the reports
// give absolute figures and, where a solid is involved, figures relative to its bounding-box
// diagonal. See docs/validate.md for the numerical rules.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

// ---------------------------------------------------------------------------------------
// Topology: closed, manifold, outward, not self-intersecting.

/// The same mesh with exactly coincident vertices merged (STL and other soups store a
/// vertex once per face) and unreferenced vertices dropped. Nothing else is changed.
Mesh merge_coincident_vertices(const Mesh& mesh);

/// The blocks stored in `mesh`, ordered by their first face in it. A piece of faces
/// connected through shared vertex indices that is closed (after merging its coincident
/// vertices) is a block of its own, so blocks stored with their own vertices may touch. All
/// other faces (soups such as STL, open pieces) are merged at coincident vertices and split
/// into components connected through shared vertices: two sheets touching at a vertex or
/// an edge are then one component, reported as non-manifold there.
std::vector<Mesh> split_components(const Mesh& mesh);

/// ManifoldDefects: boundary edges (the mesh is open), non-manifold edges and vertices,
/// misoriented edges.
struct TopologyReport : ManifoldDefects {
  int vertices = 0;  ///< after merging coincident vertices
  int faces = 0;
  int degenerate_faces = 0;  ///< faces with a repeated vertex or collinear vertices (exact)
  /// Self-intersection needs a closed, consistently oriented manifold; otherwise unchecked.
  bool self_intersection_checked = false;
  int self_intersecting_pairs =
      0;                ///< pairs of faces that intersect other than at a shared edge/vertex
  double volume = 0.0;  ///< signed volume (model units^3); > 0 when outward

  [[nodiscard]] bool closed() const { return boundary_edges == 0; }
  [[nodiscard]] bool manifold() const {
    return non_manifold_edges == 0 && non_manifold_vertices == 0;
  }
  [[nodiscard]] bool consistently_oriented() const { return misoriented_edges == 0; }
  [[nodiscard]] bool outward() const { return volume > 0.0; }
  /// Closed manifold, consistently and outward oriented, no degenerate face, checked for
  /// self-intersection and found free of it.
  [[nodiscard]] bool ok() const {
    return closed() && manifold() && consistently_oriented() && outward() &&
           degenerate_faces == 0 && self_intersection_checked && self_intersecting_pairs == 0;
  }
};

/// Checks `mesh` (merged with merge_coincident_vertices first, never repaired otherwise) as
/// the boundary of a solid. Self-intersection uses exact predicates on the stored doubles.
TopologyReport check_topology(const Mesh& mesh);

// ---------------------------------------------------------------------------------------
// Height field.

struct HeightFieldReport {
  Direction direction = Direction::pos_z;
  /// Coordinate of the base plane on the direction's axis (for -z: the largest z).
  double base = 0.0;
  bool base_declared = false;       ///< the base came from the caller, not the block's minimum
  double area = 0.0;                ///< total surface area (model units^2)
  double base_area = 0.0;           ///< area of the faces lying in the base plane
  int violating_faces = 0;          ///< faces facing against the direction, not in the base plane
  double violating_area = 0.0;      ///< their area (model units^2)
  double violating_fraction = 0.0;  ///< violating_area / area
  /// Largest angle between a violating face's normal and the plane perpendicular to the
  /// direction (degrees, 0..90; 90 = facing straight against it). 0 without violations.
  double worst_overhang_deg = 0.0;
  int below_base_vertices = 0;  ///< vertices below a declared base by more than the tolerance
  double max_below_base = 0.0;  ///< how far the lowest of them is below it (model units)

  [[nodiscard]] bool ok() const { return violating_faces == 0 && below_base_vertices == 0; }
};

/// Checks that `block` is a height field along `direction`.
/// - plane_tolerance (model units, >= 0): how far a vertex may be from the base plane and
///   still lie in it; a face faces against the direction only if its area projected onto
///   the base plane exceeds plane_tolerance times its perimeter.
/// - angle_tolerance_deg (degrees, [0, 90)): faces whose normal points below the plane
///   perpendicular to the direction by at most this angle are accepted.
/// - declared_base: the base plane's coordinate on the direction's axis, when the
///   decomposition states it; the block's minimum along the direction otherwise.
HeightFieldReport check_height_field(const Mesh& block, Direction direction, double plane_tolerance,
                                     double angle_tolerance_deg,
                                     std::optional<double> declared_base = std::nullopt);

/// The direction along which `block` is a height field, preferring the one with the largest
/// base area; when there is none, the one with the least violating area. Ties go to the
/// first in all_directions order.
HeightFieldReport infer_direction(const Mesh& block, double plane_tolerance,
                                  double angle_tolerance_deg);

// ---------------------------------------------------------------------------------------
// Overlap.

struct OverlapVolume {
  double volume = 0.0;    ///< volume of the intersection (model units^3)
  bool computed = false;  ///< false when no exact boolean could produce it
  /// `volume` is an upper bound (the boxes where the blocks might overlap, see
  /// check_overlaps), not the exact volume. check_overlaps bounds a pair it cannot compute
  /// when both blocks are solids the bound can be found on (`computed` stays false).
  bool upper_bound = false;
};

/// Volume of the intersection of two closed, outward, manifold, self-intersection-free
/// meshes, by exact corefinement (Epeck). Touching along faces, edges or vertices gives 0.
/// When the intersection itself is not a manifold (two pieces touching along an edge), it
/// is obtained from a manifold difference or union instead: vol(A) - vol(A \ B),
/// vol(B) - vol(B \ A), or vol(A) + vol(B) - vol(A u B). Each mesh is first clipped (exactly)
/// to the common bounding box. Contact faces a few ulps from coplanar make CGAL's
/// corefinement very slow (seconds to minutes): check_overlaps snaps them together first.
/// Pairs whose interiors interiors_disjoint_by_planes proves disjoint give 0 without
/// corefinement.
OverlapVolume intersection_volume(const Mesh& a, const Mesh& b);
/// intersection_volume by corefinement alone (no plane filter).
OverlapVolume corefined_intersection_volume(const Mesh& a, const Mesh& b);

/// Boxes with pairwise disjoint interiors, inside the common bounding box of two closed,
/// outward, manifold, self-intersection-free meshes, whose union holds every point where
/// the meshes' interiors meet: empty when the interiors are proven disjoint (intersection
/// volume exactly 0). Exact predicates on the stored doubles only (triangle against open box,
/// point in solid): each block's interior is shown to miss open boxes. The common box is
/// shrunk to the part where both blocks' interiors may be, with sides at vertex coordinates;
/// where that does not settle it, it is split at the coordinates most shared by both
/// blocks' vertices, at most `max_splits` (>= 0) levels deep. See docs/validate.md.
std::vector<Box> overlap_regions(const Mesh& a, const Mesh& b, int max_splits = 2);
/// overlap_regions(a, b, max_splits).empty(): false means not proven, never that the
/// interiors meet.
bool interiors_disjoint_by_planes(const Mesh& a, const Mesh& b, int max_splits = 2);

struct OverlapPair {
  int first = 0;   ///< index into the blocks given to check_overlaps
  int second = 0;  ///< > first
  OverlapVolume overlap;
};

struct OverlapReport {
  int pairs_tested = 0;  ///< pairs whose bounding boxes overlap in their interiors
  double total_volume = 0.0;
  /// Pairs with a non-zero intersection or whose intersection could not be computed, in
  /// (first, second) order.
  std::vector<OverlapPair> pairs;
  int pairs_not_computed = 0;  ///< no boolean could measure them (bounded or not)
  int pairs_bounded = 0;       ///< pairs whose volume is an upper bound; total_volume is one then
};

/// Pairwise intersection volumes of `blocks` (each as required by intersection_volume),
/// for the pairs whose bounding boxes overlap in their interiors. Coordinates within
/// `snap_tolerance` (model units, >= 0) of each other on an axis are first made equal across
/// all blocks, so that contact faces a few ulps apart become exactly coplanar (exact
/// corefinement is very slow on nearly coplanar faces); the volumes are then exact for the
/// snapped blocks, which differ from the given ones by at most snap_tolerance per
/// coordinate. Each pair first goes through overlap_regions: a pair it proves disjoint has
/// volume exactly 0, the others at most the volume of the boxes it leaves. When those bounds
/// together are at most `volume_tolerance` (model units^3, >= 0), they are reported as the
/// pairs' volumes (marked upper_bound: the verdict "overlap within the tolerance" is decided
/// all the same); otherwise they are tightened (overlap_regions 12 levels deep) and, if still
/// too large together, the pairs are measured exactly by corefinement, largest bound first,
/// until the bounds left are within half the tolerance, and all of them when the total is
/// still over it. Runs in parallel; the result does not depend on the thread count.
/// `written`, when not empty, holds the same blocks as their files hold them, in another frame
/// (`blocks` rotated back, up to rounding): a pair that corefinement cannot measure in
/// `blocks`, because rounding into their frame folded one of them, is measured on those
/// (volume does not change with the frame). A pair that no boolean can measure in either frame
/// keeps its bound 12 levels deep (not computed, upper bound), unless one of its blocks is no
/// usable solid.
OverlapReport check_overlaps(const std::vector<Mesh>& blocks, double snap_tolerance = 0.0,
                             double volume_tolerance = 0.0, const std::vector<Mesh>& written = {});

// ---------------------------------------------------------------------------------------
// Coverage and containment, by deterministic sampling.

struct SurfaceSampling {
  /// Random area-weighted points, in addition to every vertex and every face centroid
  /// (count, >= 0).
  int random_points = 20000;
  std::uint64_t seed = 1;  ///< seed of the random points
};

struct CoverageReport {
  int samples = 0;
  int uncovered_samples = 0;  ///< samples farther than the tolerance from every block surface
  /// Area-weighted share of the solid's surface found uncovered: each face counts with its
  /// area times the share of its samples (its vertices, centroid and random points) that are
  /// uncovered. 0..1.
  double uncovered_fraction = 0.0;
  double max_distance = 0.0;            ///< model units
  double mean_distance = 0.0;           ///< area-weighted, model units
  double max_distance_relative = 0.0;   ///< max_distance / solid diagonal
  double mean_distance_relative = 0.0;  ///< mean_distance / solid diagonal
  /// The first uncovered samples (at most max_points_kept), in the frame of the solid checked
  /// (validate_decomposition: the milling frame), so that callers can tell where.
  std::vector<Vec3> uncovered_points;
  static constexpr std::size_t max_points_kept = 100;
};

/// Distance from points sampled on `solid` to the nearest block surface (all faces of all
/// blocks); a sample is uncovered when farther than `tolerance` (model units).
CoverageReport check_coverage(const Mesh& solid, const std::vector<Mesh>& blocks, double tolerance,
                              const SurfaceSampling& sampling = {});

struct BlockContainment {
  int samples = 0;
  int outside_samples = 0;      ///< samples outside the solid by more than the tolerance
  double outside_fraction = 0;  ///< area-weighted share of the block's surface, 0..1
  double max_distance = 0.0;    ///< farthest sample outside the solid (model units)
};

struct ContainmentReport {
  int samples = 0;
  int outside_samples = 0;
  double outside_fraction = 0.0;         ///< area-weighted over all blocks, 0..1
  double max_distance = 0.0;             ///< model units
  double max_distance_relative = 0.0;    ///< max_distance / solid diagonal
  std::vector<BlockContainment> blocks;  ///< one per block, in order
};

/// Points sampled on the block surfaces that lie outside `solid` (closed) and farther than
/// `tolerance` (model units) from it. The random points are spread over all blocks by area.
ContainmentReport check_containment(const Mesh& solid, const std::vector<Mesh>& blocks,
                                    double tolerance, const SurfaceSampling& sampling = {});

}  // namespace hfb
