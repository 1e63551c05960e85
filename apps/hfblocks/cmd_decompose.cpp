// hfblocks decompose INPUT -o OUTDIR [options]: the whole pipeline, written to OUTDIR.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>

#include <tbb/global_control.h>

#include "hfb/core/error.hpp"
#include "hfb/export/decompose_file.hpp"
#include "hfb/orient/rotation.hpp"

#include "commands.hpp"
#include "progress_display.hpp"

namespace hfb::cli {
namespace {

struct DecomposeArguments {
  std::string input;
  std::string outdir;
  DecomposeOptions options;
  std::string orientation = "auto";
  std::string rotation;
  double max_height = 0.0;
  double max_height_mm = 0.0;
  double heightmap_resolution = 0.0;
  std::string chamber;
  std::string growth = "exact";
  bool no_pruning = false;
  bool no_merge = false;
  bool no_blunt = false;
  std::string stop_after;
  std::string smooth_mesh;
  LoadOptions load;
  int threads = 0;
  bool quiet = false;
};

Vec3 parse_triple(const std::string& text, const std::string& option) {
  std::stringstream stream(text);
  Vec3 v;
  char comma1 = 0, comma2 = 0;
  if (!(stream >> v.x() >> comma1 >> v.y() >> comma2 >> v.z()) || comma1 != ',' || comma2 != ',' ||
      !stream.eof() || (v.array() <= 0.0).any()) {
    throw UsageError(option + " '" + text + "': give three positive numbers X,Y,Z (millimetres)");
  }
  return v;
}

// Turns the command line into DecomposeOptions.
DecomposeOptions options_from(DecomposeArguments& args) {
  DecomposeOptions o = args.options;
  if (!args.rotation.empty()) {
    o.orientation = OrientationMode::given;
    o.rotation = parse_rotation(args.rotation);
  } else {
    o.orientation = args.orientation == "none" ? OrientationMode::none : OrientationMode::automatic;
  }
  if (args.max_height > 0.0 && args.max_height_mm > 0.0) {
    throw UsageError("give --max-height or --max-height-mm, not both");
  }
  if (args.max_height > 0.0) o.field.max_height = MaxHeight{args.max_height};
  if (args.max_height_mm > 0.0) {
    o.field.max_height =
        MaxHeight{args.max_height_mm / millimetres_per_unit(o.unit), MaxHeight::Unit::model_units};
  }
  if (args.heightmap_resolution > 0.0) o.heightmap_pixels_per_mm = args.heightmap_resolution;
  if (!args.chamber.empty()) o.chamber_mm = parse_triple(args.chamber, "--chamber");
  o.grow.method = args.growth == "paper" ? GrowthMethod::paper : GrowthMethod::exact;
  o.grow.pruning = !args.no_pruning;
  o.merge_blocks = !args.no_merge;
  if (args.no_blunt) o.blunt.rounds = 0;
  o.stop_after_boxes = args.stop_after == "boxes";
  return o;
}

void run_decompose(DecomposeArguments& args, int& exit_status) {
  const DecomposeOptions options = options_from(args);
  std::unique_ptr<tbb::global_control> threads;
  if (args.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    args.threads);
  }
  std::optional<ProgressDisplay> display;
  if (!args.quiet) display.emplace(isatty(fileno(stderr)) != 0);
  const Decomposition d =
      decompose_file(args.input, args.outdir, options, display ? display->callback() : Progress{},
                     display ? &display->counter() : nullptr, args.smooth_mesh, args.load);
  display.reset();
  if (options.stop_after_boxes) {
    std::cout << "wrote " << d.candidates.boxes.size() << " candidate boxes to " << args.outdir
              << "/boxes.json and boxes.obj\n";
    exit_status = 0;
    return;
  }
  for (const std::string& warning : d.warnings)
    std::cerr << "hfblocks: warning: " << warning << '\n';
  if (!d.validation->valid) {
    std::cout << to_text(*d.validation);
    std::cerr << "hfblocks: error: the decomposition written to " << args.outdir
              << " is NOT valid (see above); do not mill it\n";
    exit_status = static_cast<int>(ExitCode::invalid_result);
    return;
  }
  std::cout << "wrote " << d.blocks.blocks.size() << " valid height-field blocks to " << args.outdir
            << '\n';
  exit_status = 0;
}

// Paper 4.5: decompose a smoothed copy, then restore the details within the blocks.
void add_smooth_options(CLI::App& command, DecomposeArguments& args) {
  CLI::Option* smooth =
      command
          .add_option("--smooth", args.options.smooth.iterations,
                      "Decompose a Taubin-smoothed copy (ITER lambda|mu pairs, [1, 10000]) for "
                      "fewer blocks, then restore the details as far as the blocks allow; the "
                      "deviation from the input is reported (docs/smooth.md, docs/restore.md)")
          ->check(CLI::Range(1, 10000));
  command
      .add_option("--smooth-lambda", args.options.smooth.lambda,
                  "Taubin's shrinking factor, (0, 1)")
      ->needs(smooth)
      ->default_str("0.5");
  command
      .add_option("--smooth-mu", args.options.smooth.mu, "Taubin's inflating factor, (-1, -lambda)")
      ->needs(smooth)
      ->default_str("-0.53");
  command
      .add_option("--smooth-mesh", args.smooth_mesh,
                  "Decompose this smoothed copy of INPUT instead (same vertices in the same "
                  "order and same faces, e.g. a *-smooth.obj), then restore the details")
      ->excludes(smooth)
      ->excludes(command.get_option("--fill-holes"))
      ->excludes(command.get_option("--repair-scan"));
  command
      .add_option("--simplify", args.options.simplify.max_deviation,
                  "Trade faithfulness for fewer blocks: decompose the input as it is and "
                  "smoothed at three scales, restore the details as far as the blocks allow, "
                  "and keep the fewest blocks whose surface lies within DEV of the input, as a "
                  "fraction of the bounding-box diagonal, (0, 1] (e.g. 0.01); about four times "
                  "the time (docs/smooth.md, \"Simplifying\")")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, 1.0))
      ->excludes(smooth)
      ->excludes(command.get_option("--smooth-mesh"))
      ->excludes(command.get_option("--stop-after"));
  command.add_flag("--no-blunt", args.no_blunt,
                   "Refuse a model with a sharp fold no milling axis sees both sides of (exit 3); "
                   "by default the vertices around such a fold are blunted and the details "
                   "restored where the blocks allow, and the deviation from the input this "
                   "leaves is reported (docs/smooth.md, \"Blunting sharp folds\")");
  command
      .add_option("--max-deviation", args.options.blunt.refined_max_deviation,
                  "How far blunted blocks may lie from the input, as a fraction of the "
                  "bounding-box diagonal, (0, 1]: blocks farther away give way to those of the "
                  "surface smoothed, split or remeshed first, or of another orientation, when "
                  "those are closer, and the closest is kept when none is within it; when "
                  "blunting alone does not hold the folds, blocks of a split or remeshed surface "
                  "are kept only within it")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("0.02")
      ->excludes(command.get_option("--no-blunt"));
}

