// Stage 3 of the pipeline (paper 4.2.1): a dense set of maximal, valid axis-aligned boxes, each
// with a milling direction, that jointly cover every triangle of the solid.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/core/progress.hpp"
#include "hfb/grow/contacts.hpp"
#include "hfb/grow/coverage.hpp"
#include "hfb/grow/exact_growth.hpp"
#include "hfb/grow/paper_growth.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

enum class GrowthMethod {
  exact,  ///< every face pushed to its exact limit (hfblocks' own method)
  paper,  ///< the paper's energy minimisation on the direction fields, then checked exactly
};

struct GrowOptions {
  GrowthMethod method = GrowthMethod::exact;
  /// Pruning heuristic (paper 4.2.1): one direction per seed (the axis nearest its normal) and
  /// seeds only until every triangle is covered. false: every triangle seeds a box for each
  /// direction it faces (up to three).
  bool pruning = true;
  /// Seed of the random seed order; any value.
  std::uint64_t random_seed = 1;
  /// Seeds grown together between coverage updates (1..65536). Larger batches give more, and
  /// more redundant, boxes.
  int batch_size = 64;
  /// Second pass (beyond the paper): the faces that fewer than this many candidate boxes cover
  /// after the first pass seed again, in every direction they face and with every order,
  /// so that the covering has alternatives where it is most constrained. Count, 0..1000;
  /// 0 or 1 = no second pass (every face is covered once already).
  int reseed_below = 3;
  /// Overhang allowed for support-free printing, degrees (0 = strict height fields, 0..89).
  double overhang_degrees = 0.0;
  /// Work volume (X, Y, Z), model units; see SizeLimits.
  std::optional<Vec3> chamber;
  /// Rounds of 1-to-4 subdivision of triangles whose bounding box is no valid seed (0..10).
  int max_refinement_rounds = 4;
  /// Growth steps; min_step in model units (> 0).
  ExactGrowthOptions exact;
  /// Split boxes whose covered faces lie on separate pieces of the surface into one box per
  /// piece, narrowed to it (see patches.hpp), so that the covering counts blocks.
  bool split_patches = true;
  /// Every seed grows one box per order listed (non-empty): more orders, more diverse boxes.
  /// The paper method grows one box per seed and shrinks failed boxes with `exact`'s order.
  std::vector<GrowthOrder> orders = {GrowthOrder::even, GrowthOrder::lateral_first};
  /// The paper method's minimisation.
  PaperGrowthOptions paper;
};

struct CandidateBox {
  Box box;
  Direction direction = Direction::pos_z;
  int seed_face = -1;   ///< the face whose bounding box seeded it (in Candidates::mesh)
  bool shrunk = false;  ///< the exact check had to shrink what the growth method proposed
};

struct GrowStats {
  int seeds = 0;              ///< boxes grown before removing duplicates
  int refinement_rounds = 0;  ///< subdivision rounds run
  int refined_faces = 0;      ///< faces split 1-to-4 over all rounds
  int shrunk_boxes = 0;       ///< boxes the exact check had to shrink
  int reseeded_faces = 0;     ///< faces seeded again by the second pass (reseed_below)
  int patch_splits = 0;       ///< extra boxes made by splitting boxes into surface pieces
  int concave_contacts = 0;   ///< concave contacts of the surface (contacts.hpp)
  int cleared_boxes = 0;      ///< candidates moved off contact planes after growth (seeds aside)
};

/// Per direction (indexed by Direction), what a box milled along it must not contain.
using ObstacleSets = std::array<ObstacleSet, 6>;

/// The faces facing against each direction (with an overhang angle: overhanging more than
/// it), plus the deep points of a height limit.
ObstacleSets build_obstacle_sets(const Mesh& mesh, double overhang_degrees,
                                 const std::vector<Vec3>& deep_points);

struct Candidates {
  Mesh mesh;  ///< the input, after any refinement; face indices below refer to it
  /// For `mesh`: later stages re-check moved boxes exactly. Empty from the grow_candidates
  /// given a GrowthSurface, whose obstacles they are (a copy per seed order would cost as
  /// much memory as the surface's indexes).
  ObstacleSets obstacles;
  std::vector<CandidateBox> boxes;
  std::vector<std::vector<int>> covered_faces;  ///< per box, increasing
  GrowStats stats;
};

/// What growth needs of the solid whatever the seed order, built once for all candidate sets.
struct GrowthSurface {
  Mesh mesh;                                   ///< the input, after any refinement
  ObstacleSets obstacles;                      ///< for `mesh`
  std::vector<std::array<int, 3>> neighbours;  ///< face_neighbours(mesh)
  ConcaveContacts contacts;                    ///< of `mesh`
  GrowStats stats;                             ///< the refinement's figures
};

/// Some triangles cannot be covered by any valid box, even refined: a sharp fold between a face
/// and one that overhangs it with no milling axis that sees both, or a wall that rounding
/// tilted off an axis. Says where they are, so that a caller can blunt the folds.
class UnseedableFacesError : public InputError {
 public:
  UnseedableFacesError(const std::string& message, std::vector<Box> face_boxes, int leaning)
      : InputError(message), face_boxes_(std::move(face_boxes)), leaning_(leaning) {}
  /// The triangles' bounding boxes, in the frame of the mesh grown on (model units).
  [[nodiscard]] const std::vector<Box>& face_boxes() const { return face_boxes_; }
  /// How many of them lie within rounding of parallel to an axis (tilted walls, not folds).
  [[nodiscard]] int leaning() const { return leaning_; }

 private:
  std::vector<Box> face_boxes_;
  int leaning_ = 0;
};

/// Subdivides faces of `mesh` whose bounding box is no valid seed (GrowOptions::
/// max_refinement_rounds) and builds the obstacles for options.overhang_degrees and
/// `deep_points` (points too deep inside the solid under a height limit: no box may contain
/// one in its interior). Throws UnseedableFacesError when some triangle cannot be covered by
/// any valid box even after refinement, naming where.
GrowthSurface prepare_growth(const Mesh& mesh, const GrowOptions& options,
                             const std::vector<Vec3>& deep_points = {});

/// Grows the candidate boxes over `surface` (prepared with the same options but for the
/// seed). `fields` (built from the mesh with the same overhang angle) are required by
/// GrowthMethod::paper and unused otherwise. `counter`, when given, counts the faces covered
/// so far. `coverage`, when given, is a CoverageIndex of surface.mesh to use (several sets
/// can share one); else one is built. The result's obstacles are left empty: use surface's.
Candidates grow_candidates(const GrowthSurface& surface, const GrowOptions& options,
                           const FieldSet* fields = nullptr, WorkCounter* counter = nullptr,
                           const CoverageIndex* coverage = nullptr);

/// prepare_growth, then grow_candidates.
Candidates grow_candidates(const Mesh& mesh, const GrowOptions& options,
                           const std::vector<Vec3>& deep_points = {},
                           const FieldSet* fields = nullptr, WorkCounter* counter = nullptr);

}  // namespace hfb
