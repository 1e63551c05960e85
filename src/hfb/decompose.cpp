#include "hfb/decompose.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

#include <tbb/parallel_for.h>

#include "hfb/blocks/merge.hpp"
#include "hfb/blocks/region_clip.hpp"
#include "hfb/core/error.hpp"
#include "hfb/core/text.hpp"
#include "hfb/cover/cover.hpp"
#include "hfb/field/depth.hpp"
#include "hfb/grow/refine.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/remesh.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/smooth/blunt.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace hfb {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs one stage: tells `progress` it starts and ends, and records its wall-clock time.
class Stages {
 public:
  Stages(Decomposition& result, Progress progress, WorkCounter* counter)
      : result_(result), progress_(std::move(progress)), counter_(counter) {}

  [[nodiscard]] WorkCounter* counter() const { return counter_; }

  /// Shows that a stage starts.
  void start(const std::string& name) {
    if (counter_) counter_->reset();
    if (progress_) progress_(name, "", 0.0);
  }
  template <class Run>
  void run(const std::string& name, Run&& stage) {
    start(name);
    const auto began = std::chrono::steady_clock::now();
    const std::string summary = stage();
    report(name, seconds_since(began), summary);
  }
  /// A stage run elsewhere, which took `seconds`.
  void report(const std::string& name, double seconds, const std::string& summary) {
    result_.timings.push_back({name, seconds});
    if (progress_) progress_(name, summary, seconds);
  }

 private:
  Decomposition& result_;
  Progress progress_;
  WorkCounter* counter_;
};

template <class... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

bool is_identity(const Eigen::Matrix3d& r) {
  return r == Eigen::Matrix3d::Identity();
}

// The orientations to try, best objective first (paper 4.1; several with orientations > 1),
// and those to fall back on when none of them gives a valid result: the input's frame, then
// the other candidates of the objective, in its order.
struct OrientationPlan {
  std::vector<Orientation> tried;
  std::vector<Orientation> fallbacks;
};

OrientationPlan plan_orientations(const Mesh& input, const DecomposeOptions& options) {
  switch (options.orientation) {
    case OrientationMode::automatic: {
      OrientOptions orient_options = options.orient;
      orient_options.candidate_count =
          std::max(orient_options.candidate_count, options.orientations);
      const OrientationResult oriented = orient(input, orient_options);
      // The candidates are best first; the first is oriented.rotation.
      OrientationPlan plan;
      std::vector<Orientation> others = oriented.candidates;
      const auto kept =
          static_cast<std::ptrdiff_t>(std::min<std::size_t>(options.orientations, others.size()));
      plan.tried.assign(others.begin(), others.begin() + kept);
      others.erase(others.begin(), others.begin() + kept);
      const auto identity = [](const Orientation& o) { return is_identity(o.rotation); };
      if (std::none_of(plan.tried.begin(), plan.tried.end(), identity)) {
        const Orientation input_frame{Eigen::Matrix3d::Identity(), oriented.objective_before};
        if (options.orientations == 1) {
          plan.fallbacks.push_back(input_frame);
        } else {
          plan.tried.push_back(input_frame);
        }
      }
      std::copy_if(others.begin(), others.end(), std::back_inserter(plan.fallbacks),
                   [&](const Orientation& o) { return !identity(o); });
      return plan;
    }
    case OrientationMode::none:
      return {
          {{Eigen::Matrix3d::Identity(), alignment_objective(input, Eigen::Matrix3d::Identity())}},
          {}};
    case OrientationMode::given:
      return {{{options.rotation, alignment_objective(input, options.rotation)}}, {}};
  }
  return {};
}

void check_orientations(const DecomposeOptions& options) {
  const int most = options.orient.refinement_starts + 1;
  if (options.orientations < 1 || options.orientations > most) {
    throw UsageError(concat("orientations = ", options.orientations, " is outside its range 1..",
                            most, " (orientation refinement_starts + 1)"));
  }
  if (options.orientations > 1 && options.orientation != OrientationMode::automatic) {
    throw UsageError(concat("trying ", options.orientations,
                            " orientations needs automatic orientation (not none or a given "
                            "rotation)"));
  }
}

// Candidate-set counts (candidate_sets, cut_sets, merged_sets) are 1..64.
void check_set_count(const char* name, int count) {
  if (count < 1 || count > 64) {
    throw UsageError(concat(name, " = ", count, " is outside its range 1..64"));
  }
}

void check_set_and_merge_options(const DecomposeOptions& options) {
  check_set_count("candidate_sets", options.candidate_sets);
  check_set_count("cut_sets", options.cut_sets);
  check_set_count("merged_sets", options.merged_sets);
  if (options.converged_sets < 0 || options.converged_sets > 64) {
    throw UsageError(
        concat("converged_sets = ", options.converged_sets, " is outside its range 0..64"));
  }
  if (options.snap_distances.empty() || options.snap_distances.size() > 8) {
    throw UsageError(
        concat("snap_distances lists ", options.snap_distances.size(), " distances; give 1 to 8"));
  }
  for (double d : options.snap_distances) {
    if (!(d >= 0.0 && d <= 100.0)) {
      throw UsageError(concat("snap distance ", d, " grid spacings is outside [0, 100]"));
    }
  }
  if (!(options.split_below >= 0.0 && options.split_below <= 1.0)) {
    throw UsageError(concat("split_below = ", options.split_below, " is outside [0, 1]"));
  }
}

// The machine's work volume in model units.
std::optional<Vec3> chamber(const DecomposeOptions& options) {
  if (!options.chamber_mm) return std::nullopt;
  return *options.chamber_mm / millimetres_per_unit(options.unit);
}

GrowOptions growth_options(const DecomposeOptions& options, double spacing) {
  GrowOptions grow = options.grow;
  grow.exact.min_step = spacing;
  grow.overhang_degrees = options.field.overhang_degrees;
  grow.chamber = chamber(options);
  return grow;
}

// Clipping work the splitting of small blocks may do, per face of the solid (MergeRules::
// max_split_work): the shared models need 2 to 14 (airplane 4-12, blob 14), so this bounds
// pathological inputs without changing them.
constexpr std::size_t split_work_per_face = 16;

// Merges blocks cut from `solid` where a union is again a valid block; small blocks may be
// split between neighbours.
void merge_cut_blocks(const Mesh& solid, BlocksResult& blocks, const DecomposeOptions& options) {
  const MergeRules rules{{bounding_box(solid), chamber(options)},
                         options.field.overhang_degrees,
                         options.split_below * std::abs(signed_volume(solid)),
                         split_work_per_face * solid.faces.size()};
  blocks.stats.merged = merge_blocks(blocks.blocks, rules, &solid).removed();
}

// The blocks of the regions in `order`, merged unless merging is off, pinched ones freed.
BlocksResult cut_blocks(const Mesh& solid, const std::vector<ResolvedBox>& order,
                        const DecomposeOptions& options) {
  const RegionClipper clipper(solid);
  BlocksResult blocks = build_blocks(solid, clipper, order);
  if (options.merge_blocks) merge_cut_blocks(solid, blocks, options);
  free_pinched_blocks(solid, clipper, blocks);
  return blocks;
}

Mesh to_input_frame(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  return is_identity(rotation) ? mesh : apply_inverse_rotation(mesh, rotation);
}

// Rotating a block back rounds its vertices again. Vertices a few ulps apart (where a box
// wall grazes a vertex or facet of the solid) can land on one point or swap sides, and a face
// whose corner lay a few ulps from its longest edge can fold over, leaving faces without area
// or a self-intersecting surface: a defect of the written file that the milling frame's exact
// mesh does not have. It is mended (mend_rounding_noise); when no mend gives a usable solid,
// only exactly equal vertices are merged.
Mesh block_in_input_frame(const Mesh& block, const Eigen::Matrix3d& rotation) {
  Mesh mesh = to_input_frame(block, rotation);
  if (std::optional<Mesh> mended = mend_rounding_noise(mesh)) return std::move(*mended);
  if (merge_duplicate_vertices(mesh) > 0) {
    remove_degenerate_faces(mesh);
    remove_unreferenced_vertices(mesh);
  }
  return mesh;
}

std::vector<Mesh> input_frame_blocks(const BlocksResult& blocks, const Eigen::Matrix3d& rotation) {
  std::vector<Mesh> meshes(blocks.blocks.size());
  tbb::parallel_for(0, static_cast<int>(meshes.size()), [&](int i) {
    meshes[i] = block_in_input_frame(blocks.blocks[i].mesh, rotation);
  });
  return meshes;
}

std::vector<BlockInput> validation_inputs(const BlocksResult& blocks,
                                          const std::vector<Mesh>& input_frame) {
  std::vector<BlockInput> inputs;
  for (std::size_t i = 0; i < blocks.blocks.size(); ++i) {
    const Block& b = blocks.blocks[i];
    inputs.push_back({input_frame[i], b.direction, concat("block ", i), b.base});
  }
  return inputs;
}

ValidationReport validate_blocks(const Mesh& solid, const BlocksResult& blocks,
                                 const std::vector<Mesh>& input_frame,
                                 const DecomposeOptions& options, const Eigen::Matrix3d& rotation,
                                 WorkCounter* counter = nullptr) {
  ValidateOptions validate = options.validate;
  validate.unit = options.unit;
  validate.angle_tolerance_deg =
      std::max(validate.angle_tolerance_deg, options.field.overhang_degrees);
  return validate_decomposition(solid, validation_inputs(blocks, input_frame), validate, rotation,
                                counter);
}

// The smoothed copy the decomposition is computed on, in the milling frame (paper 4.5).
Mesh smoothed_copy(const Mesh& working, const Mesh* given, const DecomposeOptions& options,
                   const Eigen::Matrix3d& rotation) {
  if (given == nullptr) return taubin_smooth(working, options.smooth);
  if (!same_connectivity(working, *given)) {
    throw InputError(concat(
        "the smoothed mesh has ", given->vertices.size(), " vertices and ", given->faces.size(),
        " faces, the input ", working.vertices.size(), " vertices and ", working.faces.size(),
        " faces", given->faces.size() == working.faces.size() ? " (the faces differ)" : "",
        ": it must be the input with moved vertices (same vertices in the same order, same "
        "faces); give one made from this input, or use --smooth instead"));
  }
  // The input's faces on the given positions: the faces may be listed differently.
  const Mesh smoothed{given->vertices, working.faces};
  return is_identity(rotation) ? smoothed : apply_rotation(smoothed, rotation);
}

