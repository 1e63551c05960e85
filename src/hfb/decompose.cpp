#include "hfb/decompose.hpp"

#include <chrono>
#include <sstream>

#include "hfb/cover/cover.hpp"
#include "hfb/field/depth.hpp"
#include "hfb/orient/rotation.hpp"

namespace hfb {
namespace {

// Runs one stage: tells `progress` it starts and ends, and records its wall-clock time.
class Stages {
 public:
  Stages(Decomposition& result, const Progress& progress) : result_(result), progress_(progress) {}

  template <class Run>
  void run(const std::string& name, Run&& stage) {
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

// The rotation into the milling frame (paper 4.1), with the objective before and after.
std::string orient_stage(const Mesh& input, const DecomposeOptions& options, Decomposition& d) {
  d.objective_before = alignment_objective(input, Eigen::Matrix3d::Identity());
  switch (options.orientation) {
    case OrientationMode::automatic: {
      const OrientationResult oriented = orient(input, options.orient);
      d.rotation = oriented.rotation;
      break;
    }
    case OrientationMode::none:
      d.rotation = Eigen::Matrix3d::Identity();
      break;
    case OrientationMode::given:
      d.rotation = options.rotation;
      break;
  }
  d.objective_after = alignment_objective(input, d.rotation);
  return concat("objective ", d.objective_before, " -> ", d.objective_after,
                is_identity(d.rotation) ? " (input frame kept)" : "");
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

}  // namespace

Decomposition decompose(const Mesh& input, const DecomposeOptions& options,
                        const Progress& progress) {
  Decomposition d;
  Stages stages(d, progress);

  Mesh working;
  stages.run("orient", [&] {
    const std::string summary = orient_stage(input, options, d);
    working = is_identity(d.rotation) ? input : apply_rotation(input, d.rotation);
    return summary;
  });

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
                                   fields ? &*fields : nullptr);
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
    d.blocks = build_blocks(d.candidates.mesh, d.resolve.order);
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
    d.validation = validate_decomposition(input, validation_inputs(d), validate, d.rotation);
    return concat(d.validation->valid ? "valid" : "INVALID", ": ", d.validation->block_count,
                  " blocks, ", d.validation->failures.size(), " failures");
  });
  return d;
}

}  // namespace hfb
