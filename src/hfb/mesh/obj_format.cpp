// Wavefront OBJ: "v x y z ..." and "f i j k ..." lines (indices from 1, negative ones count
// back from the latest vertex, "i/t/n" forms allowed). Other statements are ignored.
#include <limits>

#include "hfb/mesh/format_support.hpp"
#include "hfb/mesh/formats.hpp"

namespace hfb::format {
namespace {

/// 0-based index of one "i", "i/t", "i//n" or "i/t/n" corner; -1 when it names no vertex.
int corner_index(std::string_view corner, std::size_t vertex_count, const TextScanner& scanner) {
  const std::optional<std::int64_t> index = parse_integer(corner.substr(0, corner.find('/')));
  if (!index)
    scanner.fail("expected a vertex index, found '" + std::string(corner.substr(0, 40)) + "'");
  const auto count = static_cast<std::int64_t>(vertex_count);
  const std::int64_t zero_based = *index > 0 ? *index - 1 : count + *index;
  if (*index == 0 || zero_based < 0 || zero_based >= std::numeric_limits<int>::max()) return -1;
  return static_cast<int>(zero_based);
}

}  // namespace

PolygonSoup parse_obj(std::string_view text) {
  PolygonSoup soup;
  TextScanner scanner(text, '#');
  do {
    const std::string_view keyword = scanner.line_token();
    if (keyword == "v") {
      const double x = scanner.line_number("a vertex x coordinate");
      const double y = scanner.line_number("a vertex y coordinate");
      const double z = scanner.line_number("a vertex z coordinate");
      soup.points.emplace_back(x, y, z);  // further values (w or colours) are ignored
    } else if (keyword == "f") {
      std::vector<int>& polygon = soup.polygons.emplace_back();
      for (std::string_view corner = scanner.line_token(); !corner.empty();
           corner = scanner.line_token()) {
        polygon.push_back(corner_index(corner, soup.points.size(), scanner));
      }
    }
  } while (scanner.next_line());
  return soup;
}

std::string write_obj(const Mesh& mesh) {
  std::string out = "# written by hfblocks\n";
  out.reserve(out.size() + 40 * mesh.vertices.size() + 24 * mesh.faces.size());
  for (const Vec3& p : mesh.vertices) {
    out += "v ";
    append_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : mesh.faces) {
    out += 'f';
    append_triangle(out, t, 1);
    out += '\n';
  }
  return out;
}

}  // namespace hfb::format
