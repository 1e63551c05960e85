// The output folder of `hfblocks decompose` (format: docs/decomposition-format.md):
// OUTDIR/decomposition.json and OUTDIR/blocks/block-NN.obj in the input's frame, and for people
// OUTDIR/report.html and OUTDIR/preview.png (docs/report.md). Written to a temporary sibling and
// renamed into place, so an interrupted run leaves nothing half-written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hfb/decompose.hpp"

namespace hfb {

/// With smoothing (paper 4.5): the restored surface the blocks were cut from and validated
/// against, in the input's frame.
inline constexpr const char* restored_file_name = "restored.obj";

/// The file name of block i ("block-07.obj"; three digits from 100 blocks on).
std::string block_file_name(int index, int block_count);

/// decomposition.json's content: what `validate` reads plus the options used, per-block
/// figures (box, base, volume, order, neighbours), the figures and timings of every stage and
/// the validation report. `input` is the input path as given.
nlohmann::json decomposition_json(const Decomposition& d, const DecomposeOptions& options,
                                  const std::string& input);

/// Writes the folder, with the fabrication and assembly files (write_fabrication), and returns
/// write_fabrication's warnings. `protected_inputs` are never overwritten (UsageError instead).
std::vector<std::string> write_decomposition(
    const Decomposition& d, const DecomposeOptions& options, const std::string& input,
    const std::filesystem::path& outdir,
    const std::vector<std::filesystem::path>& protected_inputs);

/// For --stop-after boxes: OUTDIR/boxes.json (every candidate box with its direction, seed
/// face and covered faces count) and OUTDIR/boxes.obj (their outlines as line elements, one
/// group per box, in the input frame).
void write_candidate_boxes(const Decomposition& d, const std::filesystem::path& outdir,
                           const std::vector<std::filesystem::path>& protected_inputs);

}  // namespace hfb
