// The whole job of `hfblocks decompose`: read the mesh, decompose it, write the output folder.
#pragma once

#include <filesystem>
#include <string>

#include "hfb/decompose.hpp"
#include "hfb/mesh/load.hpp"

namespace hfb {

/// Reads `input` (harmless defects fixed, InputError when unusable), decomposes it and writes
/// `outdir` (see write_decomposition; with stop_after_boxes, write_candidate_boxes). The
/// folder is written even when validation fails, so that the failure can be inspected; the
/// returned Decomposition's validation says whether the blocks may be used. `smooth_mesh`,
/// when not empty, is read the same way and decomposed instead of the input (paper 4.5; it
/// must have the input's connectivity, InputError otherwise). `load` says how the input is
/// read; with a smoothed copy its parts are never united nor its holes filled, so that the two
/// keep the same faces.
Decomposition decompose_file(const std::filesystem::path& input,
                             const std::filesystem::path& outdir, const DecomposeOptions& options,
                             const Progress& progress = {}, WorkCounter* counter = nullptr,
                             const std::filesystem::path& smooth_mesh = {},
                             const LoadOptions& load = {});

/// A warning when the time limit stopped some candidate set's covering: then the blocks may
/// differ on another run or machine. Empty otherwise.
std::string covering_time_warning(const Decomposition& d, const DecomposeOptions& options);

/// A warning when sharp folds were blunted (DecomposeOptions::blunt): the blocks then make a
/// surface that differs from the input there, by the deviation it names. Empty otherwise.
std::string blunting_warning(const Decomposition& d, const DecomposeOptions& options);

/// A warning when DecomposeOptions::simplify kept the blocks of a smoothed surface: how many
/// blocks the input as it is gave, and how far the blocks' surface lies from it. Empty otherwise.
std::string simplify_warning(const Decomposition& d, const DecomposeOptions& options);

/// Blocks under this fraction of the volume of all blocks count as tiny (simplify_hint).
constexpr double tiny_block = 1e-3;

/// A hint when more than listed_warnings blocks are tiny and nothing was smoothed by request:
/// --simplify may give fewer. Empty otherwise.
std::string simplify_hint(const Decomposition& d, const DecomposeOptions& options);

/// The same for a mesh in memory; `input_label` is recorded as the input's name.
Decomposition decompose_to_folder(const Mesh& mesh, const std::string& input_label,
                                  const std::filesystem::path& outdir,
                                  const DecomposeOptions& options, const Progress& progress = {},
                                  WorkCounter* counter = nullptr, const Mesh* smoothed = nullptr);

}  // namespace hfb