// A count of candidate sets, 1..64 (DecomposeOptions), its default shown from `count`.
void add_set_count(CLI::App* command, const std::string& name, int& count,
                   const std::string& description, int least = 1) {
  command->add_option(name, count, description + "; " + std::to_string(least) + "..64")
      ->check(CLI::Range(least, 64))
      ->default_str(std::to_string(count));
}

void add_decompose_command(CLI::App& root, int& exit_status) {
  CLI::App* command = root.add_subcommand(
      "decompose",
      "Decompose a closed mesh into non-overlapping, axis-aligned height-field blocks and write "
      "OUTDIR/decomposition.json and OUTDIR/blocks/block-NN.obj (in the input's frame), the "
      "files for the machine (OUTDIR/fabrication: each block in its milling pose as STL in mm, "
      "a 16-bit PNG height map) and for the assembly (OUTDIR/assembly.3mf, assembly.glb; the "
      "gluing order in decomposition.json). The result is validated before the command returns: "
      "exit 0 only when every block is a strict "
      "height field, nothing overlaps and the surface is covered; exit 4 otherwise.");
  auto args = std::make_shared<DecomposeArguments>();
  command->add_option("INPUT", args->input, "Mesh file: .obj, .off, .stl or .ply")->required();
  command->add_option("-o,--output", args->outdir, "Output folder (replaced if it exists)")
      ->required();
  add_unit_option(*command, args->options.unit);
  command
      ->add_option("--orientation", args->orientation,
                   "auto: rotate the model to align its normals with the axes (paper 4.1); "
                   "none: keep the input's frame")
      ->check(CLI::IsMember({"auto", "none"}))
      ->default_str("auto");
  command
      ->add_option("--orientations", args->options.orientations,
                   "K: run the whole pipeline for the K best distinct orientations of the "
                   "alignment objective and the input's own frame, and keep the valid result "
                   "with the fewest blocks, then the largest smallest block; 1..13 (with "
                   "--orientation auto); 1 = the best orientation only")
      ->default_str("1");
  command->add_option("--rotation", args->rotation,
                      "Rotation into the milling frame, by hand: rx,ry,rz in degrees (about x, "
                      "then y, then z) or 9 numbers of a row-major rotation matrix");
  command
      ->add_option("--max-height", args->max_height,
                   "Maximal block height (depth of material below the surface), as a fraction "
                   "of the bounding-box diagonal (paper Table 1), > 0; default: unlimited")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--max-height-mm", args->max_height_mm,
                   "The same in millimetres (see --unit), > 0")
      ->check(CLI::PositiveNumber);
  command->add_option("--chamber", args->chamber,
                      "Machine work volume X,Y,Z in millimetres: a block's extent along its "
                      "milling axis is at most Z, the other two fit X by Y either way round");
  command
      ->add_option("--heightmap-resolution", args->heightmap_resolution,
                   "Height maps in OUTDIR/fabrication: pixels per millimetre, > 0; default: 1024 "
                   "pixels along the longest footprint side of the largest block")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--overhang", args->options.field.overhang_degrees,
                   "For support-free 3D printing: allow overhangs up to this angle, degrees "
                   "[0, 89]; 0 = strict height fields for milling")
      ->check(CLI::Range(0.0, 89.0))
      ->default_str("0");
  command
      ->add_option("--growth", args->growth,
                   "Box growth: exact (every face pushed to its exact limit) or paper (BFGS on "
                   "the direction fields, then checked and shrunk exactly)")
      ->check(CLI::IsMember({"exact", "paper"}))
      ->default_str("exact");
  command->add_flag("--no-pruning", args->no_pruning,
                    "Seed every triangle for each direction it faces (slower, more candidates)");
  command->add_flag("--no-merge", args->no_merge,
                    "Keep touching blocks apart even where their union is a valid block (the "
                    "paper's output; by default such pairs are merged, smallest first, and "
                    "blocks under 5 % of the solid are split between two neighbours that take "
                    "the parts)");
  command
      ->add_option("--split-below", args->options.split_below,
                   "With merging: a block under this fraction of the solid's volume that no "
                   "neighbour takes whole may be split in two parts that two neighbours take; "
                   "[0, 1], 0 = never")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("0.05");
  command
      ->add_option("--grid-spacing", args->options.field.grid.spacing_scale,
                   "Field grid spacing as a multiple of the mean edge length (0, 100]; by "
                   "default 1, raised where the grid would exceed 400 cells per axis (a dense "
                   "mesh); a spacing given here is kept, or refused if it needs more cells")
      ->each([args](const std::string&) { args->options.field.grid.coarsen_to_fit = false; })
      ->default_str("1");
  command->add_option("--seed", args->options.grow.random_seed, "Random seed of the seed order")
      ->default_str("1");
  add_set_count(command, "--candidate-sets", args->options.candidate_sets,
                "N: grow, cover and resolve N candidate sets (seed orders SEED..SEED+N-1), cut "
                "the --cut-sets of them that promise the fewest blocks, merge the "
                "--merged-sets of those cut into the fewest, and keep the valid one with the "
                "fewest blocks, then the largest smallest block");
  add_set_count(command, "--converged-sets", args->options.converged_sets,
                "K: when the first K candidate sets resolve into the same boxes in the same "
                "order, the others are not grown (they would cut into the same blocks); 0 "
                "grows every set",
                0);
  add_set_count(command, "--cut-sets", args->options.cut_sets,
                "C: how many candidate sets are cut, those whose resolution promises the fewest "
                "blocks (boxes plus blocks estimated tiny or narrow), each resolution once");
  add_set_count(command, "--merged-sets", args->options.merged_sets,
                "M: how many candidate sets are merged, those cut into the fewest blocks");
  command
      ->add_option("--snap-distances", args->options.snap_distances,
                   "Each candidate set is resolved once per snap distance listed (faces of "
                   "boxes closer than it are lined up; grid spacings, each [0, 100], 1 to 8 of "
                   "them, comma-separated) and keeps the resolution promising the fewest blocks")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0))
      ->default_str("1,3,6");
  command
      ->add_option("--reseed-below", args->options.grow.reseed_below,
                   "Second growth pass: faces covered by fewer than this many candidate boxes "
                   "seed again in every direction they face; 0..1000, 0 or 1 = no second pass")
      ->check(CLI::Range(0, 1000))
      ->default_str("3");
  command
      ->add_option(
          "--cover-time-limit", args->options.cover.time_limit_seconds,
          "Seconds the minimal covering (CBC) may take, shared by the candidate sets (each "
          "may take an equal part of what the sets before it left), > 0")
      ->default_str("10");
  command
      ->add_option("--stop-after", args->stop_after,
                   "boxes: stop after growing the candidate boxes and write OUTDIR/boxes.json "
                   "and OUTDIR/boxes.obj (their outlines) to look at")
      ->check(CLI::IsMember({"boxes"}));
  add_repair_flags(*command, args->load);
  add_smooth_options(*command, *args);
  command->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  command->add_flag("-q,--quiet", args->quiet,
                    "No progress on standard error (otherwise: a live bar per stage on a "
                    "terminal, one summary line per stage elsewhere)");
  command->callback([args, &exit_status] { run_decompose(*args, exit_status); });
}

const bool registered = register_command(30, add_decompose_command);

}  // namespace
}  // namespace hfb::cli
