// PLY (ASCII, binary little- or big-endian): the "vertex" element's x, y, z and the "face"
// element's vertex_indices (or vertex_index) list. Other elements and properties are read
// past. Declared counts are checked against the bytes that follow before anything is
// allocated.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hfb/mesh/format_support.hpp"
#include "hfb/mesh/formats.hpp"

namespace hfb::format {
namespace {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  ///< of the value, or of the list items
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, little_endian, big_endian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
};

std::optional<PlyType> parse_type(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, PlyType>, 16> names = {{
      {"char", PlyType::int8},
      {"int8", PlyType::int8},
      {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},
      {"short", PlyType::int16},
      {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},
      {"uint16", PlyType::uint16},
      {"int", PlyType::int32},
      {"int32", PlyType::int32},
      {"uint", PlyType::uint32},
      {"uint32", PlyType::uint32},
      {"float", PlyType::float32},
      {"float32", PlyType::float32},
      {"double", PlyType::float64},
      {"float64", PlyType::float64},
  }};
  for (const auto& [text, type] : names) {
    if (text == name) return type;
  }
  return std::nullopt;
}

std::size_t size_of(PlyType type) {
  static constexpr std::array<std::size_t, 8> sizes = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(type)];
}

PlyType required_type(std::string_view name, const TextScanner& scanner) {
  const std::optional<PlyType> type = parse_type(name);
  if (!type) scanner.fail("unknown PLY property type '" + std::string(name.substr(0, 40)) + "'");
  return *type;
}

PlyHeader parse_header(TextScanner& scanner) {
  if (scanner.line_token() != "ply" || !scanner.line_token().empty()) {
    scanner.fail("the file does not start with the line 'ply'");
  }
  PlyHeader header;
  bool has_format = false;
  while (scanner.next_line()) {
    const std::string_view keyword = scanner.line_token();
    if (keyword == "end_header") {
      if (!has_format) scanner.fail("no 'format' line in the PLY header");
      return header;
    }
    if (keyword == "format") {
      const std::string_view encoding = scanner.line_token();
      if (encoding == "ascii") {
        header.encoding = PlyEncoding::ascii;
      } else if (encoding == "binary_little_endian") {
        header.encoding = PlyEncoding::little_endian;
      } else if (encoding == "binary_big_endian") {
        header.encoding = PlyEncoding::big_endian;
      } else {
        scanner.fail("unknown PLY format '" + std::string(encoding.substr(0, 40)) + "'");
      }
      has_format = true;
    } else if (keyword == "element") {
      PlyElement& element = header.elements.emplace_back();
      element.name = scanner.line_token();
      const std::int64_t count = scanner.line_integer("an element count");
      if (count < 0) scanner.fail("negative element count");
      element.count = static_cast<std::uint64_t>(count);
    } else if (keyword == "property") {
      if (header.elements.empty()) scanner.fail("'property' before any 'element'");
      PlyProperty property;
      std::string_view type_name = scanner.line_token();
      if (type_name == "list") {
        property.is_list = true;
        property.count_type = required_type(scanner.line_token(), scanner);
        if (property.count_type == PlyType::float32 || property.count_type == PlyType::float64) {
          scanner.fail("a PLY list count must have an integer type");
        }
        type_name = scanner.line_token();
      }
      property.type = required_type(type_name, scanner);
      property.name = scanner.line_token();
      header.elements.back().properties.push_back(property);
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      scanner.fail("unexpected '" + std::string(keyword.substr(0, 40)) + "' in the PLY header");
    }
  }
  scanner.fail("the PLY header has no 'end_header' line");
}

/// Reads ASCII PLY values, one token each.
class AsciiValues {
 public:
  explicit AsciiValues(TextScanner& scanner) : scanner_(scanner) {}
  double scalar(PlyType /*type*/) { return scanner_.number("a PLY value"); }
  /// Throws unless `bytes` more bytes could follow (the last value needs no separator).
  void require(std::uint64_t bytes, std::string_view what) const {
    if (bytes > remaining()) {
      scanner_.fail(std::string(what) + " needs at least " + std::to_string(bytes) +
                    " bytes but only " + std::to_string(scanner_.remaining()) + " follow");
    }
  }
  /// Smallest size of one value in the file.
  static std::uint64_t min_bytes(PlyType /*type*/) { return 2; }
  [[nodiscard]] std::uint64_t remaining() const { return scanner_.remaining() + 1; }

 private:
  TextScanner& scanner_;
};

/// Reads binary PLY values of their declared types.
class BinaryValues {
 public:
  BinaryValues(std::string_view bytes, bool big_endian) : reader_(bytes, big_endian) {}
  double scalar(PlyType type) {
    switch (type) {
      case PlyType::int8:
        return reader_.read<std::int8_t>("a PLY value");
      case PlyType::uint8:
        return reader_.read<std::uint8_t>("a PLY value");
      case PlyType::int16:
        return reader_.read<std::int16_t>("a PLY value");
      case PlyType::uint16:
        return reader_.read<std::uint16_t>("a PLY value");
      case PlyType::int32:
        return reader_.read<std::int32_t>("a PLY value");
      case PlyType::uint32:
        return reader_.read<std::uint32_t>("a PLY value");
      case PlyType::float32:
        return reader_.read<float>("a PLY value");
      case PlyType::float64:
        return reader_.read<double>("a PLY value");
    }
    return 0.0;
  }
  void require(std::uint64_t count, std::string_view what) const { reader_.require(count, what); }
  static std::uint64_t min_bytes(PlyType type) { return size_of(type); }
  [[nodiscard]] std::uint64_t remaining() const { return reader_.remaining(); }

