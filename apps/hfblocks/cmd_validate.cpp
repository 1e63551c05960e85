// hfblocks validate INPUT OUTDIR | INPUT --blocks FILES... [--dirs LIST]: is a set of blocks a
// valid height-field block decomposition of INPUT? Exit 0 only when it is, 4 when it is not.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/validate/decomposition_format.hpp"
#include "hfb/validate/validate.hpp"

#include "commands.hpp"

namespace hfb::cli {
namespace {

struct ValidateArguments {
  std::string input;
  std::string outdir;
  std::vector<std::string> block_files;
  std::string directions;  ///< comma-separated, one per block file; "auto" infers
  bool json = false;
  double angle_tolerance_deg = 0.0;
  Unit unit = Unit::mm;
  LoadOptions load;
};

std::vector<std::optional<Direction>> parse_directions(const std::string& list, std::size_t count) {
  std::vector<std::optional<Direction>> directions(count);
  if (list.empty()) return directions;
  std::vector<std::string> items;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) items.push_back(item);
  if (items.size() != count) {
    throw UsageError("--dirs lists " + std::to_string(items.size()) + " directions for " +
                     std::to_string(count) +
                     " block files: give one per file, in order (auto to infer one)");
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (items[i] == "auto") continue;
    directions[i] = parse_direction(items[i]);
    if (!directions[i]) {
      throw UsageError("--dirs: '" + items[i] + "' is not one of +x -x +y -y +z -z auto");
    }
  }
  return directions;
}

void run_validate(const ValidateArguments& args, bool unit_given, int& exit_status) {
  if (args.outdir.empty() == args.block_files.empty()) {
    throw UsageError(
        "validate: give either the output folder (hfblocks validate INPUT OUTDIR) or the block "
        "files (hfblocks validate INPUT --blocks FILES...), not both");
  }
  if (!args.directions.empty() && args.block_files.empty())
    throw UsageError("validate: --dirs goes with --blocks");

  const LoadedMesh solid = load_solid(args.input, args.load);
  ValidateOptions options;
  options.angle_tolerance_deg = args.angle_tolerance_deg;
  options.unit = args.unit;
  std::vector<BlockInput> blocks;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::optional<std::string> decomposed_copy;
  if (!args.outdir.empty()) {
    const DecompositionManifest manifest = read_decomposition_manifest(args.outdir);
    decomposed_copy = manifest.decomposed_copy;
    blocks = read_decomposition_blocks(manifest, args.outdir);
    rotation = manifest.rotation;
    if (!unit_given) options.unit = manifest.unit;
  } else {
    const auto directions = parse_directions(args.directions, args.block_files.size());
    for (std::size_t i = 0; i < args.block_files.size(); ++i) {
      blocks.push_back(
          {read_block_mesh(args.block_files[i]), directions[i], args.block_files[i], std::nullopt});
    }
  }
  const ValidationReport report = validate_decomposition(solid.mesh, blocks, options, rotation);
  std::cout << (args.json ? to_json(report) + "\n" : to_text(report));
  if (!report.valid && decomposed_copy) {
    const std::filesystem::path restored = std::filesystem::path(args.outdir) / "restored.obj";
    std::cerr << "hfblocks: note: these blocks were cut from a copy of the input ("
              << *decomposed_copy
              << " in decomposition.json's faithfulness), which differs from it where the "
                 "details could not be restored: they make "
              << restored.string() << "; validate them against that file\n";
  }
  exit_status = static_cast<int>(report.valid ? ExitCode::ok : ExitCode::invalid_result);
}

void add_validate_command(CLI::App& root, int& exit_status) {
  auto args = std::make_shared<ValidateArguments>();
  CLI::App* command = root.add_subcommand(
      "validate",
      "Check that blocks are a valid height-field block decomposition of INPUT: every block a "
      "closed, outward, self-intersection-free 2-manifold and a height field along its direction; "
      "no overlaps; the blocks' surfaces cover INPUT's surface and stay inside it. Give the output "
      "folder of decompose (OUTDIR/decomposition.json), or block files with --blocks (directions "
      "from --dirs, inferred where not given). Prints a table (--json for JSON). Exit codes: 0 "
      "valid, 4 invalid, 3 unusable input mesh or unreadable blocks, 2 usage.");
  command->add_option("INPUT", args->input, "The solid: .obj, .off, .stl or .ply")->required();
  command->add_option("OUTDIR", args->outdir,
                      "Output folder of hfblocks decompose (with decomposition.json)");
  command
      ->add_option("--blocks", args->block_files,
                   "Block files instead of OUTDIR (each connected component is a block)")
      ->expected(1, -1);
  command->add_option(
      "--dirs", args->directions,
      "Milling direction of each --blocks file, comma-separated, in order: +x -x +y -y +z -z, "
      "or auto to infer it (default: all inferred). Write --dirs=-x,... when the list starts "
      "with a minus");
  command->add_flag("--json", args->json, "Print the report as JSON instead of a table");
  command
      ->add_option("--angle-tolerance", args->angle_tolerance_deg,
                   "Accept faces that overhang by at most this angle, degrees in [0, 90) (default "
                   "0: strict)")
      ->check(CLI::Range(0.0, 89.999999));
  add_unit_option(*command, args->unit);
  add_repair_flags(*command, args->load);
  command->callback([command, args, &exit_status] {
    run_validate(*args, command->count("--unit") > 0, exit_status);
  });
}

const bool registered = register_command(40, add_validate_command);

}  // namespace
}  // namespace hfb::cli