// Smoothing can fold a thin part onto itself; the decomposition needs a proper solid.
Mesh usable_smoothed_copy(const Mesh& working, const Mesh* given, const DecomposeOptions& options,
                          const Eigen::Matrix3d& rotation) {
  Mesh smoothed = smoothed_copy(working, given, options, rotation);
  const SolidCheck check = check_solid(smoothed);
  if (!check.usable()) {
    throw InputError("the smoothed mesh is not a usable solid: " + describe_problems(check) +
                     (given != nullptr ? "" : "; use fewer --smooth iterations"));
  }
  return smoothed;
}

void check_smoothing_options(const DecomposeOptions& options) {
  check_options(options.smooth);
  check_options(options.restore);
  if (options.restore_rounds < 1 || options.restore_rounds > 20) {
    throw UsageError(concat("restore_rounds = ", options.restore_rounds, " is outside [1, 20]"));
  }
}

double largest_move(const Mesh& from, const Mesh& to) {
  double most = 0.0;
  for (std::size_t v = 0; v < from.vertices.size(); ++v)
    most = std::max(most, (to.vertices[v] - from.vertices[v]).norm());
  return most;
}

// Marks the regions whose boxes, widened by the largest gap, hold an uncovered sample; false
// when no sample was kept or none lies in a box.
bool blame_uncovered(const CoverageReport& coverage, const std::vector<ResolvedBox>& order,
                     std::vector<char>& failing) {
  bool blamed = false;
  for (const Vec3& p : coverage.uncovered_points) {
    for (std::size_t r = 0; r < order.size(); ++r) {
      const Box& b = order[r].box;
      const Box widened{b.lo.array() - coverage.max_distance, b.hi.array() + coverage.max_distance};
      if (widened.contains(p)) failing[r] = blamed = 1;
    }
  }
  return blamed;
}

// Regions whose restored blocks are worse than the smoothed ones: more blocks cut (a region cut
// into boxes or a new piece; merging is not counted, it may differ on the details) or a
// validation failure of one of their blocks (or of a merged block they are part of). Uncovered
// surface blames the regions whose boxes hold the uncovered samples; another failure of the
// whole decomposition (overlap) blames every region.
std::vector<char> failing_regions(const BlocksResult& restored, const std::vector<int>& reference,
                                  const std::vector<ResolvedBox>& order,
                                  const ValidationReport& report) {
  std::vector<char> failing(reference.size(), 0);
  const std::vector<int>& count = restored.region_blocks;
  for (std::size_t r = 0; r < reference.size(); ++r) failing[r] = count[r] > reference[r];
  for (const Failure& f : report.failures) {
    if (f.kind == FailureKind::uncovered && blame_uncovered(report.coverage, order, failing))
      continue;
    if (f.block < 0) {
      std::fill(failing.begin(), failing.end(), 1);
      break;
    }
    const Block& block = restored.blocks[report.blocks[f.block].input];
    failing[block.order] = 1;
    for (int r : block.merged_orders) failing[r] = 1;
  }
  return failing;
}

struct RestoreContext {
  const Mesh& detailed;  // milling frame
  const Mesh& smoothed;  // milling frame, the input's connectivity
  const Mesh& input;     // input frame
};

// Halves (or, in the last round, zeroes) how far the vertices that can reach a failing
// region may move: those whose motion, widened by a mean edge length (their faces), meets
// the region's box. A vertex of a neighbouring region can put a bump into it.
void pull_back(const std::vector<char>& failing, const RestoreContext& c,
               const std::vector<ResolvedBox>& order, bool last, std::vector<double>& limits) {
  const double edge = mean_edge_length(c.smoothed);
  for (std::size_t v = 0; v < limits.size(); ++v) {
    const Vec3& s = c.smoothed.vertices[v];
    const Vec3& o = c.detailed.vertices[v];
    const Box motion{s.cwiseMin(o).array() - edge, s.cwiseMax(o).array() + edge};
    for (std::size_t r = 0; r < failing.size(); ++r) {
      if (failing[r] && motion.intersects(order[r].box)) {
        limits[v] = last ? 0.0 : 0.5 * limits[v];
        break;
      }
    }
  }
}

// Restores the details, cuts and validates the blocks, and pulls back the regions whose
// blocks fail, for up to restore_rounds rounds; the accepted round replaces the smoothed
// blocks in `d`. Returns a summary for the progress report.
std::string restore_stage(const RestoreContext& c, const DecomposeOptions& options,
                          Decomposition& d) {
  Faithfulness& f = *d.faithfulness;
  f.smoothed_blocks = static_cast<int>(d.blocks.blocks.size());
  f.smoothed_deviation =
      surface_deviation(to_input_frame(c.smoothed, d.rotation), c.input, options.deviation);
  const std::vector<int> reference = d.blocks.region_blocks;
  std::vector<double> limits(c.detailed.vertices.size(), 1.0);
  std::string rounds_note;  // why rounds failed, for the report
  for (f.rounds = 1; f.rounds <= options.restore_rounds; ++f.rounds) {
    RestoreResult restored =
        restore_details(c.detailed, c.smoothed, d.resolve.order, options.restore, limits);
    BlocksResult blocks = cut_blocks(restored.surface, d.resolve.order, options);
    const std::vector<Mesh> frame_blocks = input_frame_blocks(blocks, d.rotation);
    Mesh solid = to_input_frame(restored.surface, d.rotation);
    ValidationReport report = validate_blocks(solid, blocks, frame_blocks, options, d.rotation);
    const std::vector<char> failing = failing_regions(blocks, reference, d.resolve.order, report);
    rounds_note += concat(
        "; round ", f.rounds, ": ", blocks.blocks.size(), " blocks, ", report.failures.size(),
        " failures", report.failures.empty() ? "" : " (" + report.failures[0].message + ")", ", ",
        std::count(failing.begin(), failing.end(), 1), " regions pulled back");
    if (report.valid && std::count(failing.begin(), failing.end(), 1) == 0) {
      f.restored = true;
      f.restore = restored.stats;
      f.deviation = surface_deviation(solid, c.input, options.deviation);
      d.blocks = std::move(blocks);
      d.input_frame_blocks = frame_blocks;
      d.solid = std::move(solid);
      d.validation = std::move(report);
      break;
    }
    pull_back(failing, c, d.resolve.order, f.rounds + 1 == options.restore_rounds, limits);
  }
  if (!f.restored) {
    f.rounds = options.restore_rounds;
    f.deviation = f.smoothed_deviation;
    f.restore.vertices = f.restore.not_fully_restored =
        static_cast<int>(c.detailed.vertices.size());
    return concat("no round gave valid blocks: the ", f.smoothed_blocks,
                  " blocks of the smoothed surface are kept; deviation mean ",
                  f.deviation.mean_relative, ", max ", f.deviation.max_relative, " of the diagonal",
                  rounds_note);
  }
  return concat(d.blocks.blocks.size(), " blocks (", f.smoothed_blocks,
                " on the smoothed surface) in ", f.rounds,
                " rounds; deviation from the input: mean ", f.deviation.mean_relative, ", max ",
                f.deviation.max_relative, " of the diagonal (smoothed: mean ",
                f.smoothed_deviation.mean_relative, ", max ", f.smoothed_deviation.max_relative,
                "); ", 100.0 * f.restore.not_restored_fraction(),
                " % of the vertices not fully restored", f.rounds > 1 ? rounds_note : "");
}

// What every candidate set is grown from (built once per frame).
struct GrowthInputs {
  const Mesh& working;  // the solid decomposed, milling frame
  const std::vector<Vec3>& deep_points;
  // The refined mesh and its obstacles, the same for every seed order: made by the first
  // candidate set's growth, used by all.
  std::optional<GrowthSurface>& surface;
  // Indexes of the surface's mesh that every set's growth, resolve and cut query, made when
  // first needed.
  std::optional<MaterialProbe>& material;
  std::optional<CoverageIndex>& coverage;
  std::optional<RegionClipper>& clipper;
  const FieldSet* fields;  // the paper's growth only
  std::optional<MaterialGrid>& material_grid;
  double spacing;  // grid spacing, model units
};

// After the resolution only the cut needs the surface, its mesh and the clipper: growth's and
// resolve's indexes are released before the cut and the validation, which need memory of their
// own (on a dense mesh the indexes are a third of the peak).
void release_resolve_inputs(const GrowthInputs& in) {
  in.surface->obstacles = {};
  in.surface->neighbours = {};
  in.surface->contacts = {};
  in.coverage.reset();
  in.material.reset();
  in.material_grid.reset();
}

// Stages grow..blocks of one candidate set.
struct CandidateSet {
  std::uint64_t seed = 0;
  Candidates candidates;
  CoverResult cover;
  ResolveResult resolve;
  double snap_distance = 0.0;  // of the resolution kept, model units
  BlocksResult blocks;
  bool cut = false;       // its blocks were cut (as one of the most promising, or on demand)
  int cut_blocks = 0;     // before merging
  bool merged = false;    // merge_fewest merged its blocks
  int freed_blocks = -1;  // pinched blocks cut again (free_pinched_blocks); -1: not yet run
};

double smallest_volume(const BlocksResult& blocks) {
  double smallest = blocks.blocks.empty() ? 0.0 : blocks.blocks.front().volume;
  for (const Block& b : blocks.blocks) smallest = std::min(smallest, b.volume);
  return smallest;
}

// Fewer blocks, then the larger smallest block.
bool fewer_blocks(const CandidateSet& a, const CandidateSet& b) {
  if (a.blocks.blocks.size() != b.blocks.blocks.size())
    return a.blocks.blocks.size() < b.blocks.blocks.size();
  return smallest_volume(a.blocks) > smallest_volume(b.blocks);
}

// Progress messages prefixed with the trial they are about ("orientation 2 of 4: ...");
// unchanged when there is only one.
Progress prefixed(const Progress& progress, const std::string& prefix) {
  if (!progress) return progress;
  return [=](const std::string& stage, const std::string& message, double seconds) {
    progress(stage, message.empty() ? message : prefix + message, seconds);
  };
}

Progress prefixed_progress(const Progress& progress, const std::string& what, std::size_t trial,
                           std::size_t trials) {
  if (trials == 1) return progress;
  return prefixed(progress, concat(what, " ", trial + 1, " of ", trials, ": "));
}