 private:
  ByteReader reader_;
};

/// Fewest bytes one item of `element` can take.
template <class Values>
std::uint64_t min_item_bytes(const PlyElement& element) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& p : element.properties)
    bytes += Values::min_bytes(p.is_list ? p.count_type : p.type);
  return bytes;
}

int property_index(const PlyElement& element, std::initializer_list<std::string_view> names,
                   bool list) {
  for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
    const PlyProperty& p = element.properties[i];
    for (std::string_view name : names) {
      if (p.name == name && p.is_list == list) return i;
    }
  }
  return -1;
}

int to_index(double value) {
  const bool valid =
      value >= 0 && value < std::numeric_limits<int>::max() && value == std::floor(value);
  return valid ? static_cast<int>(value) : -1;
}

template <class Values>
void read_element(const PlyElement& element, Values& values, PolygonSoup& soup) {
  const bool is_vertex = element.name == "vertex";
  const bool is_face = element.name == "face";
  const std::array<int, 3> xyz = {property_index(element, {"x"}, false),
                                  property_index(element, {"y"}, false),
                                  property_index(element, {"z"}, false)};
  const int indices = property_index(element, {"vertex_indices", "vertex_index"}, true);
  if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
    throw FormatError("the vertex element has no x, y and z");
  if (is_face && indices < 0) throw FormatError("the face element has no vertex_indices list");
  if (element.properties.empty()) return;
  if (is_vertex) soup.points.reserve(element.count);
  if (is_face) soup.polygons.reserve(element.count);
  Vec3 point = Vec3::Zero();
  for (std::uint64_t item = 0; item < element.count; ++item) {
    for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
      const PlyProperty& property = element.properties[k];
      if (!property.is_list) {
        const double value = values.scalar(property.type);
        for (int axis = 0; axis < 3; ++axis) {
          if (k == xyz[axis]) point[axis] = value;
        }
        continue;
      }
      const int count = to_index(values.scalar(property.count_type));
      if (count < 0)
        throw FormatError("invalid list size in " + element.name + " " + std::to_string(item));
      values.require(std::uint64_t(count) * Values::min_bytes(property.type), "a list");
      std::vector<int>* polygon = is_face && k == indices ? &soup.polygons.emplace_back() : nullptr;
      for (int i = 0; i < count; ++i) {
        const double value = values.scalar(property.type);
        if (polygon != nullptr) polygon->push_back(to_index(value));
      }
    }
    if (is_vertex) soup.points.push_back(point);
  }
}

template <class Values>
PolygonSoup read_body(const PlyHeader& header, Values values) {
  std::uint64_t needed = 0;
  for (const PlyElement& element : header.elements) {
    const std::uint64_t item = min_item_bytes<Values>(element);
    const bool overflows =
        item > 0 && element.count > std::numeric_limits<std::uint64_t>::max() / item;
    needed += overflows ? std::numeric_limits<std::uint64_t>::max() / 2 : element.count * item;
    if (overflows || needed > values.remaining()) {
      throw FormatError(
          "the header declares " + std::to_string(element.count) + " " + element.name +
          " elements (at least " + (overflows ? std::string("2^64") : std::to_string(needed)) +
          " bytes in all) but only " + std::to_string(values.remaining()) + " bytes follow");
    }
  }
  PolygonSoup soup;
  for (const PlyElement& element : header.elements) read_element(element, values, soup);
  return soup;
}

}  // namespace

PolygonSoup parse_ply(std::string_view bytes) {
  TextScanner scanner(bytes);
  const PlyHeader header = parse_header(scanner);
  if (header.encoding == PlyEncoding::ascii) {
    scanner.next_line();
    return read_body(header, AsciiValues(scanner));
  }
  return read_body(
      header, BinaryValues(scanner.rest_after_line(), header.encoding == PlyEncoding::big_endian));
}

std::string write_ply(const Mesh& mesh) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by hfblocks\nelement vertex ";
  append_integer(out, static_cast<std::int64_t>(mesh.vertices.size()));
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_integer(out, static_cast<std::int64_t>(mesh.faces.size()));
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + 24 * mesh.vertices.size() + 13 * mesh.faces.size());
  for (const Vec3& p : mesh.vertices) {
    for (int i = 0; i < 3; ++i) append_little_endian(out, p[i]);
  }
  for (const Triangle& t : mesh.faces) {
    append_little_endian(out, std::uint8_t{3});
    for (int v : t) append_little_endian(out, std::int32_t{v});
  }
  return out;
}

}  // namespace hfb::format
