// Geomview OFF, ASCII or binary: "[ST][C][N]OFF [BINARY]", counts, vertices, faces. Vertex
// normals, colours and texture coordinates are skipped; 4D and n-dimensional variants are
// rejected.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "hfb/mesh/format_support.hpp"
#include "hfb/mesh/formats.hpp"

namespace hfb::format {
namespace {

struct OffHeader {
  bool normals = false;
  bool colours = false;
  bool texture = false;
};

OffHeader parse_keyword(std::string_view keyword, const TextScanner& scanner) {
  OffHeader header;
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") {
    scanner.fail("the file does not start with the OFF keyword");
  }
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  const auto take = [&prefix](std::string_view flag) {
    if (prefix.substr(0, flag.size()) != flag) return false;
    prefix.remove_prefix(flag.size());
    return true;
  };
  header.texture = take("ST");
  header.colours = take("C");
  header.normals = take("N");
  if (!prefix.empty())
    scanner.fail("unsupported OFF variant '" + std::string(keyword) + "' (only 3D OFF)");
  return header;
}

void check_count(std::int64_t count, std::string_view what, const TextScanner& scanner) {
  if (count < 0 || count >= std::numeric_limits<int>::max()) {
    scanner.fail("invalid number of " + std::string(what) + ": " + std::to_string(count));
  }
}

PolygonSoup parse_ascii_body(TextScanner& scanner, std::int64_t vertex_count,
                             std::int64_t face_count) {
  PolygonSoup soup;
  // Each vertex line takes at least 6 bytes: never reserve more than the file can hold.
  soup.points.reserve(
      static_cast<std::size_t>(std::min<std::int64_t>(vertex_count, scanner.remaining() / 6)));
  std::int64_t i = 0;
  try {
    for (; i < vertex_count; ++i) {
      const double x = scanner.number("a vertex x coordinate");
      const double y = scanner.line_number("a vertex y coordinate");
      const double z = scanner.line_number("a vertex z coordinate");
      soup.points.emplace_back(x, y, z);
      scanner.next_line();
    }
    soup.polygons.reserve(
        static_cast<std::size_t>(std::min<std::int64_t>(face_count, scanner.remaining() / 8)));
    for (i = 0; i < face_count; ++i) {
      const std::int64_t size = scanner.integer("a face size");
      if (size < 0 || static_cast<std::uint64_t>(size) > scanner.remaining()) {
        scanner.fail("invalid face size " + std::to_string(size));
      }
      std::vector<int>& polygon = soup.polygons.emplace_back();
      for (std::int64_t k = 0; k < size; ++k) {
        const std::int64_t index = scanner.line_integer("a vertex index");
        polygon.push_back(index >= 0 && index < vertex_count ? static_cast<int>(index) : -1);
      }
      scanner.next_line();  // skips optional face colours
    }
  } catch (const FormatError& e) {
    const bool in_faces = static_cast<std::int64_t>(soup.points.size()) == vertex_count;
    throw FormatError(std::string(e.what()) + " (reading " + (in_faces ? "face " : "vertex ") +
                      std::to_string(i) + " of " +
                      std::to_string(in_faces ? face_count : vertex_count) + ")");
  }
  return soup;
}

PolygonSoup parse_binary_body(std::string_view bytes, const OffHeader& header) {
  ByteReader reader(bytes, /*big_endian=*/true);
  const std::int32_t vertex_count = reader.read<std::int32_t>("the vertex count");
  const std::int32_t face_count = reader.read<std::int32_t>("the face count");
  reader.read<std::int32_t>("the edge count");
  if (vertex_count < 0 || face_count < 0) throw FormatError("negative vertex or face count");
  const std::size_t vertex_floats =
      3 + (header.normals ? 3 : 0) + (header.colours ? 4 : 0) + (header.texture ? 2 : 0);
  // A face takes at least 20 bytes (size, three indices, colour count).
  const std::uint64_t needed = static_cast<std::uint64_t>(vertex_count) * vertex_floats * 4 +
                               static_cast<std::uint64_t>(face_count) * 20;
  if (needed > reader.remaining()) {
    throw FormatError("the header declares " + std::to_string(vertex_count) + " vertices and " +
                      std::to_string(face_count) + " faces (at least " + std::to_string(needed) +
                      " bytes) but only " + std::to_string(reader.remaining()) + " bytes follow");
  }
  PolygonSoup soup;
  soup.points.reserve(vertex_count);
  for (std::int32_t i = 0; i < vertex_count; ++i) {
    const float x = reader.read<float>("a vertex");
    const float y = reader.read<float>("a vertex");
    const float z = reader.read<float>("a vertex");
    soup.points.emplace_back(x, y, z);
    reader.skip((vertex_floats - 3) * 4, "vertex attributes");
  }
  soup.polygons.reserve(face_count);
  for (std::int32_t i = 0; i < face_count; ++i) {
    const std::int32_t size = reader.read<std::int32_t>("a face size");
    if (size < 0) throw FormatError("face " + std::to_string(i) + " has negative size");
    reader.require(static_cast<std::uint64_t>(size) * 4, "a face");
    std::vector<int>& polygon = soup.polygons.emplace_back();
    for (std::int32_t k = 0; k < size; ++k) {
      const std::int32_t index = reader.read<std::int32_t>("a vertex index");
      polygon.push_back(index < vertex_count ? index : -1);
    }
    const std::int32_t colours = reader.read<std::int32_t>("a face colour count");
    if (colours < 0)
      throw FormatError("face " + std::to_string(i) + " has a negative colour count");
    reader.skip(static_cast<std::size_t>(colours) * 4, "face colours");
  }
  return soup;
}

}  // namespace

PolygonSoup parse_off(std::string_view text) {
  TextScanner scanner(text, '#');
  const OffHeader header = parse_keyword(scanner.token(), scanner);
  const std::string_view next = scanner.line_token();
  if (next == "BINARY") return parse_binary_body(scanner.rest_after_line(), header);
  const std::optional<std::int64_t> counted = parse_integer(next);
  if (!next.empty() && !counted)
    scanner.fail("expected the vertex count, found '" + std::string(next.substr(0, 40)) + "'");
  const std::int64_t vertex_count = counted ? *counted : scanner.integer("the vertex count");
  const std::int64_t face_count = scanner.integer("the face count");
  check_count(vertex_count, "vertices", scanner);
  check_count(face_count, "faces", scanner);
  scanner.next_line();  // the edge count, when present, is not used
  return parse_ascii_body(scanner, vertex_count, face_count);
}

std::string write_off(const Mesh& mesh) {
  std::string out = "OFF\n";
  out.reserve(40 * mesh.vertices.size() + 24 * mesh.faces.size() + 32);
  append_integer(out, static_cast<std::int64_t>(mesh.vertices.size()));
  out += ' ';
  append_integer(out, static_cast<std::int64_t>(mesh.faces.size()));
  out += " 0\n";
  for (const Vec3& p : mesh.vertices) {
    append_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : mesh.faces) {
    out += '3';
    append_triangle(out, t, 0);
    out += '\n';
  }
  return out;
}

}  // namespace hfb::format
