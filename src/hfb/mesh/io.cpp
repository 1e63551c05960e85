#include "hfb/mesh/io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>

#include "hfb/core/error.hpp"
#include "hfb/mesh/format_support.hpp"
#include "hfb/mesh/formats.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

constexpr const char* supported_formats = ".obj, .off, .stl, .ply";

std::string lower_extension(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string read_whole_file(const fs::path& path) {
  const std::string name = path.string();
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw InputError(name + ": no such file");
  if (fs::is_directory(status)) throw InputError(name + ": is a folder, not a mesh file");
  // Devices and pipes could stream without end.
  if (!fs::is_regular_file(status)) throw InputError(name + ": not a regular file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(name + ": cannot be opened: " + std::strerror(errno));
  std::string content;
  char buffer[1 << 16];
  while (file.read(buffer, sizeof(buffer)) || file.gcount() > 0)
    content.append(buffer, file.gcount());
  if (file.bad()) throw InputError(name + ": read error: " + std::strerror(errno));
  if (content.empty()) throw InputError(name + ": the file is empty");
  return content;
}

PolygonSoup parse_by_extension(const std::string& extension, std::string_view content) {
  if (extension == ".obj") return format::parse_obj(content);
  if (extension == ".off") return format::parse_off(content);
  if (extension == ".stl") return format::parse_stl(content);
  return format::parse_ply(content);
}

std::string count_of(std::size_t count, const char* singular, const char* plural) {
  return std::to_string(count) + " " + (count == 1 ? singular : plural);
}

std::string upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return text;
}

/// The checks every format shares; throws InputError naming the file.
void validate_soup(const PolygonSoup& soup, const std::string& name) {
  if (soup.points.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw InputError(name + ": too many vertices (" + std::to_string(soup.points.size()) + ")");
  }
  if (soup.polygons.empty()) {
    throw InputError(name + ": no faces (" + std::to_string(soup.points.size()) +
                     " vertices); hfblocks needs a closed surface mesh");
  }
  std::size_t short_polygons = 0;
  std::size_t bad_indices = 0;
  std::size_t first_bad_polygon = 0;
  const auto vertex_count = static_cast<int>(soup.points.size());
  for (std::size_t p = 0; p < soup.polygons.size(); ++p) {
    if (soup.polygons[p].size() < 3) ++short_polygons;
    for (int v : soup.polygons[p]) {
      if (v < 0 || v >= vertex_count) {
        if (bad_indices++ == 0) first_bad_polygon = p;
      }
    }
  }
  if (short_polygons > 0) {
    throw InputError(name + ": " + count_of(short_polygons, "face has", "faces have") +
                     " fewer than 3 vertices");
  }
  if (bad_indices > 0) {
    throw InputError(
        name + ": " + count_of(bad_indices, "face corner refers", "face corners refer") +
        " to vertices that do not exist (first in face " + std::to_string(first_bad_polygon) +
        ", counting from 0; the file has " + std::to_string(vertex_count) + " vertices)");
  }
  std::size_t non_finite = 0;
  std::size_t first_non_finite = 0;
  for (std::size_t v = 0; v < soup.points.size(); ++v) {
    if (!soup.points[v].allFinite() && non_finite++ == 0) first_non_finite = v;
  }
  if (non_finite > 0) {
    throw InputError(name + ": " + count_of(non_finite, "vertex has", "vertices have") +
                     " non-finite coordinates (NaN or infinite; first: vertex " +
                     std::to_string(first_non_finite) + ", counting from 0)");
  }
}

}  // namespace

bool is_mesh_format(const fs::path& path) {
  const std::string extension = lower_extension(path);
  return extension == ".obj" || extension == ".off" || extension == ".stl" || extension == ".ply";
}

PolygonSoup read_polygon_soup(const fs::path& path) {
  const std::string name = path.string();
  const std::string extension = lower_extension(path);
  if (!is_mesh_format(path)) {
    throw InputError(name + ": unknown mesh format '" + extension +
                     "' (supported: " + supported_formats + ")");
  }
  const std::string content = read_whole_file(path);
  PolygonSoup soup;
  try {
    soup = parse_by_extension(extension, content);
  } catch (const format::FormatError& e) {
    throw InputError(name + ": not a valid " + upper(extension.substr(1)) + " file: " + e.what());
  }
  validate_soup(soup, name);
  return soup;
}

void write_mesh(const Mesh& mesh, const fs::path& path) {
  const std::string extension = lower_extension(path);
  std::string content;
  if (extension == ".obj") {
    content = format::write_obj(mesh);
  } else if (extension == ".off") {
    content = format::write_off(mesh);
  } else if (extension == ".stl") {
    content = format::write_stl(mesh);
  } else if (extension == ".ply") {
    content = format::write_ply(mesh);
  } else {
    throw UsageError(path.string() + ": unknown mesh format '" + extension +
                     "' (supported: " + supported_formats + ")");
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) file.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (file) file.close();
  if (!file) throw IoError("cannot write " + path.string() + ": " + std::strerror(errno));
}

}  // namespace hfb
