// hfblocks' one entry point: a closed triangle mesh in, non-overlapping height-field blocks
// out, each stage in order (docs/pipeline.md):
//   orient -> [smooth] -> fields -> grow -> cover -> resolve -> blocks -> [restore] -> validate
// (smooth and restore, paper 4.5, only when a smoothed copy is decomposed: docs/smooth.md,
// docs/restore.md)
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfb/blocks/blocks.hpp"
#include "hfb/core/progress.hpp"
#include "hfb/core/units.hpp"
#include "hfb/cover/set_cover.hpp"
#include "hfb/field/field_set.hpp"
#include "hfb/grow/grow.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/orient/orient.hpp"
#include "hfb/resolve/resolve.hpp"
#include "hfb/restore/deviation.hpp"
#include "hfb/restore/restore.hpp"
#include "hfb/smooth/blunt.hpp"
#include "hfb/smooth/taubin.hpp"
#include "hfb/validate/validate.hpp"

namespace hfb {

enum class OrientationMode {
  automatic,  ///< the rotation of paper 4.1 (OrientOptions)
  none,       ///< the input's own frame
  given,      ///< DecomposeOptions::rotation
};

/// Trading faithfulness for fewer blocks without picking a smoothing (beyond the paper, whose
/// 4.5 leaves the smoothing to the user): the input is decomposed as it is and Taubin-smoothed
/// at each scale, the details restored as far as the blocks allow, and the valid result with
/// the fewest blocks whose surface lies within max_deviation of the input is kept (the closer
/// on ties, the input as it is first; no scale is tried after a single valid block, nor after
/// one whose valid blocks lie farther than max_deviation: stronger smoothing moves farther).
/// docs/smooth.md, "Simplifying".
struct SimplifyOptions {
  /// How far the blocks' surface may lie from the input, fraction of the bounding-box
  /// diagonal, [0, 1]; 0 (default): off, the input is decomposed once as asked.
  double max_deviation = 0.0;
  /// Smoothing scales, each smoothing by scale * (diagonal / mean edge length)^2 iterations
  /// (within [1, 10000]): the filter's reach grows with the square root of the iterations, in
  /// edge lengths, so a scale smooths a model alike at any resolution (below the cap: on a
  /// dense mesh the stronger scales come to 10000 alike, and such repeats run once). Each in
  /// (0, 1], 1 to 6 of them; default {0.03, 0.1, 0.3}.
  std::vector<double> scales = {0.03, 0.1, 0.3};
  /// Taubin's factors: pass-band frequency 1/lambda + 1/mu = 0.01, the low end of Taubin's
  /// range (SmoothOptions' default, 0.11, is for noise): the details go, the shape keeps its size.
  double lambda = 0.5;
  double mu = -0.5025;
};

struct DecomposeOptions {
  Unit unit = Unit::mm;  ///< what one model unit is
  OrientationMode orientation = OrientationMode::automatic;
  /// Input frame to milling frame (p' = R p), with OrientationMode::given; a rotation.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  OrientOptions orient;
  /// K, the orientations tried with OrientationMode::automatic. 1: the best rotation of the
  /// orientation objective only (paper 4.1). K > 1: the whole pipeline runs for the K best
  /// distinct local minima of the objective (OrientationResult::candidates) and for the input's
  /// own frame when it is not among them; of the valid results, one of the input as it is
  /// beats one of a blunted copy, then the one with the fewest blocks is kept, then the one with
  /// the largest smallest block, then the better objective. Only a valid result is chosen over
  /// an invalid one. Either way, when none is valid, the fallbacks run (decompose()). Count,
  /// 1..orient.refinement_starts + 1
  /// (13 with the default OrientOptions); default 1. K > 1 needs OrientationMode::automatic;
  /// with stop_after_boxes only the best orientation is grown.
  int orientations = 1;
  /// N, the candidate sets tried per orientation (beyond the paper): stages grow, cover and
  /// resolve run for the seed orders grow.random_seed, +1, ..., +N-1 (each covering with an
  /// equal part of what the coverings before it left of cover.time_limit_seconds, the first
  /// with 1/N of it); the cut_sets sets whose resolution promises the fewest
  /// blocks (boxes after resolution plus blocks estimated tiny or narrow) are cut, the
  /// merged_sets of those cut into the fewest blocks are merged (merge_blocks), and the cut set
  /// with the fewest blocks, then the largest smallest block, is validated and kept; when its
  /// validation fails, the next best is validated, and so on, then the sets not cut yet, in
  /// the order of their promise (with smoothing: restored and validated). Count, 1..64;
  /// default 16. With stop_after_boxes only the first set is grown.
  int candidate_sets = 16;
  /// When the first converged_sets candidate sets all resolve into the same boxes in the same
  /// order, the seed order hardly matters to this solid and the other sets are not grown:
  /// they would mostly cut into those blocks too (the cube spike: all 16 alike). Count, 0..64;
  /// 0 or 1, or as many as candidate_sets: every set is grown. Default 8 (with 4, 2 of 400
  /// turned shapes lost a block, a noisy sphere whose 8th set first differs; docs/grow.md).
  int converged_sets = 8;
  /// How many candidate sets are cut: those promising the fewest blocks, each resolution once
  /// (a set resolved into the same boxes in the same order as an earlier one is not cut; its
  /// CandidateSetTrial::same_as names that one). Count, 1..64; default 6.
  int cut_sets = 6;
  /// With merge_blocks: how many of the cut candidate sets are merged, those with the fewest
  /// cut blocks (then the largest smallest block). Count, 1..64; default 2.
  int merged_sets = 2;
  /// Each candidate set is resolved once per snap distance listed (beyond the paper; grid
  /// spacings, each in [0, 100]; 1 to 8 of them) and keeps the resolution that promises the
  /// fewest blocks, the first listed on ties. Snapping with larger distances lines up more
  /// faces, which sometimes removes a block and sometimes costs one; 1 is the paper's.
  /// Used when resolve.snap.distance is unset; default {1, 3, 6}.
  std::vector<double> snap_distances = {1.0, 3.0, 6.0};
  /// Taubin smoothing of the oriented input before the decomposition (paper 4.5); with
  /// smooth.iterations = 0 (default) and no smoothed mesh given, the input is decomposed as is.
  SmoothOptions smooth;
  /// Off by default; excludes smooth.iterations, a smoothed mesh given and stop_after_boxes.
  SimplifyOptions simplify;
  /// Blunting of sharp folds no axis sees both sides of (beyond the paper): on by default;
  /// blunt.rounds = 0 refuses such a model instead (InputError).
  BluntOptions blunt;
  /// Detail restoration after resolve, when a smoothed copy was decomposed.
  RestoreOptions restore;
  /// Rounds of restore -> blocks -> validate; after a failing round the regions whose blocks
  /// failed may move half as far (nothing in the last round). Count, [1, 20], default 4. When
  /// every round fails, the blocks of the smoothed surface are kept (validity first).
  int restore_rounds = 4;
  /// How the restored surface's deviation from the input is measured.
  DeviationOptions deviation;
  /// Grid spacing, height limit and overhang (the overhang is passed on to growth and to the
  /// validator, which then accepts faces overhanging less than it).
  FieldOptions field;
  /// Machine work volume (X, Y, Z), millimetres; nullopt: unlimited. See SizeLimits.
  std::optional<Vec3> chamber_mm;
  /// Height maps of the blocks (OUTDIR/fabrication), pixels per millimetre, > 0; nullopt:
  /// 1024 pixels along the longest footprint side of the largest block.
  std::optional<double> heightmap_pixels_per_mm;
  GrowOptions grow;
  CoverOptions cover;
  ResolveOptions resolve;
  /// Merge touching blocks whose union is again a valid height-field block (beyond the paper,
  /// blocks/merge.hpp), after every cut; default true.
  bool merge_blocks = true;
  /// With merge_blocks: a block smaller than this that no neighbour takes whole may be split
  /// in two parts that two neighbours take (MergeRules::split_below). Fraction of the solid's
  /// volume, [0, 1], default 0.05; 0: never.
  double split_below = 0.05;
  ValidateOptions validate;
  /// Stop after growing the candidate boxes (a debugging aid: --stop-after boxes).
  bool stop_after_boxes = false;
};

struct StageTiming {
  std::string stage;     ///< "orient", "fields", "grow", "cover", "resolve", "blocks", "validate"
  double seconds = 0.0;  ///< wall-clock
};

/// One orientation the pipeline ran for (DecomposeOptions::orientations).
struct OrientationTrial {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< input -> milling frame
  double objective = 0.0;  ///< orientation objective of `rotation` (paper 4.1)
  bool completed = false;  ///< the pipeline ran without error (else `error`)
  bool valid = false;      ///< the validator accepted the blocks
  /// Sharp folds were blunted (Faithfulness::blunting): the blocks deviate from the input.
  bool blunted = false;
  /// With `blunted`: how far, Faithfulness::deviation.max_relative (fraction of the bounding-box
  /// diagonal); 0 otherwise.
  double deviation = 0.0;
  /// Tried because no orientation before it gave a valid result without blunting (the input's
  /// frame, then the objective's other candidates).
  bool fallback = false;
  int blocks = 0;                        ///< blocks made (when completed)
  double smallest_block_relative = 0.0;  ///< smallest block volume / solid volume
  double seconds = 0.0;                  ///< wall-clock of fields..validate for it
  std::string error;                     ///< why it stopped (InputError, SolverError)
};

/// One surface decomposed for DecomposeOptions::simplify: the input as it is, or smoothed.
struct SimplifyTrial {
  double scale = 0.0;      ///< SimplifyOptions::scales' entry; 0: the input as it is
  int iterations = 0;      ///< Taubin iterations of that scale (0: as it is)
  bool completed = false;  ///< the pipeline ran without error (else `error`)
  bool valid = false;      ///< the validator accepted the blocks
  int blocks = 0;          ///< blocks made (when completed)
  /// The blocks' surface from the input, largest, fraction of the diagonal (0: exact).
  double deviation = 0.0;
  double seconds = 0.0;  ///< wall-clock
  std::string error;     ///< why it stopped (InputError, SolverError)
};

/// One candidate set the pipeline ran for (DecomposeOptions::candidate_sets).
struct CandidateSetTrial {
  std::uint64_t seed = 0;                           ///< GrowOptions::random_seed it was grown with
  int candidate_boxes = 0;                          ///< boxes grown
  int chosen_boxes = 0;                             ///< boxes the covering chose
  CoverStatus cover_status = CoverStatus::optimal;  ///< of its covering
  bool cover_time_limited = false;       ///< its covering stopped at the time limit (CoverResult)
  int promised_blocks = 0;               ///< boxes after resolution + poor blocks (cut_sets)
  double snap_distance = 0.0;            ///< of the resolution kept, model units
  bool cut = false;                      ///< its blocks were cut
  int cut_blocks = 0;                    ///< blocks cut, before merging (0: not cut)
  bool merged = false;                   ///< its blocks were merged (merged_sets)
  int blocks = 0;                        ///< blocks in the end (0: not cut)
  double smallest_block_relative = 0.0;  ///< smallest block volume / solid volume
  bool validated = false;                ///< the validator ran on it
  bool valid = false;                    ///< and accepted it
  /// The first set resolved into the same boxes in the same order (not cut: its blocks would
  /// be that set's), or -1.
  int same_as = -1;
};

/// What blunting sharp folds did before the decomposition (DecomposeOptions::blunt).
struct Blunting {
  int rounds = 0;             ///< rounds run (0: nothing was blunted)
  int folded_faces = 0;       ///< triangles no valid box covered before the first round
  int moved_vertices = 0;     ///< vertices moved, over all rounds
  double largest_move = 0.0;  ///< the largest distance a vertex moved, model units
  /// Taubin iterations the whole surface was smoothed by first, because blunting the input's
  /// folds alone did not round them (BluntOptions::smooth_iterations); 0: not smoothed.
  int smooth_iterations = 0;
  /// Triangles added by splitting those around the folds 1-to-4 before blunting them, because
  /// blunting the input's triangles did not round them (BluntOptions::refine_levels); 0: none.
  int refined_faces = 0;
  /// Triangles of the isotropically remeshed surface decomposed instead of the input's, because
  /// neither blunting, smoothing nor splitting held the folds (BluntOptions::remesh_iterations);
  /// 0: not remeshed.
  int remeshed_faces = 0;
  /// Whether the surface decomposed was changed to hold the folds.
  [[nodiscard]] bool applied() const {
    return rounds > 0 || smooth_iterations > 0 || remeshed_faces > 0;
  }
};

/// What smoothing and restoration did (paper 4.5).
struct Faithfulness {
  /// The copy decomposed: "taubin", "given" (a smoothed mesh from the user), "blunted" (the
  /// input with its sharp folds blunted), "taubin+blunted" or "given+blunted"; when the input was
  /// remeshed to hold its folds (Blunting::remeshed_faces), "remeshed" or "remeshed+" before one
  /// of those (e.g. "remeshed+blunted").
  std::string source;
  Blunting blunting;             ///< rounds = 0 unless folds were blunted
  int smoothed_blocks = 0;       ///< blocks cut from the smoothed surface
  int rounds = 0;                ///< restore rounds run
  bool restored = false;         ///< false: every round failed, the smoothed blocks are kept
  RestoreStats restore;          ///< of the accepted round
  Deviation deviation;           ///< of the block solid (restored surface) from the input
  Deviation smoothed_deviation;  ///< of the smoothed surface from the input
};

struct Decomposition {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< input -> milling frame
  double objective_before = 0.0;  ///< orientation objective in the input frame (paper 4.1)
  double objective_after = 0.0;   ///< and in the milling frame
  /// In the milling frame; its mesh is the solid worked on. Its covered_faces and obstacles
  /// are released after the resolution (kept with stop_after_boxes).
  Candidates candidates;
  std::vector<int> chosen;  ///< candidate boxes kept by the minimal covering
  CoverResult cover;
  ResolveResult resolve;
  BlocksResult blocks;  ///< meshes in the milling frame
  /// The solid the blocks are cut from and validated against, in the input's frame: the
  /// input, or the restored surface when a smoothed copy was decomposed.
  Mesh solid;
  std::optional<Faithfulness> faithfulness;    ///< present when a smoothed copy was decomposed
  std::vector<Mesh> input_frame_blocks;        ///< the same blocks in the input's frame
  std::optional<ValidationReport> validation;  ///< absent when stopped after the boxes
  /// Per stage, summed over all orientations tried (so "grow" is the time of every growth).
  std::vector<StageTiming> timings;
  /// What the user must know of the written files, one line each (e.g. a block that does not
  /// fit the chamber); filled by decompose_file.
  std::vector<std::string> warnings;
  /// What loading the input file fixed (load_solid), e.g. intersecting parts united; filled by
  /// decompose_file, nothing for a mesh given in memory.
  RepairReport input_repairs;
  /// Every orientation tried, in the order tried (best objective first; the input's frame
  /// last when added); one entry unless DecomposeOptions::orientations > 1.
  std::vector<OrientationTrial> orientation_trials;
  int chosen_trial = 0;  ///< index of the result returned in orientation_trials
  /// Every candidate set of the chosen orientation, in seed order.
  std::vector<CandidateSetTrial> candidate_set_trials;
  int chosen_candidate_set = 0;  ///< index of the result returned in candidate_set_trials
  /// With DecomposeOptions::simplify: every surface decomposed, the input as it is first, then
  /// the scales in order; empty otherwise.
  std::vector<SimplifyTrial> simplify_trials;
  int chosen_simplify_trial = 0;  ///< index of the result returned in simplify_trials
};

/// Called when a stage starts ("grow", empty message) and ends (a summary of its result).
using Progress =
    std::function<void(const std::string& stage, const std::string& message, double seconds)>;

/// Runs the pipeline (for several orientations with DecomposeOptions::orientations > 1; an
/// orientation whose pipeline throws InputError or SolverError is then recorded and skipped,
/// and the first such error is rethrown only when every orientation failed). With automatic
/// orientation, every planned orientation runs without blunting first; when none gives a
/// valid result, the input's frame and the objective's other candidates do, one at a time,
/// until one is valid; only then are the frames that stopped at a sharp fold run again with
/// blunting (docs/orient.md, "Falling back on other orientations"). Throws InputError
/// when the mesh cannot be decomposed (e.g. a sharp edge no axis can mill that blunting, when
/// on, did not remove: UnseedableFacesError), UsageError for
/// options out of range, SolverError when a solver fails. A result whose validation fails is
/// returned as is: the caller decides (the CLI exits 4).
/// `counter`, when given, is reset at each stage's start and counts the work done within the
/// long ones (grow, blocks, validate), for a progress bar.
/// With simplify.max_deviation > 0 all this runs for the input as it is and for each smoothing
/// scale, and the simplest result within the deviation is returned (SimplifyOptions; its
/// simplify_trials say what each gave); UsageError when smoothing is also asked for.
/// `smoothed_input`, when given, is a smoothed copy of `input` with its connectivity (e.g. a
/// user's *-smooth.obj), decomposed instead of a Taubin-smoothed one; InputError when its
/// connectivity differs or it is not a usable solid.
Decomposition decompose(const Mesh& input, const DecomposeOptions& options,
                        const Progress& progress = {}, WorkCounter* counter = nullptr,
                        const Mesh* smoothed_input = nullptr);

}  // namespace hfb
