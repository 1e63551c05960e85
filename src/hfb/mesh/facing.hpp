// Which way a face points relative to a milling direction, decided exactly.
#pragma once

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Exact sign (-1, 0, +1) of n·d for face f, where n is its (unnormalised) normal: the
/// orientation of the face projected along d's axis.
int facing_sign(const Mesh& mesh, int face, Direction d);

/// True when a block milled along d cannot contain face f except in its base plane: the face
/// points against d (n·d < 0, exactly), or with `overhang_degrees` > 0 (support-free printing),
/// when it overhangs by more than that angle: n·d < -sin(overhang_degrees).
bool faces_against(const Mesh& mesh, int face, Direction d, double overhang_degrees = 0.0);

}  // namespace hfb
