// The files for the machine and for the assembly (docs/fabrication.md), written beside the
// block files:
//   OUTDIR/fabrication/block-NN.stl          the block in its fabrication pose, mm
//   OUTDIR/fabrication/block-NN-height.png   its height map, 16-bit grayscale
//   OUTDIR/fabrication/block-NN-height.json  how to read the height map
//   OUTDIR/assembly.3mf, OUTDIR/assembly.glb every block in its place
// and what decomposition.json says about them: each block's stock, pose, chamber fit and
// assembly step, the chamber check and the assembly order.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hfb/decompose.hpp"

namespace hfb {

/// A stock extent may exceed the chamber by this much, millimetres (rounding of blocks grown
/// exactly to the chamber's size).
inline constexpr double chamber_tolerance_mm = 1e-6;
/// A block whose stock is thinner than this along some side, millimetres, is reported: too thin
/// to clamp and mill reliably (e.g. a sliver left where two boxes nearly share a face).
inline constexpr double thin_stock_mm = 1.0;
/// Blocks named one warning each when thin or unable to slide into place; more are summed up
/// in one warning naming this many.
inline constexpr std::size_t listed_warnings = 3;
/// Contact tolerance of the assembly's sweep test, as a fraction of the bounding-box diagonal
/// of all blocks.
inline constexpr double assembly_tolerance_fraction = 1e-6;
/// Height-map pixels along the longest footprint side of the largest block, when
/// DecomposeOptions::heightmap_pixels_per_mm is not given.
inline constexpr int default_heightmap_pixels = 1024;

/// Writes the files into `folder` (the staged output folder) and adds their description to
/// `manifest` (decomposition.json's content: per block "fabrication", top level
/// "fabrication", "chamber" when a chamber is given, and "assembly"). Returns one line per
/// problem the user must know of: a block that does not fit the chamber, a block thinner than
/// thin_stock_mm, a block that cannot slide into place (the last two summed up in one line each
/// when more than listed_warnings blocks have them).
std::vector<std::string> write_fabrication(const Decomposition& d, const DecomposeOptions& options,
                                           const std::filesystem::path& folder,
                                           nlohmann::json& manifest);

}  // namespace hfb