// How few blocks a resolution promises: its boxes, plus the blocks it estimates tiny or narrow
// (those tend to end as extra pieces). Smaller is better.
int promised_blocks(const ResolveResult& resolution) {
  return static_cast<int>(resolution.order.size()) + resolution.stats.poor_blocks;
}

// The snap distances a set is resolved with, model units: resolve.snap.distance when set, else
// snap_distances in grid spacings.
std::vector<double> snap_distances_of(const DecomposeOptions& options, double spacing) {
  if (options.resolve.snap.distance >= 0.0) return {options.resolve.snap.distance};
  std::vector<double> distances;
  for (double d : options.snap_distances) distances.push_back(d * spacing);
  return distances;
}

// Stages grow and cover of candidate set `k`: seed order options.grow.random_seed + k; the
// covering may take `cover_seconds`.
CandidateSet grow_and_cover(const GrowthInputs& in, const DecomposeOptions& options, int k,
                            double cover_seconds, Stages& stages) {
  CandidateSet set;
  set.seed = options.grow.random_seed + static_cast<std::uint64_t>(k);
  GrowOptions grow = growth_options(options, in.spacing);
  grow.random_seed = set.seed;
  stages.run("grow", [&] {
    if (!in.surface) {
      in.surface = prepare_growth(in.working, grow, in.deep_points);
      in.coverage.emplace(in.surface->mesh);
    }
    set.candidates = grow_candidates(*in.surface, grow, in.fields, stages.counter(), &*in.coverage);
    const GrowStats& g = set.candidates.stats;
    return concat(set.candidates.boxes.size(), " candidate boxes from ", g.seeds, " seeds (",
                  g.reseeded_faces, " faces seeded twice), ", g.refined_faces, " faces refined, ",
                  g.shrunk_boxes, " boxes shrunk by the exact check, ", g.cleared_boxes,
                  " moved off ", g.concave_contacts, " touching points");
  });
  if (options.stop_after_boxes) return set;

  stages.run("cover", [&] {
    CoverOptions cover = options.cover;
    cover.time_limit_seconds = cover_seconds;
    cover.tie_break_seconds = std::min(cover.tie_break_seconds, cover.time_limit_seconds);
    set.cover = cover_candidates(set.candidates, cover);
    return concat(set.cover.chosen.size(), " boxes (", to_string(set.cover.status),
                  ", lower bound ", set.cover.lower_bound,
                  set.cover.time_limited ? ", stopped by the time limit)" : ")");
  });
  // Later stages need only the chosen boxes of a set; its per-box face lists and its copy of
  // the shared mesh would make the memory grow with the number of sets.
  set.candidates.covered_faces = {};
  set.candidates.mesh = {};
  return set;
}

// What the resolution a set kept did.
std::string resolve_summary(const CandidateSet& set) {
  const ResolveStats& r = set.resolve.stats;
  return concat(r.snap.snapped, " faces snapped (at ", set.snap_distance, "), ", r.snap.shrunk,
                " overlaps shrunk away, ", r.conflict_edges, " conflicts, ", r.cycles, " cycles, ",
                r.splits, " splits, ", r.reordered, " moved ahead, ", r.merged, " merged, ",
                r.poor_blocks, " poor blocks left");
}

// Stage resolve of candidate sets `first` on: one resolution per set and snap distance (each is
// independent), all in one parallel pass so that both cores stay busy whatever the number of
// snap distances; each set keeps the one promising the fewest blocks, the first listed on ties.
// A set's line shows its share of the pass's time, in proportion to its resolutions' own.
void resolve_sets(std::vector<CandidateSet>& runs, int first_set, const GrowthInputs& in,
                  const DecomposeOptions& options, const std::function<Stages(int)>& set_stages) {
  const Mesh& mesh = in.surface->mesh;  // each set's candidates were grown on it
  if (!in.material) in.material.emplace(mesh);
  const MaterialVolume volume{[&](const Vec3& p) { return in.material_grid->cells_below(p); },
                              in.material_grid->cell_volume()};
  const SizeLimits limits{bounding_box(mesh), growth_options(options, in.spacing).chamber};
  const SnapContext snap{mesh, in.surface->obstacles, limits, *in.coverage};
  const std::vector<double> distances = snap_distances_of(options, in.spacing);
  const int per_set = static_cast<int>(distances.size());
  const int count = static_cast<int>(runs.size()) - first_set;
  std::vector<ResolveResult> resolutions(static_cast<std::size_t>(count) * per_set);
  std::vector<double> seconds(resolutions.size(), 0.0);
  set_stages(first_set).start("resolve");
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(0, static_cast<int>(resolutions.size()), [&](int r) {
    const auto resolution_start = std::chrono::steady_clock::now();
    const CandidateSet& set = runs[first_set + r / per_set];
    std::vector<PlacedBox> placed;
    for (int i : set.cover.chosen)
      placed.push_back({set.candidates.boxes[i].box, set.candidates.boxes[i].direction});
    ResolveOptions resolve = options.resolve.with_grid_defaults(in.spacing);
    resolve.snap.distance = distances[r % per_set];
    resolutions[r] = resolve_overlaps(placed, *in.material, volume, resolve, &snap);
    seconds[r] = seconds_since(resolution_start);
  });
  const double pass = seconds_since(start);
  const double busy = std::max(std::accumulate(seconds.begin(), seconds.end(), 0.0), 1e-12);
  for (int i = 0; i < count; ++i) {
    CandidateSet& set = runs[first_set + i];
    const auto first = resolutions.begin() + i * per_set;
    const auto kept = std::min_element(first, first + per_set, [](const auto& a, const auto& b) {
      return promised_blocks(a) < promised_blocks(b);
    });
    set.resolve = std::move(*kept);
    set.snap_distance = distances[kept - first];
    const auto own = seconds.begin() + i * per_set;
    const double share = pass * std::accumulate(own, own + per_set, 0.0) / busy;
    set_stages(first_set + i).report("resolve", share, resolve_summary(set));
  }
}

// The blocks stage (the cut, not merged) of a resolved candidate set.
void cut_set(CandidateSet& set, const GrowthInputs& in, Stages& stages) {
  stages.run("blocks", [&] {
    set.cut = true;
    if (!in.clipper) in.clipper.emplace(in.surface->mesh);
    set.blocks = build_blocks(in.surface->mesh, *in.clipper, set.resolve.order, stages.counter());
    set.cut_blocks = static_cast<int>(set.blocks.blocks.size());
    const BlocksStats& b = set.blocks.stats;
    return concat(set.blocks.blocks.size(), " blocks cut, ", b.inner_pieces,
                  " inner pieces dropped, ", b.films, " films dropped, ", b.partitioned_regions,
                  " regions partitioned");
  });
}

// Blocks merging left pinched cut again (after merging, which may unite a pinched block with a
// neighbour across the pinch), in every cut set where that has not run yet: the sets are then
// ranked by the blocks they will be validated with.
void free_pinched(std::vector<CandidateSet>& runs, const GrowthInputs& in) {
  for (CandidateSet& set : runs) {
    if (!set.cut || set.freed_blocks >= 0) continue;
    set.freed_blocks = free_pinched_blocks(in.surface->mesh, *in.clipper, set.blocks);
  }
}

// Two resolutions with the same boxes in the same order cut into the same blocks.
bool same_order(const ResolveResult& a, const ResolveResult& b) {
  return std::equal(a.order.begin(), a.order.end(), b.order.begin(), b.order.end(),
                    [](const ResolvedBox& x, const ResolvedBox& y) {
                      return x.direction == y.direction && x.box.lo == y.box.lo &&
                             x.box.hi == y.box.hi;
                    });
}

// Indices of `runs` by promised blocks, then by index.
std::vector<int> by_promise(const std::vector<CandidateSet>& runs) {
  std::vector<int> rank(runs.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) {
    return promised_blocks(runs[a].resolve) < promised_blocks(runs[b].resolve);
  });
  return rank;
}

// For each set, the first set before it resolved into the same order, or -1: seed orders
// often converge on simple shapes, and such a set would cut into the same blocks.
std::vector<int> repeated_resolutions(const std::vector<CandidateSet>& runs) {
  std::vector<int> same_as(runs.size(), -1);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (std::size_t j = 0; j < k && same_as[k] < 0; ++j) {
      if (same_as[j] < 0 && same_order(runs[k].resolve, runs[j].resolve))
        same_as[k] = static_cast<int>(j);
    }
  }
  return same_as;
}

// Whether every set resolved into the boxes of the first, in the same order.
bool resolved_alike(const std::vector<CandidateSet>& runs) {
  const std::vector<int> same_as = repeated_resolutions(runs);
  return std::all_of(same_as.begin() + 1, same_as.end(), [](int first) { return first == 0; });
}

// Resolves the sets grown so far (the first converged_sets); true when they resolved alike,
// and then says that the other sets of `planned` are not grown.
bool first_sets_converged(std::vector<CandidateSet>& runs, int planned, const GrowthInputs& in,
                          const DecomposeOptions& options,
                          const std::function<Stages(int)>& set_stages, const Progress& progress) {
  resolve_sets(runs, 0, in, options, set_stages);
  if (!resolved_alike(runs)) return false;
  const int grown = static_cast<int>(runs.size());
  if (progress) {
    progress("resolve",
             concat("candidate sets 1 to ", grown, " resolved into the same boxes: the other ",
                    planned - grown, " are not grown (converged_sets)"),
             0.0);
  }
  return true;
}

// by_promise without the sets that repeat an earlier one's resolution (which promise as many
// blocks): the next distinct set takes a repeated one's place among those cut.
std::vector<int> distinct_by_promise(const std::vector<CandidateSet>& runs,
                                     const std::vector<int>& same_as) {
  std::vector<int> distinct;
  for (int k : by_promise(runs)) {
    if (same_as[k] < 0) distinct.push_back(k);
  }
  return distinct;
}

// Indices of the cut sets of `runs` by fewer_blocks, then by index.
std::vector<int> cut_by_blocks(const std::vector<CandidateSet>& runs) {
  std::vector<int> rank;
  for (int k = 0; k < static_cast<int>(runs.size()); ++k) {
    if (runs[k].cut) rank.push_back(k);
  }
  std::stable_sort(rank.begin(), rank.end(),
                   [&](int a, int b) { return fewer_blocks(runs[a], runs[b]); });
  return rank;
}

