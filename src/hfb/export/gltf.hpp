// OUTDIR/assembly.glb: the assembled blocks for viewers (glTF 2.0, binary container). Metres,
// +Y up: the input frame's +Z becomes glTF's +Y (x, y, z) -> (x, z, -y), a proper rotation.
// One node "block-NN" per block holding its mesh in the fabrication pose and the matrix that
// puts it in its place; one material colour per milling direction.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hfb/export/fabrication_pose.hpp"

namespace hfb {

/// The .glb bytes: 12-byte header, a JSON chunk and a BIN chunk (float positions, uint32
/// indices). The meshes carry no normals: viewers then shade them flat, as the spec requires.
std::string glb_bytes(const std::vector<LaidBlock>& blocks);

void write_glb(const std::vector<LaidBlock>& blocks, const std::filesystem::path& path);

}  // namespace hfb
