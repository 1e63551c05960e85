// Mesh input for every command: read a file, repair what is harmless, and accept it only when
// it bounds a proper solid.
#pragma once

#include <filesystem>

#include "hfb/mesh/check.hpp"
#include "hfb/mesh/mesh.hpp"
#include "hfb/mesh/repair.hpp"

namespace hfb {

struct LoadOptions {
  /// fix_harmless (default) or strict (fix nothing but coincident and unused vertices).
  RepairMode repair = RepairMode::fix_harmless;
  /// With fix_harmless: closed, outward parts that pass through each other or touch at shared
  /// edges (separate.hpp), and nothing else wrong, are replaced by their exact union
  /// (unite.hpp) rather than refused.
  bool unite_parts = true;
  /// With fix_harmless: holes (loops of edges with one face) are closed by triangles on their
  /// boundary (holes.hpp) before the checks. This changes the solid, so it is off by default:
  /// a hole may be an error of the model that its author should see.
  bool fill_holes = false;
  /// With fix_harmless: the defects of raw scans are repaired before the checks (scan_repair.hpp):
  /// components enclosing under `speck_fraction` of the largest one's volume are removed, and
  /// faces of one part that pass through each other are remeshed apart. This changes the solid,
  /// so it is off by default.
  bool repair_scan = false;
  /// Specks: volume below this fraction of the largest component's, in [0, 1); default 1e-5.
  double speck_fraction = 1e-5;
};

struct LoadedMesh {
  Mesh mesh;            ///< triangulated, repaired, closed, outward oriented
  RepairReport report;  ///< what was fixed
  SolidCheck check;     ///< the checks the mesh passed (components, genus, volumes)
};

/// Reads `path` (see read_polygon_soup), triangulates it, repairs it as `options` allow
/// (uniting intersecting parts last) and checks it. Throws InputError naming the file and saying
/// what is wrong, with counts, when it cannot be read or is not usable (SolidCheck::usable).
LoadedMesh load_solid(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace hfb