// Merging (exact unions) costs as much as the rest of a candidate set on some models, and the
// sets that cut into the fewest blocks are those that end with the fewest (docs/grow.md): only
// the best `merged_sets` of them are merged.
void merge_fewest(std::vector<CandidateSet>& runs, const Mesh& surface,
                  const DecomposeOptions& options, const std::function<Stages(int)>& set_stages) {
  std::vector<int> rank = cut_by_blocks(runs);
  rank.resize(std::min(rank.size(), static_cast<std::size_t>(options.merged_sets)));
  std::sort(rank.begin(), rank.end());
  for (int k : rank) {
    CandidateSet& set = runs[k];
    set_stages(k).run("merge", [&] {
      const std::size_t cut = set.blocks.blocks.size();
      merge_cut_blocks(surface, set.blocks, options);
      set.merged = true;
      return concat(cut, " -> ", set.blocks.blocks.size(), " blocks (", set.blocks.stats.merged,
                    " removed by merging)");
    });
  }
}

CandidateSetTrial summarise(const CandidateSet& set, const Mesh& solid) {
  CandidateSetTrial trial;
  trial.seed = set.seed;
  trial.candidate_boxes = static_cast<int>(set.candidates.boxes.size());
  trial.chosen_boxes = static_cast<int>(set.cover.chosen.size());
  trial.cover_status = set.cover.status;
  trial.cover_time_limited = set.cover.time_limited;
  trial.promised_blocks = promised_blocks(set.resolve);
  trial.snap_distance = set.snap_distance;
  trial.cut = set.cut;
  trial.cut_blocks = set.cut_blocks;
  trial.merged = set.merged;
  trial.blocks = static_cast<int>(set.blocks.blocks.size());
  trial.smallest_block_relative = smallest_volume(set.blocks) / std::abs(signed_volume(solid));
  return trial;
}

// Makes `set`, grown on `surface`, the decomposition's result (before restoration and
// validation).
void adopt(const CandidateSet& set, const Mesh& surface, const Mesh& solid, Decomposition& d) {
  if (d.faithfulness) {  // restoration starts afresh for each set
    Faithfulness fresh;
    fresh.source = d.faithfulness->source;
    fresh.blunting = d.faithfulness->blunting;
    d.faithfulness = std::move(fresh);
  }
  d.candidates = set.candidates;
  d.candidates.mesh = surface;
  d.cover = set.cover;
  d.chosen = set.cover.chosen;
  d.resolve = set.resolve;
  d.blocks = set.blocks;
  d.input_frame_blocks = input_frame_blocks(d.blocks, d.rotation);
  d.solid = solid;
  d.validation.reset();
}

// Rotating rounds: walls that lay along the axes (a CAD part exported in another frame, turned
// back by the orientation) lean by about 1e-14 degrees, and some then face against every axis
// that sees their neighbours (docs/grow.md). Coordinates within coordinate_snap (a fraction
// of the diagonal, a nanometre on a metre-sized part) of each other along an axis are made
// equal, which makes such walls exactly flat again; kept only when the solid stays usable.
constexpr double coordinate_snap = 1e-12;

Mesh in_milling_frame(const Mesh& input, const Eigen::Matrix3d& rotation) {
  Mesh turned = apply_rotation(input, rotation);
  Mesh snapped = turned;
  if (snap_close_coordinates(snapped, coordinate_snap * bounding_box(turned).diagonal()) == 0)
    return turned;
  return check_solid(snapped).usable() ? snapped : turned;
}

// The copy of the input decomposed instead of it, in the input's frame; mesh nullptr: the
// Taubin-smoothed input when options.smooth asks for it, else the input itself.
struct SmoothedInput {
  const Mesh* mesh = nullptr;
  bool given = false;  // the user's smoothed mesh, or a blunted copy of it
  Blunting blunting;   // rounds > 0: `mesh` is a blunted copy
};

// Faithfulness::source of the copy decomposed.
std::string source_of(const SmoothedInput& smoothed, const DecomposeOptions& options) {
  const bool blunted = smoothed.blunting.rounds > 0;
  if (smoothed.given) return blunted ? "given+blunted" : "given";
  if (options.smooth.iterations > 0) return blunted ? "taubin+blunted" : "taubin";
  return "blunted";
}

// What the smooth stage decomposes instead of the input, for its log line.
std::string smoothing_summary(const SmoothedInput& smoothed, const DecomposeOptions& options) {
  std::vector<std::string> parts;
  if (smoothed.given) parts.emplace_back("smoothed mesh given");
  if (!smoothed.given && options.smooth.iterations > 0)
    parts.push_back(concat(options.smooth.iterations, " Taubin iterations"));
  if (const Blunting& b = smoothed.blunting; b.rounds > 0) {
    parts.push_back(concat("sharp folds blunted (", b.folded_faces, " triangles, ",
                           b.moved_vertices, " vertices, ", b.rounds, " round(s))"));
  }
  return join(parts, ", ");
}

// The pipeline after the orientation stage, in the milling frame given by `rotation`.
Decomposition decompose_in_frame(const Mesh& input, const Orientation& orientation,
                                 const DecomposeOptions& options, const Progress& progress,
                                 WorkCounter* counter, const SmoothedInput& smoothed) {
  Decomposition d;
  d.rotation = orientation.rotation;
  d.objective_after = orientation.objective;
  Stages stages(d, progress, counter);
  Mesh working = is_identity(d.rotation) ? input : in_milling_frame(input, d.rotation);

  // With smoothing, `working` becomes the smoothed copy and `detailed` keeps the details.
  const bool smoothing = smoothed.mesh != nullptr || options.smooth.iterations > 0;
  Mesh detailed;
  if (smoothing) {
    check_smoothing_options(options);
    stages.run("smooth", [&] {
      d.faithfulness.emplace();
      d.faithfulness->source = source_of(smoothed, options);
      d.faithfulness->blunting = smoothed.blunting;
      detailed = std::move(working);
      working = usable_smoothed_copy(detailed, smoothed.mesh, options, d.rotation);
      return concat(smoothing_summary(smoothed, options), ", vertices moved by up to ",
                    largest_move(detailed, working), " model units");
    });
  }

  // The grid, the deep points of a height limit, the material grid that estimates block
  // volumes, and the direction fields when the paper's growth needs them.
  std::optional<FieldSet> fields;
  std::optional<MaterialGrid> material_grid;
  std::vector<Vec3> deep_points;
  double spacing = 0.0;
  stages.run("fields", [&] {
    const Grid grid = make_grid(working, options.field.grid);
    spacing = grid.spacing();
    if (options.grow.method == GrowthMethod::paper) {
      fields = build_fields(working, options.field);
      deep_points = fields->deep_points;
    } else if (options.field.max_height) {
      deep_points =
          find_deep_nodes(working, grid, options.field.max_height->in_model_units(working)).points;
    }
    material_grid.emplace(working, grid);
    const double asked = mean_edge_length(working) * options.field.grid.spacing_scale;
    return concat(grid.cells(), "^3 cells of ", spacing,
                  spacing > asked ? concat(" (", spacing / asked, " x the spacing asked, to fit ",
                                           options.field.grid.max_cells, " cells per axis)")
                                  : std::string(),
                  ", ", deep_points.size(), " deep points");
  });

  // Grow, cover and resolve every candidate set; cut and merge the most promising; the valid
  // one with the fewest blocks wins.
  std::optional<GrowthSurface> surface;
  std::optional<MaterialProbe> material;
  std::optional<CoverageIndex> coverage;
  std::optional<RegionClipper> clipper;
  const GrowthInputs inputs{
      working,       deep_points, surface, material, coverage, clipper, fields ? &*fields : nullptr,
      material_grid, spacing};
  const int sets = options.stop_after_boxes ? 1 : options.candidate_sets;
  const auto set_stages = [&](int k) {
    return Stages(d, prefixed_progress(progress, "candidate set", k, sets), counter);
  };
  std::vector<CandidateSet> runs;
  // The covering's time limit is shared: each set may take an equal part of what the sets
  // before it left, so that the time the easy coverings do not need goes to the hard ones.
  double cover_seconds_left = options.cover.time_limit_seconds;
  const int converged = options.converged_sets;
  int resolved = 0;  // sets resolved so far
  for (int k = 0; k < sets; ++k) {
    if (k == converged && converged > 1) {
      resolved = k;
      if (first_sets_converged(runs, sets, inputs, options, set_stages, progress)) break;
    }
    Stages stages_of_set = set_stages(k);
    const double share = std::max(cover_seconds_left, 0.0) / (sets - k);
    runs.push_back(grow_and_cover(inputs, options, k, std::max(share, 0.01), stages_of_set));
    cover_seconds_left -= runs.back().cover.total_seconds;
    if (options.stop_after_boxes) {
      d.candidates = std::move(runs.back().candidates);
      return d;
    }
  }
  if (resolved < static_cast<int>(runs.size())) {
    resolve_sets(runs, resolved, inputs, options, set_stages);
  }
  release_resolve_inputs(inputs);
  // The cut costs more than growth, cover and resolution together on most models: only the
  // cut_sets sets that promise the fewest blocks are cut, then the merged_sets of them cut into
  // the fewest blocks are merged (docs/grow.md).
  const std::vector<int> same_as = repeated_resolutions(runs);
  const std::vector<int> promise = distinct_by_promise(runs, same_as);
  for (int i = 0; i < std::min(static_cast<int>(promise.size()), options.cut_sets); ++i) {
    Stages stages_of_set = set_stages(promise[i]);
    cut_set(runs[promise[i]], inputs, stages_of_set);
  }
  if (options.merge_blocks) merge_fewest(runs, surface->mesh, options, set_stages);
  free_pinched(runs, inputs);
  const Mesh solid = smoothing ? to_input_frame(working, d.rotation) : input;

  // Validated (after restoration, with smoothing) best first; the first valid one is kept
  // (validity before block count). When no cut set is valid, the others are cut in the order
  // of their promise and validated in turn.
  std::vector<int> rank = cut_by_blocks(runs);
  for (int k : promise) {
    if (!runs[k].cut) rank.push_back(k);
  }
  const int grown = static_cast<int>(runs.size());
  std::vector<char> validated(grown, 0), valid(grown, 0);
  for (int k : rank) {
    if (!runs[k].cut) {
      Stages stages_of_set = set_stages(k);
      cut_set(runs[k], inputs, stages_of_set);
      free_pinched(runs, inputs);
    }
    const int freed = runs[k].freed_blocks;
    adopt(runs[k], surface->mesh, solid, d);
    d.chosen_candidate_set = k;
    // With smoothing, the blocks of the smoothed surface are validated first: restoration only
    // moves the surface back towards the input where the blocks stay valid, and falls back on
    // these blocks, so it is run for valid ones only (on a blunted surface whose blocks fail,
    // every set's rounds would fail too, at several validations each).
    const auto validate = [&](const char* which) {
      d.validation =
          validate_blocks(d.solid, d.blocks, d.input_frame_blocks, options, d.rotation, counter);
      return concat(d.validation->valid ? "valid" : "INVALID", ": ", d.validation->block_count,
                    " blocks, ", d.validation->failures.size(), " failures", which,
                    sets > 1 ? concat(" (candidate set ", k + 1, ")") : "",
                    freed > 0 ? concat("; ", freed, " pinched block(s) cut again") : "");
    };
    stages.run("validate", [&] { return validate(smoothing ? " of the smoothed surface" : ""); });
    if (smoothing && d.validation->valid) {
      // A restored round replaces the blocks and their (valid) validation.
      stages.run("restore", [&] { return restore_stage({detailed, working, input}, options, d); });
    }
    validated[k] = 1;
    valid[k] = d.validation->valid ? 1 : 0;
    if (d.validation->valid) break;
  }
  for (int k = 0; k < grown; ++k) {
    d.candidate_set_trials.push_back(summarise(runs[k], solid));
    d.candidate_set_trials[k].validated = validated[k] != 0;
    d.candidate_set_trials[k].valid = valid[k] != 0;
    d.candidate_set_trials[k].same_as = same_as[k];
  }
  return d;
}

