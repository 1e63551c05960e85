// OUTDIR/report.html (docs/report.md): one self-contained page for people: the blocks in 3D,
// coloured by milling direction, with an exploded view, the block table, the stage timings
// and the validation. three.js and the data are inline, so it opens from disk without a
// server.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "hfb/decompose.hpp"

namespace hfb {

/// The page. `manifest` is decomposition.json's content (decomposition_json); the block
/// meshes are taken from `d` in the milling frame.
std::string report_html(const Decomposition& d, const nlohmann::json& manifest);

/// Writes report_html to `path`; IoError when it cannot.
void write_report(const Decomposition& d, const nlohmann::json& manifest,
                  const std::filesystem::path& path);

}  // namespace hfb
