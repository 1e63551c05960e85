// OUTDIR/assembly.3mf: the blocks for slicers and CAM tools that read 3MF (3MF Core
// Specification 1.3): one object per block holding its mesh in the fabrication pose (mm), and
// one build item per block whose transform puts it in its place in the assembly.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hfb/export/fabrication_pose.hpp"

namespace hfb {

/// 3D/3dmodel.model's XML: unit="millimeter"; object i has id i + 1 and the block's name.
std::string threemf_model_xml(const std::vector<LaidBlock>& blocks);

/// The package: [Content_Types].xml, _rels/.rels and 3D/3dmodel.model in a ZIP archive.
void write_threemf(const std::vector<LaidBlock>& blocks, const std::filesystem::path& path);

}  // namespace hfb