// The vertices of `mesh` (input frame) around the faces whose bounding boxes (milling frame)
// growth named, and `rings` rings around them. The boxes are matched in the milling frame: the
// centre of a thin, slanted triangle's box lies off the triangle, and once turned back into the
// input's frame, outside the triangle's box there.
std::vector<char> vertices_around(const Mesh& mesh, const std::vector<Box>& face_boxes,
                                  const Eigen::Matrix3d& rotation, int rings) {
  std::vector<Vec3> centres;
  centres.reserve(face_boxes.size());
  for (const Box& b : face_boxes) centres.push_back(b.center());
  const Mesh turned = is_identity(rotation) ? mesh : apply_rotation(mesh, rotation);
  return vertices_near(turned, centres, 1e-9 * bounding_box_diagonal(turned), rings);
}

// What blunting starts from, in the input's frame: the smoothed copy given, the Taubin-smoothed
// input when smoothing is asked for, else the input.
Mesh blunting_start(const Mesh& input, const Mesh* smoothed_input,
                    const DecomposeOptions& options) {
  if (smoothed_input != nullptr) return *smoothed_input;
  if (options.smooth.iterations > 0) return taubin_smooth(input, options.smooth);
  return input;
}

int moved_vertices(const Mesh& from, const Mesh& to) {
  int moved = 0;
  for (std::size_t v = 0; v < from.vertices.size(); ++v)
    moved += to.vertices[v] != from.vertices[v] ? 1 : 0;
  return moved;
}

// The refusal of a fold, with what blunting tried when it ran.
UnseedableFacesError refusal(const UnseedableFacesError& first, const Blunting& blunting,
                             const std::string& why) {
  if (blunting.rounds == 0 && why.empty()) return first;
  return {concat(first.what(), "; blunting the folds (", blunting.rounds, " round(s), ",
                 blunting.moved_vertices, " vertices moved by up to ", blunting.largest_move,
                 " model units) did not help", why),
          first.face_boxes(), first.leaning()};
}

// The pipeline in one frame. No strict block can hold a sharp fold no axis sees both sides of
// (smooth/blunt.hpp): with options.blunt.rounds > 0 the vertices around the faces no box covers
// are smoothed, more each round, and the pipeline runs on that copy, restoring the
// details where the blocks allow. Blunting stops after options.blunt.rounds rounds, when the
// blunted surface would cross itself, or at once when all the faces are walls that rounding
// tilted (an overhang of 1e-6 degrees holds those); the first refusal is then thrown, saying
// what blunting did.
Decomposition blunt_folds_in_frame(const Mesh& input, const Orientation& orientation,
                                   const DecomposeOptions& options, const Progress& progress,
                                   WorkCounter* counter, const Mesh* smoothed_input) {
  check_options(options.blunt);
  SmoothedInput smoothed{smoothed_input, smoothed_input != nullptr, {}};
  std::optional<Mesh> start, blunted;
  std::optional<UnseedableFacesError> first;
  for (int round = 0;; ++round) {
    try {
      return decompose_in_frame(input, orientation, options, progress, counter, smoothed);
    } catch (const UnseedableFacesError& error) {
      const int folded = static_cast<int>(error.face_boxes().size());
      if (!first) first = error;
      if (round == options.blunt.rounds || error.leaning() == folded) {
        throw refusal(*first, smoothed.blunting, "");
      }
      if (!start) start = blunting_start(input, smoothed_input, options);
      const Mesh& from = blunted ? *blunted : *start;
      const std::vector<char> moving = vertices_around(
          from, error.face_boxes(), orientation.rotation, blunt_rings(options.blunt, round));
      Mesh next = blunt(from, moving, blunt_steps(options.blunt, round));
      smoothed.blunting.rounds = round + 1;
      if (round == 0) smoothed.blunting.folded_faces = folded;
      smoothed.blunting.moved_vertices = moved_vertices(*start, next);
      smoothed.blunting.largest_move = largest_move(*start, next);
      if (!check_solid(next).usable()) {
        throw refusal(*first, smoothed.blunting, ": it made the surface cross itself");
      }
      if (progress) {
        progress("smooth",
                 concat(folded, " triangle(s) no valid box covers (sharp folds): ",
                        std::count(moving.begin(), moving.end(), 1),
                        " vertices around them blunted, round ", round + 1),
                 0.0);
      }
      blunted = std::move(next);
      smoothed.mesh = &*blunted;
    }
  }
}

// Whether smoothing the whole surface may hold the folds blunting alone left: the surface is
// the input as it is (nothing smoothed, none given), blunting ran, smoothing counts are given, and
// the faces named are not all walls that rounding tilted.
bool smoothing_may_help(const UnseedableFacesError& refused, const DecomposeOptions& options,
                        const Mesh* smoothed_input) {
  return smoothed_input == nullptr && options.smooth.iterations == 0 && options.blunt.rounds > 0 &&
         !options.blunt.smooth_iterations.empty() &&
         refused.leaning() < static_cast<int>(refused.face_boxes().size());
}

// Whether retriangulating the surface (splitting the triangles around the folds, or remeshing
// it; `count` is the option's levels or iterations) may let blunting hold them: blunting is
// asked for and may retriangulate, the surface is not one the user gave (its connectivity is the
// input's), and the faces named are not all walls that rounding tilted.
bool retriangulating_may_help(const UnseedableFacesError& refused, const DecomposeOptions& options,
                              const Mesh* smoothed_input, int count) {
  return smoothed_input == nullptr && options.blunt.rounds > 0 && count > 0 &&
         refused.leaning() < static_cast<int>(refused.face_boxes().size());
}

// Whether the blocks of a retriangulated and blunted surface stay within `within` (fraction of
// the diagonal) of the input; says so when they do not.
bool close_enough(const Decomposition& d, double within, const char* surface,
                  const Progress& progress) {
  const double deviation = d.faithfulness->deviation.max_relative;
  if (deviation <= within) return true;
  if (progress) {
    progress("smooth",
             concat("the blocks of the ", surface, " surface deviate from the input by ", deviation,
                    " of the diagonal, over ", within, ": not kept"),
             0.0);
  }
  return false;
}

// `mesh` with the triangles around the faces growth named (bounding boxes in the milling frame)
// and a ring of faces beyond them split 1-to-4, `levels` times around the same places: the same
// solid over finer triangles there.
Mesh refined_around(const Mesh& mesh, const std::vector<Box>& face_boxes,
                    const Eigen::Matrix3d& rotation, int levels) {
  Mesh refined = mesh;
  for (int level = 0; level < levels; ++level) {
    const std::vector<char> near = vertices_around(refined, face_boxes, rotation, 1);
    std::vector<int> selected;
    for (int f = 0; f < static_cast<int>(refined.faces.size()); ++f) {
      const Triangle& t = refined.faces[f];
      if (near[t[0]] != 0 || near[t[1]] != 0 || near[t[2]] != 0) selected.push_back(f);
    }
    refined = refine_faces(refined, selected).mesh;
  }
  return refined;
}

// The largest distance of the blocks' surface from the input, fraction of the diagonal (0 for
// blocks of the input as it is).
double deviation_of(const Decomposition& d) {
  return d.faithfulness ? d.faithfulness->deviation.max_relative : 0.0;
}

// Blunting again after the whole surface is smoothed by each count of
// options.blunt.smooth_iterations in turn, as --smooth would: the first result within `within`
// of the diagonal from the input, else the closest; nothing when none holds the folds.
// `folded_faces`: the faces no box covered in the input.
std::optional<Decomposition> smoothed_then_blunted(const Mesh& input, int folded_faces,
                                                   const Orientation& orientation,
                                                   const DecomposeOptions& options,
                                                   const Progress& progress, WorkCounter* counter,
                                                   double within) {
  std::optional<Decomposition> closest;
  for (const int iterations : options.blunt.smooth_iterations) {
    DecomposeOptions smoothing = options;
    smoothing.smooth.iterations = iterations;
    if (progress) {
      progress("smooth",
               concat("blunting alone did not round the folds: the whole surface smoothed by ",
                      iterations, " Taubin iterations first"),
               0.0);
    }
    try {
      Decomposition d =
          blunt_folds_in_frame(input, orientation, smoothing, progress, counter, nullptr);
      d.faithfulness->blunting.smooth_iterations = iterations;
      d.faithfulness->blunting.folded_faces = folded_faces;
      if (deviation_of(d) <= within) return d;
      if (!closest || deviation_of(d) < deviation_of(*closest)) closest = std::move(d);
    } catch (const InputError&) {  // folds left, or the smoothed surface crosses itself
      continue;
    }
  }
  return closest;
}

