// The output folder of a decomposition, as `decompose` writes it and `validate` reads it:
// OUTDIR/decomposition.json listing the block files. Documented in
// docs/decomposition-format.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfb/core/geometry.hpp"
#include "hfb/core/units.hpp"
#include "hfb/validate/validate.hpp"

namespace hfb {

/// One entry of the "blocks" array.
struct DecompositionBlock {
  std::filesystem::path file;  ///< relative to the output folder, as written in the file
  Direction direction = Direction::pos_z;  ///< milling frame
  /// The base plane's coordinate on the direction's axis, milling frame ("base").
  std::optional<double> base;
};

/// The content of decomposition.json. Blocks are stored in the input frame.
struct DecompositionManifest {
  std::string input;  ///< path of the input mesh as given to decompose
  Unit unit = Unit::mm;
  /// Input frame to milling frame: p_milling = rotation * p_input.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::vector<DecompositionBlock> blocks;
  /// "faithfulness"."smoothed_mesh" when a smoothed or blunted copy of the input was decomposed
  /// ("taubin", "blunted", ...): the blocks then make restored.obj, not the input.
  std::optional<std::string> decomposed_copy;
};

/// Name of the manifest inside an output folder.
inline constexpr const char* decomposition_file_name = "decomposition.json";

/// Reads `outdir`/decomposition.json. Unknown fields are ignored. Throws InputError naming
/// the file and the field when it is missing, not JSON, not an hfblocks decomposition of
/// version 1, or when a field is missing or malformed (the rotation must be a rotation).
DecompositionManifest read_decomposition_manifest(const std::filesystem::path& outdir);

/// Reads one block file (.obj, .off, .stl, .ply) as stored: polygons are triangulated and
/// nothing is repaired (validate_decomposition merges coincident vertices itself). Throws
/// InputError naming the file when it cannot be read.
Mesh read_block_mesh(const std::filesystem::path& path);

/// The blocks of a manifest read from `outdir`, named by their "file" entry.
std::vector<BlockInput> read_decomposition_blocks(const DecompositionManifest& manifest,
                                                  const std::filesystem::path& outdir);

}  // namespace hfb
