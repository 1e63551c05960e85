// Reading and writing mesh files. Readers never trust sizes declared in a file: they allocate
// only what the file's actual bytes can hold, so hostile or truncated files fail cleanly.
#pragma once

#include <filesystem>
#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// A mesh as stored in a file: points and polygons of any size, not yet triangulated,
/// merged or checked.
struct PolygonSoup {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> polygons;  ///< indices into points, at least 3 each
};

/// Reads an OBJ, OFF (ASCII or binary), STL (ASCII or binary) or PLY (ASCII or binary)
/// file, chosen by the file extension (case-insensitive). Only positions and faces are read;
/// colours, normals and texture coordinates are ignored.
/// Throws InputError naming the file when it is missing or unreadable, has an unknown
/// extension, cannot be parsed, has no faces, a polygon with fewer than 3 vertices, an index
/// out of range, or a non-finite coordinate.
PolygonSoup read_polygon_soup(const std::filesystem::path& path);

/// Whether the extension of `path` is one of the mesh formats read and written here.
bool is_mesh_format(const std::filesystem::path& path);

/// Writes `mesh` to `path` in the format given by its extension: .obj, .off, .ply (binary,
/// double coordinates) or .stl (binary, float coordinates). OBJ and OFF coordinates are
/// written in the shortest form that reads back exactly. Writes to `path` directly (use
/// StagedFile for atomic outputs). Throws UsageError for an unknown extension and IoError
/// when the file cannot be written.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace hfb