// Blunting `surface`, the input retriangulated, for options.blunt.refined_rounds rounds; nothing
// when folds are left, or the blunted surface crosses itself.
std::optional<Decomposition> blunted_over_refined_rounds(const Mesh& surface,
                                                         const Orientation& orientation,
                                                         const DecomposeOptions& options,
                                                         const Progress& progress,
                                                         WorkCounter* counter) {
  DecomposeOptions finer = options;
  finer.blunt.rounds = options.blunt.refined_rounds;
  try {
    return blunt_folds_in_frame(surface, orientation, finer, progress, counter, nullptr);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// Blunting again, for options.blunt.refined_rounds rounds, after the triangles around the folds
// are split (refined_around); nothing when that does not hold them either, or not within
// `within` of the diagonal from the input.
std::optional<Decomposition> refined_then_blunted(const Mesh& input, const std::vector<Box>& folds,
                                                  const Orientation& orientation,
                                                  const DecomposeOptions& options, double within,
                                                  const Progress& progress, WorkCounter* counter) {
  const Mesh refined =
      refined_around(input, folds, orientation.rotation, options.blunt.refine_levels);
  const int added = static_cast<int>(refined.faces.size() - input.faces.size());
  if (progress) {
    progress("smooth",
             concat("blunting did not round the folds: the triangles around them split 1-to-4 ",
                    options.blunt.refine_levels, " times first (", added, " triangles more)"),
             0.0);
  }
  std::optional<Decomposition> d =
      blunted_over_refined_rounds(refined, orientation, options, progress, counter);
  if (!d) return std::nullopt;
  if (!d->faithfulness) {  // the finer triangles alone hold the folds: the input's own solid
    if (progress) progress("smooth", "the split triangles hold the folds: nothing blunted", 0.0);
    return d;
  }
  if (!close_enough(*d, within, "split and blunted", progress)) return std::nullopt;
  d->faithfulness->blunting.refined_faces = added;
  d->faithfulness->blunting.folded_faces = static_cast<int>(folds.size());
  return d;
}

// The record of a remeshed surface decomposed as it is (no fold left to blunt, nothing to
// restore).
Faithfulness remeshed_as_it_is(const Decomposition& d) {
  Faithfulness f;
  f.source = "remeshed";
  f.smoothed_blocks = static_cast<int>(d.blocks.blocks.size());
  f.restored = true;
  return f;
}

// Blunting again, for options.blunt.refined_rounds rounds, on the input remeshed isotropically
// (a scan crumpled at the scale of its triangles), the deviation measured from the input itself;
// nothing when that does not hold the folds, the remeshed surface is no usable solid, or its
// blocks deviate more than `within` of the diagonal.
std::optional<Decomposition> remeshed_then_blunted(const Mesh& input, const std::vector<Box>& folds,
                                                   const Orientation& orientation,
                                                   const DecomposeOptions& options, double within,
                                                   const Progress& progress, WorkCounter* counter) {
  RemeshOptions remeshing;
  remeshing.iterations = options.blunt.remesh_iterations;
  const Mesh remeshed = remesh_isotropic(input, remeshing);
  const bool usable = check_solid(remeshed).usable();
  if (progress) {
    progress("smooth",
             concat("blunting did not round the folds: the surface remeshed isotropically first (",
                    remeshed.faces.size(), " triangles, the input's ", input.faces.size(), ")",
                    usable ? "" : ", which is no usable solid: not kept"),
             0.0);
  }
  if (!usable) return std::nullopt;
  std::optional<Decomposition> d =
      blunted_over_refined_rounds(remeshed, orientation, options, progress, counter);
  if (!d) return std::nullopt;
  if (d->faithfulness) {
    d->faithfulness->source = "remeshed+" + d->faithfulness->source;
  } else {
    d->faithfulness = remeshed_as_it_is(*d);
  }
  // Both measured from the input itself, not from the remeshed surface.
  d->faithfulness->deviation = surface_deviation(d->solid, input, options.deviation);
  if (!close_enough(*d, within, "remeshed and blunted", progress)) return std::nullopt;
  d->faithfulness->smoothed_deviation =
      surface_deviation(to_input_frame(d->candidates.mesh, d->rotation), input, options.deviation);
  d->faithfulness->blunting.remeshed_faces = static_cast<int>(remeshed.faces.size());
  d->faithfulness->blunting.folded_faces = static_cast<int>(folds.size());
  return d;
}

// How far blunting may change a frame's triangles: not at all, by splitting those around the
// folds, or by remeshing the whole surface (which comes after the split was tried and failed).
enum class Retriangulation { none, split, remesh };

bool valid(const Decomposition& d) {
  return d.validation && d.validation->valid;
}

// Whether blocks stand for a surface that blunting (and the smoothing or retriangulating that
// came with it) moved `deviation` (fraction of the diagonal) from the input, farther than
// options.blunt.refined_max_deviation, on an input nobody asked to smooth (a surface the user
// smoothed deviates as they chose): closer blocks are looked for, and these kept only when none
// are found.
bool too_far(bool blunted, double deviation, const DecomposeOptions& options,
             const Mesh* smoothed_input) {
  return blunted && smoothed_input == nullptr && options.smooth.iterations == 0 &&
         deviation > options.blunt.refined_max_deviation;
}

bool far_from_input(const Decomposition& d, const DecomposeOptions& options,
                    const Mesh* smoothed_input) {
  return too_far(d.faithfulness && d.faithfulness->blunting.applied(), deviation_of(d), options,
                 smoothed_input);
}

// The blocks of a frame whose folds blunting did not hold: after smoothing the whole surface,
// then, as `retriangulation` allows, after splitting the triangles around the folds, or after
// remeshing the whole surface; throws the refusal, saying what was tried (in this pass or, the
// split, in the one before), when nothing helps. With `refused_before`, `refused` is the
// frame's refusal in the pass before, which says what blunting, smoothing and the split tried
// then: those are not tried again.
Decomposition unblunted_folds_held(const Mesh& input, const UnseedableFacesError& refused,
                                   bool refused_before, const Orientation& orientation,
                                   const DecomposeOptions& options, Retriangulation retriangulation,
                                   const Progress& progress, WorkCounter* counter,
                                   const Mesh* smoothed_input) {
  const std::vector<Box>& folds = refused.face_boxes();
  std::vector<std::string> tried;
  if (!refused_before && smoothing_may_help(refused, options, smoothed_input)) {
    if (auto d = smoothed_then_blunted(input, static_cast<int>(folds.size()), orientation, options,
                                       progress, counter, std::numeric_limits<double>::infinity()))
      return std::move(*d);
    std::vector<std::string> counts;
    for (const int iterations : options.blunt.smooth_iterations)
      counts.push_back(std::to_string(iterations));
    tried.push_back(concat("nor after smoothing the whole surface by ", join(counts, " or "),
                           " Taubin iterations first"));
  }
  const bool split_now = retriangulation == Retriangulation::split;
  if ((split_now || (retriangulation == Retriangulation::remesh && !refused_before)) &&
      retriangulating_may_help(refused, options, smoothed_input, options.blunt.refine_levels)) {
    if (split_now) {
      if (auto d = refined_then_blunted(input, folds, orientation, options,
                                        options.blunt.refined_max_deviation, progress, counter))
        return std::move(*d);
    }
    tried.push_back(concat("nor after splitting the triangles around them 1-to-4 ",
                           options.blunt.refine_levels, " times first"));
  }
  if (retriangulation == Retriangulation::remesh &&
      retriangulating_may_help(refused, options, smoothed_input, options.blunt.remesh_iterations)) {
    if (auto d = remeshed_then_blunted(input, folds, orientation, options,
                                       options.blunt.refined_max_deviation, progress, counter))
      return std::move(*d);
    tried.emplace_back("nor after remeshing the surface isotropically first");
  }
  if (tried.empty()) throw refused;
  throw UnseedableFacesError(concat(refused.what(), "; ", join(tried, "; ")), refused.face_boxes(),
                             refused.leaning());
}

DecomposeOptions without_blunting(const DecomposeOptions& options) {
  DecomposeOptions unblunted = options;
  unblunted.blunt.rounds = 0;
  return unblunted;
}

// The pipeline in one frame on the input with the triangles around `folds` (the faces no box
// covered) split 1-to-4 options.blunt.refine_levels times, nothing blunted: the same solid over
// finer triangles, which sometimes hold a fold the input's do not (a crease between parts of a
// union); throws UnseedableFacesError when they do not.
Decomposition split_as_is(const Mesh& input, const std::vector<Box>& folds,
                          const Orientation& orientation, const DecomposeOptions& options,
                          const Progress& progress, WorkCounter* counter) {
  const Mesh refined =
      refined_around(input, folds, orientation.rotation, options.blunt.refine_levels);
  if (progress) {
    progress("smooth",
             concat(folds.size(),
                    " triangle(s) no valid box covers: the triangles around them "
                    "split 1-to-4 ",
                    options.blunt.refine_levels, " times, nothing blunted (",
                    refined.faces.size() - input.faces.size(), " triangles more)"),
             0.0);
  }
  return decompose_in_frame(refined, orientation, without_blunting(options), progress, counter,
                            SmoothedInput{});
}

// Says that blunted blocks deviate from the input by `deviation` (fraction of the diagonal), too
// far, and that closer ones are looked for (by `how`).
void report_far(double deviation, const DecomposeOptions& options, const char* how,
                const Progress& progress) {
  if (!progress) return;
  progress("smooth",
           concat("the blunted blocks deviate from the input by ", deviation,
                  " of the diagonal, over ", options.blunt.refined_max_deviation, ": ", how),
           0.0);
}

// The pipeline in one frame, blunting its folds; when blunting alone does not hold them,
// unblunted_folds_held. Blocks of blunting alone that deviate too far (far_from_input) give way
// to those of the surface smoothed first when these are closer. `refused_before`: the frame's
// refusal in the pass before, when it had one (blunting and smoothing then give the same again:
// straight to the retriangulation).
Decomposition decompose_blunting_folds(const Mesh& input, const Orientation& orientation,
                                       const DecomposeOptions& options,
                                       Retriangulation retriangulation, const Progress& progress,
                                       WorkCounter* counter, const Mesh* smoothed_input,
                                       const UnseedableFacesError* refused_before) {
  if (refused_before) {
    return unblunted_folds_held(input, *refused_before, true, orientation, options, retriangulation,
                                progress, counter, smoothed_input);
  }
  std::optional<Decomposition> blunted;
  try {
    blunted = blunt_folds_in_frame(input, orientation, options, progress, counter, smoothed_input);
  } catch (const UnseedableFacesError& refused) {
    return unblunted_folds_held(input, refused, false, orientation, options, retriangulation,
                                progress, counter, smoothed_input);
  }
  if (!far_from_input(*blunted, options, smoothed_input) ||
      options.blunt.smooth_iterations.empty()) {
    return std::move(*blunted);
  }
  report_far(deviation_of(*blunted), options, "the whole surface smoothed first", progress);
  std::optional<Decomposition> smoothed =
      smoothed_then_blunted(input, blunted->faithfulness->blunting.folded_faces, orientation,
                            options, progress, counter, options.blunt.refined_max_deviation);
  if (smoothed && valid(*smoothed) >= valid(*blunted) &&
      deviation_of(*smoothed) < deviation_of(*blunted)) {
    return std::move(*smoothed);
  }
  return std::move(*blunted);
}

// Closer blocks for a frame whose blunted blocks deviate from the input by `deviation` (fraction
// of the diagonal), too far (far_from_input): blunting after splitting the triangles around
// `folds` (the faces no box covered in the input), or after remeshing the whole surface, as
// `retriangulation` says; nothing when that does not hold the folds closer.
std::optional<Decomposition> retriangulated_closer(const Mesh& input, const std::vector<Box>& folds,
                                                   double deviation, const Orientation& orientation,
                                                   const DecomposeOptions& options,
                                                   Retriangulation retriangulation,
                                                   const Progress& progress, WorkCounter* counter) {
  if (retriangulation == Retriangulation::split && options.blunt.refine_levels > 0) {
    return refined_then_blunted(input, folds, orientation, options, deviation, progress, counter);
  }
  if (retriangulation == Retriangulation::remesh && options.blunt.remesh_iterations > 0) {
    return remeshed_then_blunted(input, folds, orientation, options, deviation, progress, counter);
  }
  return std::nullopt;
}

OrientationTrial summarise(const Orientation& orientation, const Decomposition& d, double seconds) {
  OrientationTrial trial;
  trial.rotation = orientation.rotation;
  trial.objective = orientation.objective;
  trial.completed = true;
  trial.valid = valid(d);
  trial.blunted = d.faithfulness && d.faithfulness->blunting.applied();
  trial.deviation = trial.blunted ? deviation_of(d) : 0.0;
  trial.blocks = static_cast<int>(d.blocks.blocks.size());
  if (d.validation) trial.smallest_block_relative = d.validation->smallest_block_relative;
  trial.seconds = seconds;
  return trial;
}

// An orientation whose pipeline threw `error`.
OrientationTrial failed(const Orientation& orientation, bool fallback, double seconds,
                        const std::string& error) {
  OrientationTrial trial;
  trial.rotation = orientation.rotation;
  trial.objective = orientation.objective;
  trial.fallback = fallback;
  trial.seconds = seconds;
  trial.error = error;
  return trial;
}

// Adds each stage's time to the stage of the same name in `total` (appended when new).
void add_timings(std::vector<StageTiming>& total, const std::vector<StageTiming>& more) {
  for (const StageTiming& t : more) {
    const auto same = std::find_if(total.begin(), total.end(),
                                   [&](const StageTiming& s) { return s.stage == t.stage; });
    if (same == total.end()) {
      total.push_back(t);
    } else {
      same->seconds += t.seconds;
    }
  }
}

// Where a frame stands after a pass of the orientation search.
struct FrameState {
  bool folded = false;     // it stopped at a sharp fold
  bool far = false;        // its blunted blocks deviate too far from the input (far_from_input)
  std::vector<Box> folds;  // the faces no box covered in the input, once it stopped at a fold
  double deviation = 0.0;  // of its blocks from the input, fraction of the diagonal, when far
  // Its refusal in the last pass that blunted it, saying what that pass tried.
  std::optional<UnseedableFacesError> refusal;
  // Whether a later pass runs it again.
  [[nodiscard]] bool open() const { return folded || far; }
};

// Runs the pipeline for orientations and keeps the best result (`better`), each trial and the
// error to report when none completes.
class OrientationSearch {
 public:
  OrientationSearch(const Mesh& input, const DecomposeOptions& options, WorkCounter* counter,
                    const Mesh* smoothed_input, std::vector<StageTiming> timings)
      : input_(input),
        options_(options),
        counter_(counter),
        smoothed_input_(smoothed_input),
        timings_(std::move(timings)) {}

  // Every orientation given, in order; with `before`, only those it leaves open. Returns where
  // each stands.
  std::vector<FrameState> run_all(const std::vector<Orientation>& orientations,
                                  const DecomposeOptions& options, const Progress& progress,
                                  const std::vector<FrameState>& before = {}) {
    std::vector<FrameState> after = before;
    after.resize(orientations.size());
    for (std::size_t i = 0; i < orientations.size(); ++i) {
      if (!before.empty() && !before[i].open()) continue;
      after[i] =
          run(orientations[i], options,
              prefixed_progress(progress, "orientation", i, orientations.size()), false, after[i]);
    }
    return after;
  }

  // The fallbacks, in order, until one gives a valid result close to the input; with `before`,
  // only those it leaves open. Returns where each stands.
  std::vector<FrameState> run_until_close(const std::vector<Orientation>& fallbacks,
                                          const DecomposeOptions& options, const Progress& progress,
                                          const std::vector<FrameState>& before = {}) {
    std::vector<FrameState> after = before;
    after.resize(fallbacks.size());
    for (std::size_t i = 0; i < fallbacks.size() && !found_close(); ++i) {
      if (!before.empty() && !before[i].open()) continue;
      const bool input_frame = is_identity(fallbacks[i].rotation);
      after[i] =
          run(fallbacks[i], options,
              prefixed(progress, concat("fallback orientation ", i + 1, " of ", fallbacks.size(),
                                        input_frame ? " (input frame)" : "", ": ")),
              true, after[i]);
    }
    return after;
  }

  // Whether the best result so far is valid and not too far from the input.
  [[nodiscard]] bool found_close() const {
    return best_ && trials_[best_->chosen_trial].valid && !far(trials_[best_->chosen_trial]);
  }

  // The next error recorded, if any, is the one reported instead of the first so far.
  void report_next_error() { replace_error_ = true; }

  // What the runs from now on may do to a folded frame's triangles.
  void allow(Retriangulation retriangulation) { retriangulation_ = retriangulation; }

  // Whether the runs from now on only split the triangles around a folded frame's folds, and
  // blunt nothing (split_as_is).
  void split_alone(bool on) { split_alone_ = on; }

  Decomposition result(double objective_before) && {
    if (!best_) std::rethrow_exception(first_error_);
    best_->objective_before = objective_before;
    best_->timings = std::move(timings_);
    best_->orientation_trials = std::move(trials_);
    return std::move(*best_);
  }

 private:
  [[nodiscard]] bool far(const OrientationTrial& t) const {
    return too_far(t.blunted, t.deviation, options_, smoothed_input_);
  }

  // Valid beats invalid; then blocks close to the input beat those too far from it, and of
  // those too far the closer wins; then blocks of the input as it is beat blocks of a blunted
  // copy; then fewer blocks; then the larger smallest block.
  [[nodiscard]] bool better(const OrientationTrial& a, const OrientationTrial& b) const {
    if (a.valid != b.valid) return a.valid;
    if (!a.valid) return false;
    if (far(a) != far(b)) return far(b);
    if (far(a)) return a.deviation < b.deviation;
    if (a.blunted != b.blunted) return b.blunted;
    if (a.blocks != b.blocks) return a.blocks < b.blocks;
    return a.smallest_block_relative > b.smallest_block_relative;
  }

  // A frame's next run: the pipeline blunting its folds as this pass allows, or, for a frame
  // whose blunted blocks deviate too far, closer blocks of its retriangulated surface.
  FrameState run(const Orientation& orientation, const DecomposeOptions& options,
                 const Progress& progress, bool fallback, const FrameState& before) {
    const auto start = std::chrono::steady_clock::now();
    FrameState after = before;
    try {
      std::optional<Decomposition> d;
      if (before.far) {
        report_far(before.deviation, options, "the surface retriangulated first", progress);
        d = retriangulated_closer(input_, before.folds, before.deviation, orientation, options,
                                  retriangulation_, progress, counter_);
        if (!d) return after;
      } else if (split_alone_) {
        d = split_as_is(input_, before.folds, orientation, options, progress, counter_);
      } else {
        d = decompose_blunting_folds(input_, orientation, options, retriangulation_, progress,
                                     counter_, smoothed_input_,
                                     before.refusal ? &*before.refusal : nullptr);
      }
      keep(orientation, std::move(*d), fallback, seconds_since(start));
      after.folded = split_alone_ && !trials_.back().valid;  // blunting may still give valid ones
      after.far = far(trials_.back());
      after.deviation = trials_.back().deviation;
    } catch (const UnseedableFacesError& error) {
      record(orientation, fallback, seconds_since(start), error.what());
      if (!before.far) after.folded = true;
      if (after.folds.empty()) after.folds = error.face_boxes();  // the input's own, first
      if (options.blunt.rounds > 0 && !split_alone_) after.refusal = error;  // after blunting
    } catch (const InputError& error) {
      record(orientation, fallback, seconds_since(start), error.what());
    } catch (const SolverError& error) {
      record(orientation, fallback, seconds_since(start), error.what());
    }
    return after;
  }

  void keep(const Orientation& orientation, Decomposition d, bool fallback, double seconds) {
    trials_.push_back(summarise(orientation, d, seconds));
    trials_.back().fallback = fallback;
    add_timings(timings_, d.timings);
    if (!best_ || better(trials_.back(), trials_[best_->chosen_trial])) {
      best_ = std::move(d);
      best_->chosen_trial = static_cast<int>(trials_.size()) - 1;
    }
  }

  void record(const Orientation& orientation, bool fallback, double seconds, const char* what) {
    if (!first_error_ || replace_error_) first_error_ = std::current_exception();
    replace_error_ = false;
    trials_.push_back(failed(orientation, fallback, seconds, what));
  }

  const Mesh& input_;
  const DecomposeOptions& options_;
  WorkCounter* counter_;
  const Mesh* smoothed_input_;
  std::vector<StageTiming> timings_;
  std::optional<Decomposition> best_;
  std::vector<OrientationTrial> trials_;
  std::exception_ptr first_error_;
  bool replace_error_ = false;
  Retriangulation retriangulation_ = Retriangulation::none;
  bool split_alone_ = false;
};

// Whether splitting the triangles around the folds, nothing blunted, is tried before blunting:
// blunting and the split are allowed, and the surface decomposed is the input's own.
bool splitting_may_hold_folds(const DecomposeOptions& options, const Mesh* smoothed_input) {
  return options.blunt.rounds > 0 && options.blunt.refine_levels > 0 && smoothed_input == nullptr &&
         options.smooth.iterations == 0;
}

Decomposition decompose_as_asked(const Mesh& input, const DecomposeOptions& options,
                                 const Progress& progress, WorkCounter* counter,
                                 const Mesh* smoothed_input) {
  check_orientations(options);
  check_set_and_merge_options(options);
  check_options(options.blunt);  // before any orientation runs without blunting
  Decomposition orient_record;
  OrientationPlan plan;
  Stages(orient_record, progress, counter).run("orient", [&] {
    orient_record.objective_before = alignment_objective(input, Eigen::Matrix3d::Identity());
    plan = plan_orientations(input, options);
    if (options.stop_after_boxes) {  // boxes are not validated: nothing to fall back from
      plan.tried.resize(1);
      plan.fallbacks.clear();
    }
    const std::vector<Orientation>& tried = plan.tried;
    return concat("objective ", orient_record.objective_before, " -> ", tried.front().objective,
                  is_identity(tried.front().rotation) ? " (input frame kept)" : "",
                  tried.size() > 1 ? concat(", ", tried.size(), " orientations to try") : "");
  });

  // Blunting moves the input's vertices, and the objective knows nothing of sharp folds: a
  // frame it ranks lower may see both sides of a crease the best cannot (two parts meeting at
  // an angle). So the input as it is comes first, in every orientation planned, then in the
  // fallbacks until one is valid (a frame that needs blunting fails at once, in growth); then
  // the frames that stopped at a fold with the triangles around it split, the same solid, which
  // fails as fast; only when none is valid are those frames tried again, blunting it; only
  // when blunting holds it in none of them, or only with blocks too far from the input
  // (far_from_input), are its triangles split first (the slowest); and only when that holds it
  // close enough in none is the surface remeshed first (it changes the input's triangles
  // everywhere, and rounds a CAD part's edges into many facets). Blocks too far from the input
  // are kept only when no pass finds closer ones, the closest then.
  OrientationSearch search(input, options, counter, smoothed_input, orient_record.timings);
  const DecomposeOptions unblunted = without_blunting(options);
  std::vector<FrameState> tried = search.run_all(plan.tried, unblunted, progress);
  std::vector<FrameState> fallbacks = search.run_until_close(plan.fallbacks, unblunted, progress);
  if (!search.found_close() && splitting_may_hold_folds(options, smoothed_input)) {
    search.split_alone(true);
    tried = search.run_all(plan.tried, options, progress, tried);
    fallbacks = search.run_until_close(plan.fallbacks, options, progress, fallbacks);
    search.split_alone(false);
  }
  if (!search.found_close() && options.blunt.rounds > 0) {
    search.report_next_error();
    tried = search.run_all(plan.tried, options, progress, tried);
    fallbacks = search.run_until_close(plan.fallbacks, options, progress, fallbacks);
    for (const auto& [retriangulation, count] :
         {std::pair{Retriangulation::split, options.blunt.refine_levels},
          std::pair{Retriangulation::remesh, options.blunt.remesh_iterations}}) {
      if (search.found_close() || count == 0) continue;
      search.report_next_error();
      search.allow(retriangulation);
      tried = search.run_all(plan.tried, options, progress, tried);
      fallbacks = search.run_until_close(plan.fallbacks, options, progress, fallbacks);
    }
  }
  return std::move(search).result(orient_record.objective_before);
}

void check_options(const SimplifyOptions& options, const DecomposeOptions& all,
                   const Mesh* smoothed_input) {
  if (!(options.max_deviation >= 0.0 && options.max_deviation <= 1.0)) {
    throw UsageError(
        concat("simplify max_deviation = ", options.max_deviation, " is outside its range [0, 1]"));
  }
  if (options.max_deviation == 0.0) return;
  if (options.scales.empty() || options.scales.size() > 6) {
    throw UsageError(concat("simplify scales lists ", options.scales.size(), "; give 1 to 6"));
  }
  for (const double scale : options.scales) {
    if (!(scale > 0.0 && scale <= 1.0)) {
      throw UsageError(concat("simplify scale ", scale, " is outside its range (0, 1]"));
    }
  }
  check_options(SmoothOptions{1, options.lambda, options.mu});
  if (all.smooth.iterations > 0 || smoothed_input != nullptr) {
    throw UsageError(
        "simplifying picks its own smoothing: give no smoothing iterations and no "
        "smoothed mesh with it");
  }
  if (all.stop_after_boxes) {
    throw UsageError("simplifying compares blocks: it cannot stop after the boxes");
  }
}

// Taubin iterations of a smoothing scale for `input` (SimplifyOptions::scales).
int scale_iterations(const Mesh& input, double scale) {
  const double edges_across = bounding_box_diagonal(input) / mean_edge_length(input);
  return static_cast<int>(std::clamp(std::round(scale * edges_across * edges_across), 1.0, 1e4));
}

// Whether a smoothed trial's valid blocks lie farther from the input than allowed.
bool too_far(const SimplifyTrial& t, double max_deviation) {
  return t.valid && t.iterations > 0 && t.deviation > max_deviation;
}

// Whether `trial` is kept over `best` (SimplifyOptions): a valid result within the deviation
// allowed (the input as it is always is) beats any other, then fewer blocks, then the closer.
bool simpler(const SimplifyTrial& trial, const SimplifyTrial* best, double max_deviation) {
  const auto eligible = [&](const SimplifyTrial& t) {
    return t.valid && !too_far(t, max_deviation);
  };
  if (best == nullptr) return trial.completed && (trial.iterations == 0 || eligible(trial));
  if (!eligible(trial)) return false;
  if (!eligible(*best)) return true;
  return trial.blocks < best->blocks ||
         (trial.blocks == best->blocks && trial.deviation < best->deviation);
}

std::string trial_summary(const SimplifyTrial& t) {
  const std::string surface = t.iterations == 0 ? "the input as it is"
                                                : concat("smoothed at scale ", t.scale, " (",
                                                         t.iterations, " Taubin iterations)");
  // The reason's first clause: the whole of it is for a refusal, not for a trial.
  if (!t.completed) {
    const std::size_t clause = std::min(t.error.find(';'), t.error.find(" ("));
    return concat(surface, ": refused: ", t.error.substr(0, clause));
  }
  return concat(surface, ": ", t.blocks, t.valid ? " valid" : " INVALID", " blocks",
                t.deviation > 0.0 ? concat(", within ", t.deviation, " of the diagonal") : "");
}

// DecomposeOptions::simplify: the input as it is, then smoothed at each scale (none once a
// single valid block is found, none stronger than a scale whose valid blocks lie too far); the
// simplest result within the deviation allowed. The first error is rethrown when none is kept.
Decomposition simplest_decomposition(const Mesh& input, const DecomposeOptions& options,
                                     const Progress& progress, WorkCounter* counter) {
  const SimplifyOptions& simplify = options.simplify;
  std::vector<SimplifyTrial> trials;
  std::optional<Decomposition> best;
  int best_index = -1;
  std::exception_ptr first_error;
  for (std::size_t i = 0; i <= simplify.scales.size(); ++i) {
    DecomposeOptions run = options;
    run.simplify.max_deviation = 0.0;
    const double scale = i > 0 ? simplify.scales[i - 1] : 0.0;
    const int iterations = i > 0 ? scale_iterations(input, scale) : 0;
    // Scales that come to the same count (the 10000 cap, on a dense mesh) run once.
    if (i > 0 && iterations == trials.back().iterations) continue;
    SimplifyTrial& trial = trials.emplace_back();
    if (i > 0) {
      trial.scale = scale;
      trial.iterations = iterations;
      run.smooth = {trial.iterations, simplify.lambda, simplify.mu};
      // A smoothed copy whose folds neither blunting nor the split holds (thin parts smoothed
      // into creases) is refused rather than remeshed: remeshing is the slowest fallback, and
      // rounds what is left into many small facets, no simpler.
      run.blunt.remesh_iterations = 0;
    }
    const auto start = std::chrono::steady_clock::now();
    std::optional<Decomposition> d;
    const auto refused = [&](const Error& e) {
      trial.error = e.what();
      if (!first_error) first_error = std::current_exception();
    };
    try {
      d = decompose_as_asked(input, run, progress, counter, nullptr);
      trial.completed = true;
      trial.valid = valid(*d);
      trial.blocks = static_cast<int>(d->blocks.blocks.size());
      trial.deviation = deviation_of(*d);
    } catch (const InputError& e) {
      refused(e);
    } catch (const SolverError& e) {
      refused(e);
    }
    trial.seconds = seconds_since(start);
    if (progress) progress("simplify", trial_summary(trial), trial.seconds);
    if (simpler(trial, best_index < 0 ? nullptr : &trials[best_index], simplify.max_deviation)) {
      best = std::move(d);
      best_index = static_cast<int>(trials.size()) - 1;
    }
    if (best && valid(*best) && best->blocks.blocks.size() == 1) break;  // nothing has fewer
    // Stronger smoothing moves the surface farther: the next scales would lie farther still.
    if (too_far(trial, simplify.max_deviation)) break;
  }
  if (!best) std::rethrow_exception(first_error);
  best->simplify_trials = std::move(trials);
  best->chosen_simplify_trial = best_index;
  return std::move(*best);
}

}  // namespace

Decomposition decompose(const Mesh& input, const DecomposeOptions& options,
                        const Progress& progress, WorkCounter* counter,
                        const Mesh* smoothed_input) {
  check_options(options.simplify, options, smoothed_input);
  if (options.simplify.max_deviation == 0.0) {
    return decompose_as_asked(input, options, progress, counter, smoothed_input);
  }
  return simplest_decomposition(input, options, progress, counter);
}

}  // namespace hfb
