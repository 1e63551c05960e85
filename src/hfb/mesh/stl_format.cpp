// STL, ASCII ("solid ... facet ... vertex x y z ... endsolid") or binary (80-byte header,
// triangle count, 50 bytes per triangle). Every triangle gets its own three points; equal
// points are merged later, like the shared vertices of the other formats.
#include <cstdint>

#include "hfb/mesh/format_support.hpp"
#include "hfb/mesh/formats.hpp"

namespace hfb::format {
namespace {

constexpr std::size_t binary_header_bytes = 84;
constexpr std::size_t binary_triangle_bytes = 50;

bool starts_with_solid(std::string_view bytes) {
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  return start != std::string_view::npos && bytes.substr(start, 5) == "solid";
}

std::uint32_t declared_triangles(std::string_view bytes) {
  ByteReader reader(bytes.substr(80), /*big_endian=*/false);
  return reader.read<std::uint32_t>("the triangle count");
}

PolygonSoup parse_binary(std::string_view bytes) {
  if (bytes.size() < binary_header_bytes) {
    throw FormatError("too short for binary STL (" + std::to_string(bytes.size()) +
                      " bytes) and not ASCII STL (no 'solid' keyword)");
  }
  const std::uint32_t count = declared_triangles(bytes);
  const std::uint64_t needed = binary_header_bytes + std::uint64_t{count} * binary_triangle_bytes;
  if (needed > bytes.size()) {
    throw FormatError("binary STL header declares " + std::to_string(count) + " triangles (" +
                      std::to_string(needed) + " bytes) but the file has " +
                      std::to_string(bytes.size()) + " bytes");
  }
  ByteReader reader(bytes.substr(binary_header_bytes), /*big_endian=*/false);
  PolygonSoup soup;
  soup.points.reserve(3 * std::size_t{count});
  soup.polygons.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    reader.skip(12, "a normal");
    std::vector<int>& polygon = soup.polygons.emplace_back();
    for (int corner = 0; corner < 3; ++corner) {
      const float x = reader.read<float>("a vertex");
      const float y = reader.read<float>("a vertex");
      const float z = reader.read<float>("a vertex");
      polygon.push_back(static_cast<int>(soup.points.size()));
      soup.points.emplace_back(x, y, z);
    }
    reader.skip(2, "the attribute byte count");
  }
  return soup;
}

PolygonSoup parse_ascii(std::string_view text) {
  PolygonSoup soup;
  TextScanner scanner(text);
  std::vector<int>* facet = nullptr;
  for (std::string_view word = scanner.token(); !word.empty(); word = scanner.token()) {
    if (word == "solid" || word == "endsolid") {
      scanner.next_line();  // the rest of the line is the solid's name
    } else if (word == "facet") {
      if (facet != nullptr) scanner.fail("'facet' inside a facet");
      facet = &soup.polygons.emplace_back();
    } else if (word == "normal") {
      for (int i = 0; i < 3; ++i) scanner.number("a normal coordinate");
    } else if (word == "vertex") {
      if (facet == nullptr) scanner.fail("'vertex' outside a facet");
      const double x = scanner.number("a vertex x coordinate");
      const double y = scanner.number("a vertex y coordinate");
      const double z = scanner.number("a vertex z coordinate");
      facet->push_back(static_cast<int>(soup.points.size()));
      soup.points.emplace_back(x, y, z);
    } else if (word == "endfacet") {
      if (facet == nullptr) scanner.fail("'endfacet' without 'facet'");
      facet = nullptr;
    } else if (word != "outer" && word != "loop" && word != "endloop") {
      scanner.fail("unexpected '" + std::string(word.substr(0, 40)) + "'");
    }
  }
  if (facet != nullptr) scanner.fail("the file ends inside a facet");
  return soup;
}

}  // namespace

PolygonSoup parse_stl(std::string_view bytes) {
  // Some binary files also start with "solid": a size that matches the declared triangle
  // count exactly decides for binary.
  const bool binary_size =
      bytes.size() >= binary_header_bytes &&
      bytes.size() ==
          binary_header_bytes + std::uint64_t{declared_triangles(bytes)} * binary_triangle_bytes;
  if (starts_with_solid(bytes) && !binary_size) return parse_ascii(bytes);
  return parse_binary(bytes);
}

std::string write_stl(const Mesh& mesh) {
  std::string out(80, '\0');
  out.replace(0, 22, "binary STL by hfblocks");
  out.reserve(binary_header_bytes + binary_triangle_bytes * mesh.faces.size());
  append_little_endian(out, static_cast<std::uint32_t>(mesh.faces.size()));
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Vec3 normal = face_normal(mesh, f);
    for (int i = 0; i < 3; ++i) append_little_endian(out, static_cast<float>(normal[i]));
    for (int v : mesh.faces[f]) {
      for (int i = 0; i < 3; ++i)
        append_little_endian(out, static_cast<float>(mesh.vertices[v][i]));
    }
    append_little_endian(out, std::uint16_t{0});
  }
  return out;
}

}  // namespace hfb::format
