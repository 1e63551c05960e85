#include "hfb/decompose.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <sstream>

#include "hfb/core/error.hpp"
#include "hfb/cover/cover.hpp"
#include "hfb/field/depth.hpp"
#include "hfb/orient/rotation.hpp"

namespace hfb {
namespace {

// Runs one stage: tells `progress` it starts and ends, and records its wall-clock time.
class Stages {
 public:
  Stages(Decomposition& result, const Progress& progress, WorkCounter* counter)
      : result_(result), progress_(progress), counter_(counter) {}

  template <class Run>
  void run(const std::string& name, Run&& stage) {
    if (counter_) counter_->reset();
    if (progress_) progress_(name, "", 0.0);
    const auto start = std::chrono::steady_clock::now();
    const std::string summary = stage();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result_.timings.push_back({name, seconds});
    if (progress_) progress_(name, summary, seconds);
  }

 private:
  Decomposition& result_;
  const Progress& progress_;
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

// The orientations to try, best objective first (paper 4.1; several with orientations > 1).
std::vector<Orientation> orientations_to_try(const Mesh& input, const DecomposeOptions& options) {
  switch (options.orientation) {
    case OrientationMode::automatic: {
      OrientOptions orient_options = options.orient;
      orient_options.candidate_count =
          std::max(orient_options.candidate_count, options.orientations);
      const OrientationResult oriented = orient(input, orient_options);
      if (options.orientations == 1) return {{oriented.rotation, oriented.objective_after}};
      std::vector<Orientation> tried = oriented.candidates;
      if (static_cast<int>(tried.size()) > options.orientations) tried.resize(options.orientations);
      const bool has_identity = std::any_of(
          tried.begin(), tried.end(), [](const Orientation& o) { return is_identity(o.rotation); });
      if (!has_identity) tried.push_back({Eigen::Matrix3d::Identity(), oriented.objective_before});
      return tried;
    }
    case OrientationMode::none:
      return {
          {Eigen::Matrix3d::Identity(), alignment_objective(input, Eigen::Matrix3d::Identity())}};
    case OrientationMode::given:
      return {{options.rotation, alignment_objective(input, options.rotation)}};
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

GrowOptions growth_options(const DecomposeOptions& options, double spacing) {
  GrowOptions grow = options.grow;
  grow.exact.min_step = spacing;
  grow.overhang_degrees = options.field.overhang_degrees;
  if (options.chamber_mm) {
    grow.chamber = *options.chamber_mm / millimetres_per_unit(options.unit);
  }
  return grow;
}

std::vector<BlockInput> validation_inputs(const Decomposition& d) {
  std::vector<BlockInput> inputs;
  for (std::size_t i = 0; i < d.blocks.blocks.size(); ++i) {
    const Block& b = d.blocks.blocks[i];
    inputs.push_back({d.input_frame_blocks[i], b.direction, concat("block ", i), b.base});
  }
  return inputs;
}

// The pipeline after the orientation stage, in the milling frame given by `rotation`.
Decomposition decompose_in_frame(const Mesh& input, const Orientation& orientation,
                                 const DecomposeOptions& options, const Progress& progress,
                                 WorkCounter* counter) {
  Decomposition d;
  d.rotation = orientation.rotation;
  d.objective_after = orientation.objective;
  Stages stages(d, progress, counter);
  const Mesh working = is_identity(d.rotation) ? input : apply_rotation(input, d.rotation);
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
    return concat(grid.cells(), "^3 cells of ", spacing, ", ", deep_points.size(), " deep points");
  });

  stages.run("grow", [&] {
    d.candidates = grow_candidates(working, growth_options(options, spacing), deep_points,
                                   fields ? &*fields : nullptr, counter);
    return concat(d.candidates.boxes.size(), " candidate boxes from ", d.candidates.stats.seeds,
                  " seeds, ", d.candidates.stats.refined_faces, " faces refined, ",
                  d.candidates.stats.shrunk_boxes, " boxes shrunk by the exact check");
  });
  if (options.stop_after_boxes) return d;

  stages.run("cover", [&] {
    d.cover = cover_candidates(d.candidates, options.cover);
    d.chosen = d.cover.chosen;
    return concat(d.chosen.size(), " boxes (", to_string(d.cover.status), ", lower bound ",
                  d.cover.lower_bound, ")");
  });

  stages.run("resolve", [&] {
    std::vector<PlacedBox> placed;
    for (int i : d.chosen)
      placed.push_back({d.candidates.boxes[i].box, d.candidates.boxes[i].direction});
    const MaterialProbe material(d.candidates.mesh);
    const MaterialVolume volume = [&](const Box& b) { return material_grid->volume(b); };
    const SizeLimits limits{bounding_box(d.candidates.mesh),
                            growth_options(options, spacing).chamber};
    const CoverageIndex coverage(d.candidates.mesh);
    const SnapContext snap{d.candidates.mesh, d.candidates.obstacles, limits, coverage};
    const ResolveOptions resolve = options.resolve.with_grid_defaults(spacing);
    d.resolve = resolve_overlaps(placed, material, volume, resolve, &snap);
    return concat(d.resolve.stats.snap.snapped, " faces snapped, ", d.resolve.stats.snap.shrunk,
                  " overlaps shrunk away, ", d.resolve.stats.conflict_edges, " conflicts, ",
                  d.resolve.stats.cycles, " cycles, ", d.resolve.stats.splits, " splits, ",
                  d.resolve.stats.reordered, " moved ahead, ", d.resolve.stats.merged, " merged, ",
                  d.resolve.stats.poor_blocks, " poor blocks left");
  });

  stages.run("blocks", [&] {
    d.blocks = build_blocks(d.candidates.mesh, d.resolve.order, counter);
    for (const Block& b : d.blocks.blocks) {
      d.input_frame_blocks.push_back(
          is_identity(d.rotation) ? b.mesh : apply_inverse_rotation(b.mesh, d.rotation));
    }
    return concat(d.blocks.blocks.size(), " blocks, ", d.blocks.stats.inner_pieces,
                  " inner pieces dropped, ", d.blocks.stats.partitioned_regions,
                  " regions partitioned");
  });

  stages.run("validate", [&] {
    ValidateOptions validate = options.validate;
    validate.unit = options.unit;
    validate.angle_tolerance_deg =
        std::max(validate.angle_tolerance_deg, options.field.overhang_degrees);
    d.validation =
        validate_decomposition(input, validation_inputs(d), validate, d.rotation, counter);
    return concat(d.validation->valid ? "valid" : "INVALID", ": ", d.validation->block_count,
                  " blocks, ", d.validation->failures.size(), " failures");
  });
  return d;
}

// Progress messages prefixed with the orientation they are about.
Progress trial_progress(const Progress& progress, std::size_t trial, std::size_t trials) {
  if (!progress || trials == 1) return progress;
  const std::string prefix = concat("orientation ", trial + 1, " of ", trials, ": ");
  return [=](const std::string& stage, const std::string& message, double seconds) {
    progress(stage, message.empty() ? message : prefix + message, seconds);
  };
}

OrientationTrial summarise(const Orientation& orientation, const Decomposition& d, double seconds) {
  OrientationTrial trial;
  trial.rotation = orientation.rotation;
  trial.objective = orientation.objective;
  trial.completed = true;
  trial.valid = d.validation && d.validation->valid;
  trial.blocks = static_cast<int>(d.blocks.blocks.size());
  if (d.validation) trial.smallest_block_relative = d.validation->smallest_block_relative;
  trial.seconds = seconds;
  return trial;
}

// Valid beats invalid; then fewer blocks; then the larger smallest block.
bool better(const OrientationTrial& a, const OrientationTrial& b) {
  if (a.valid != b.valid) return a.valid;
  if (!a.valid) return false;
  if (a.blocks != b.blocks) return a.blocks < b.blocks;
  return a.smallest_block_relative > b.smallest_block_relative;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

}  // namespace

Decomposition decompose(const Mesh& input, const DecomposeOptions& options,
                        const Progress& progress, WorkCounter* counter) {
  check_orientations(options);
  Decomposition orient_record;
  std::vector<Orientation> tried;
  Stages(orient_record, progress, counter).run("orient", [&] {
    orient_record.objective_before = alignment_objective(input, Eigen::Matrix3d::Identity());
    tried = orientations_to_try(input, options);
    if (options.stop_after_boxes) tried.resize(1);
    return concat("objective ", orient_record.objective_before, " -> ", tried.front().objective,
                  is_identity(tried.front().rotation) ? " (input frame kept)" : "",
                  tried.size() > 1 ? concat(", ", tried.size(), " orientations to try") : "");
  });

  std::optional<Decomposition> best;
  std::vector<OrientationTrial> trials;
  std::vector<StageTiming> timings = orient_record.timings;
  std::exception_ptr first_error;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    try {
      Decomposition d = decompose_in_frame(input, tried[i], options,
                                           trial_progress(progress, i, tried.size()), counter);
      trials.push_back(summarise(tried[i], d, seconds_since(start)));
      add_timings(timings, d.timings);
      if (!best || better(trials.back(), trials[best->chosen_trial])) {
        best = std::move(d);
        best->chosen_trial = static_cast<int>(i);
      }
    } catch (const InputError& error) {
      if (!first_error) first_error = std::current_exception();
      trials.push_back({tried[i].rotation, tried[i].objective, false, false, 0, 0.0,
                        seconds_since(start), error.what()});
    } catch (const SolverError& error) {
      if (!first_error) first_error = std::current_exception();
      trials.push_back({tried[i].rotation, tried[i].objective, false, false, 0, 0.0,
                        seconds_since(start), error.what()});
    }
  }
  if (!best) std::rethrow_exception(first_error);
  best->objective_before = orient_record.objective_before;
  best->timings = std::move(timings);
  best->orientation_trials = std::move(trials);
  return std::move(*best);
}

}  // namespace hfb
