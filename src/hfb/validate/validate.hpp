// The validator: decides whether a set of blocks is a valid height-field block decomposition
// of a solid (paper, Section 3: base, axis, height field, coverage, non-overlap). Every
// decompose ends with it, users run it on any decomposition, and the tests use it as the
// project's invariant checker. The rules and tolerances are documented in docs/validate.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/core/progress.hpp"
#include "hfb/core/units.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb {

struct ValidateOptions {
  /// Faces overhanging by at most this angle below the plane perpendicular to the milling
  /// direction are accepted. Degrees, [0, 90), default 0 (strict).
  double angle_tolerance_deg = 0.0;
  /// Base-plane tolerance: how far a vertex may be from the base and still lie in it, and
  /// the vertex perturbation a face must survive to count as facing against the direction.
  /// Fraction of the solid's bounding-box diagonal, [0, 1e-3], default 1e-9.
  double plane_tolerance = 1e-9;
  /// Total pairwise overlap volume that still counts as none (rotation round trips move
  /// vertices by a few ulps). Fraction of the solid's volume, [0, 1e-3], default 1e-9.
  double overlap_tolerance = 1e-9;
  /// Distance from the solid's surface to the nearest block surface that counts as covered.
  /// Fraction of the diagonal, [0, 1e-2], default 1e-6.
  double coverage_tolerance = 1e-6;
  /// Distance outside the solid that block surface points may have. Fraction of the
  /// diagonal, [0, 1e-2], default 1e-6.
  double containment_tolerance = 1e-6;
  /// Random area-weighted points sampled on the solid for coverage, besides every vertex and
  /// face centroid. Count, [0, 10^7], default 20000.
  int coverage_samples = 20000;
  /// Random area-weighted points sampled over all block surfaces for containment, besides
  /// every vertex and face centroid. Count, [0, 10^7], default 20000.
  int containment_samples = 20000;
  /// Seed of the random samples (any value), default 1.
  std::uint64_t seed = 1;
  /// What one model unit is; only labels the figures of the report. Default mm.
  Unit unit = Unit::mm;
};

/// Throws UsageError naming the first option outside its range.
void check_options(const ValidateOptions& options);

/// One block file (or in-memory block), in the input frame. Each of its connected
/// components is checked as a block of its own.
struct BlockInput {
  Mesh mesh;
  std::optional<Direction> direction;  ///< milling frame; inferred per component when absent
  std::string name;                    ///< shown in the report (file name)
  /// Base plane's coordinate on the direction's axis in the milling frame, when declared
  /// (decomposition.json "base"); then nothing may lie below it.
  std::optional<double> base;
};

/// What is wrong, for the verdict.
enum class FailureKind {
  no_blocks,
  empty_input,       ///< a block input without faces
  open,              ///< boundary edges
  non_manifold,      ///< non-manifold edges or vertices
  misoriented,       ///< inconsistent face orientation
  inward,            ///< consistently oriented but enclosing a non-positive volume
  degenerate_faces,  ///< faces with zero area
  self_intersecting,
  not_height_field,      ///< faces facing against the direction above the base
  below_base,            ///< vertices below the declared base
  overlap,               ///< blocks overlap by more than the tolerance
  overlap_not_computed,  ///< no exact boolean could measure an overlap, nor bound it
  uncovered,             ///< part of the solid's surface is on no block surface
  outside_solid,         ///< part of a block surface lies outside the solid
};
std::string_view to_string(FailureKind kind);

struct Failure {
  FailureKind kind;
  int block = -1;       ///< index into ValidationReport::blocks; -1 for global failures
  std::string message;  ///< the reason with its figures
};

/// One connected component of one block input, in the milling frame.
struct BlockReport {
  std::string name;
  int input = 0;      ///< index of the BlockInput
  int component = 0;  ///< index of the component within it
  bool direction_inferred = false;
  TopologyReport topology;
  HeightFieldReport height_field;
  Box box;              ///< bounding box in the milling frame
  double volume = 0.0;  ///< model units^3 (signed)
  BlockContainment containment;
};

struct ValidationReport {
  bool valid = false;
  ValidateOptions options;
  double diagonal = 0.0;      ///< of the solid in the milling frame (model units)
  double solid_volume = 0.0;  ///< model units^3
  double solid_area = 0.0;    ///< model units^2
  std::vector<BlockReport> blocks;
  OverlapReport overlap;           ///< indices refer to `blocks`; blocks with topological defects
                                   ///< are not measured
  int overlap_skipped_blocks = 0;  ///< blocks left out of the overlap check (defective)
  double overlap_relative = 0.0;   ///< overlap.total_volume / solid_volume
  CoverageReport coverage;
  ContainmentReport containment;
  int block_count = 0;                   ///< connected components over all inputs
  double smallest_block_volume = 0.0;    ///< model units^3
  double smallest_block_relative = 0.0;  ///< / solid_volume
  double total_block_relative = 0.0;     ///< sum of block volumes / solid_volume
  std::vector<Failure> failures;         ///< empty exactly when valid
};

/// Validates `blocks` as a decomposition of `solid`. `rotation` maps input-frame
/// coordinates to the milling frame (p_milling = rotation * p_input) and is applied to the
/// solid and every block first. Throws InputError when the solid is not a closed, manifold,
/// outward, self-intersection-free mesh or `rotation` is not a rotation; UsageError for
/// options out of range. Runs in parallel; the report does not depend on the thread count.
/// `counter`, when given, counts the checks done (one per block, then overlap, coverage and
/// containment).
ValidationReport validate_decomposition(
    const Mesh& solid, const std::vector<BlockInput>& blocks, const ValidateOptions& options = {},
    const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(), WorkCounter* counter = nullptr);

/// A readable table: one row per block, the global figures, the failures and the verdict.
std::string to_text(const ValidationReport& report);
/// The whole report as JSON (pretty-printed), for machines.
std::string to_json(const ValidationReport& report);

}  // namespace hfb
