#include "hfb/export/gltf.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

using nlohmann::json;

constexpr std::uint32_t glb_magic = 0x46546C67;  // "glTF"
constexpr std::uint32_t chunk_json = 0x4E4F534A;
constexpr std::uint32_t chunk_bin = 0x004E4942;
constexpr int float_type = 5126;
constexpr int uint32_type = 5125;
constexpr int array_buffer = 34962;
constexpr int element_array_buffer = 34963;

// Red for x, green for y, blue for z; the negative direction a lighter shade.
std::array<double, 4> direction_colour(Direction d) {
  std::array<double, 4> colour = {0.15, 0.15, 0.15, 1.0};
  colour[axis_of(d)] = 0.85;
  if (sign_of(d) < 0) {
    for (int i = 0; i < 3; ++i) colour[i] = 0.5 * colour[i] + 0.4;
  }
  return colour;
}

// Input frame, Z up -> glTF, Y up: (x, y, z) -> (x, z, -y).
Eigen::Matrix3d y_up() {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return m;
}

template <typename T>
void append(std::string& bin, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  bin.append(bytes, sizeof(T));
}

void put32(std::string& out, std::uint32_t v) {
  append(out, v);  // glb is little-endian, as every platform hfblocks builds on
}

void pad(std::string& data, char fill) {
  while (data.size() % 4 != 0) data.push_back(fill);
}

// json's destructor frees nested values through a std::vector it grows, which clang-tidy counts as
// a destructor that may throw (only on allocation failure).
struct Document {  // NOLINT(bugprone-exception-escape)
  json gltf;
  std::string bin;
};

// Positions in metres of the fabrication pose, then indices; one buffer view each.
void add_mesh(Document& doc, const LaidBlock& block, int material) {
  const std::size_t position_offset = doc.bin.size();
  std::array<double, 3> lo = {1e300, 1e300, 1e300};
  std::array<double, 3> hi = {-1e300, -1e300, -1e300};
  for (const Vec3& v : block.mesh_mm.vertices) {
    for (int k = 0; k < 3; ++k) {
      const auto metres = static_cast<float>(v[k] * 1e-3);
      append(doc.bin, metres);
      lo[k] = std::min(lo[k], static_cast<double>(metres));
      hi[k] = std::max(hi[k], static_cast<double>(metres));
    }
  }
  const std::size_t index_offset = doc.bin.size();
  for (const Triangle& f : block.mesh_mm.faces) {
    for (int v : f) append(doc.bin, static_cast<std::uint32_t>(v));
  }
  const int view = static_cast<int>(doc.gltf["bufferViews"].size());
  doc.gltf["bufferViews"].push_back({{"buffer", 0},
                                     {"byteOffset", position_offset},
                                     {"byteLength", index_offset - position_offset},
                                     {"target", array_buffer}});
  doc.gltf["bufferViews"].push_back({{"buffer", 0},
                                     {"byteOffset", index_offset},
                                     {"byteLength", doc.bin.size() - index_offset},
                                     {"target", element_array_buffer}});
  const int accessor = static_cast<int>(doc.gltf["accessors"].size());
  doc.gltf["accessors"].push_back({{"bufferView", view},
                                   {"componentType", float_type},
                                   {"count", block.mesh_mm.vertices.size()},
                                   {"type", "VEC3"},
                                   {"min", lo},
                                   {"max", hi}});
  doc.gltf["accessors"].push_back({{"bufferView", view + 1},
                                   {"componentType", uint32_type},
                                   {"count", 3 * block.mesh_mm.faces.size()},
                                   {"type", "SCALAR"}});
  doc.gltf["meshes"].push_back({{"name", block.name},
                                {"primitives",
                                 {{{"attributes", {{"POSITION", accessor}}},
                                   {"indices", accessor + 1},
                                   {"material", material},
                                   {"mode", 4}}}}});
}

// Positions are metres of the fabrication pose: the rotation of `to_assembly_mm` applies as
// it is, its translation in metres.
json node_matrix(const Eigen::Matrix4d& to_assembly_mm) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = y_up() * to_assembly_mm.topLeftCorner<3, 3>();
  m.topRightCorner<3, 1>() = 1e-3 * (y_up() * to_assembly_mm.topRightCorner<3, 1>());
  json column_major = json::array();
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) column_major.push_back(m(row, column));
  }
  return column_major;
}

}  // namespace

std::string glb_bytes(const std::vector<LaidBlock>& blocks) {
  Document doc;
  doc.gltf = {{"asset", {{"version", "2.0"}, {"generator", "hfblocks 0.1.0"}}},
              {"scene", 0},
              {"scenes", {{{"name", "assembly"}, {"nodes", json::array()}}}},
              {"nodes", json::array()},
              {"meshes", json::array()},
              {"materials", json::array()},
              {"accessors", json::array()},
              {"bufferViews", json::array()}};
  std::array<int, 6> material_of{-1, -1, -1, -1, -1, -1};
  for (Direction d : all_directions) {
    const bool used = std::any_of(blocks.begin(), blocks.end(),
                                  [&](const LaidBlock& b) { return b.direction == d; });
    if (!used) continue;
    material_of[static_cast<int>(d)] = static_cast<int>(doc.gltf["materials"].size());
    doc.gltf["materials"].push_back({{"name", "milled " + std::string(to_string(d))},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorFactor", direction_colour(d)},
                                       {"metallicFactor", 0.0},
                                       {"roughnessFactor", 0.8}}}});
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    add_mesh(doc, blocks[i], material_of[static_cast<int>(blocks[i].direction)]);
    doc.gltf["nodes"].push_back(
        {{"name", blocks[i].name}, {"mesh", i}, {"matrix", node_matrix(blocks[i].to_assembly_mm)}});
    doc.gltf["scenes"][0]["nodes"].push_back(i);
  }
  doc.gltf["buffers"] = {{{"byteLength", doc.bin.size()}}};
  if (blocks.empty()) {
    // glTF arrays may not be empty: an assembly of nothing is an empty scene.
    for (const char* key : {"nodes", "meshes", "materials", "accessors", "bufferViews", "buffers"})
      doc.gltf.erase(key);
    doc.gltf["scenes"][0].erase("nodes");
  }
  std::string text = doc.gltf.dump();
  pad(text, ' ');
  pad(doc.bin, '\0');
  std::string glb;
  put32(glb, glb_magic);
  put32(glb, 2);
  const std::size_t total = 12 + 8 + text.size() + (doc.bin.empty() ? 0 : 8 + doc.bin.size());
  put32(glb, static_cast<std::uint32_t>(total));
  put32(glb, static_cast<std::uint32_t>(text.size()));
  put32(glb, chunk_json);
  glb += text;
  if (!doc.bin.empty()) {
    put32(glb, static_cast<std::uint32_t>(doc.bin.size()));
    put32(glb, chunk_bin);
    glb += doc.bin;
  }
  return glb;
}

void write_glb(const std::vector<LaidBlock>& blocks, const std::filesystem::path& path) {
  const std::string glb = glb_bytes(blocks);
  std::ofstream file(path, std::ios::binary);
  file.write(glb.data(), static_cast<std::streamsize>(glb.size()));
  if (!file) throw IoError("cannot write '" + path.string() + "'");
}

}  // namespace hfb
