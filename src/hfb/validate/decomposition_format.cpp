#include "hfb/validate/decomposition_format.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/triangulate.hpp"
#include "hfb/validate/rotation_check.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using nlohmann::json;

/// Parses one manifest; every error names the file and the field.
class ManifestParser {
 public:
  explicit ManifestParser(fs::path path) : path_(std::move(path)) {}

  DecompositionManifest parse(const json& root) const {
    if (!root.is_object()) fail("the file", "is not a JSON object");
    const json& format = field(root, "format", "format");
    if (!format.is_string() || format.get<std::string>() != "hfblocks-decomposition") {
      fail("\"format\"", "is not \"hfblocks-decomposition\"");
    }
    const json& version = field(root, "version", "version");
    if (!version.is_number_integer() || version.get<long long>() != 1) {
      fail("\"version\"", "is not 1 (the only version this hfblocks reads)");
    }
    DecompositionManifest manifest;
    manifest.input = string_field(root, "input", "input");
    const std::string unit = string_field(root, "unit", "unit");
    const std::optional<Unit> parsed_unit = parse_unit(unit);
    if (!parsed_unit) fail("\"unit\"", "is \"" + unit + "\", not one of mm, cm, m, in");
    manifest.unit = *parsed_unit;
    if (root.contains("rotation")) manifest.rotation = rotation(root["rotation"]);
    const json& blocks = field(root, "blocks", "blocks");
    if (!blocks.is_array()) fail("\"blocks\"", "is not an array");
    for (std::size_t i = 0; i < blocks.size(); ++i) manifest.blocks.push_back(block(blocks[i], i));
    if (root.contains("faithfulness")) {
      manifest.decomposed_copy =
          string_field(root["faithfulness"], "smoothed_mesh", "faithfulness.smoothed_mesh");
    }
    return manifest;
  }

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& problem) const {
    throw InputError(path_.string() + ": " + what + " " + problem);
  }

  const json& field(const json& object, const char* key, const std::string& name) const {
    if (!object.contains(key)) fail("\"" + name + "\"", "is missing");
    return object[key];
  }

  std::string string_field(const json& object, const char* key, const std::string& name) const {
    const json& value = field(object, key, name);
    if (!value.is_string()) fail("\"" + name + "\"", "is not a string");
    return value.get<std::string>();
  }

  Eigen::Matrix3d rotation(const json& rows) const {
    const auto malformed = [&] {
      fail("\"rotation\"", "is not a 3x3 array of numbers [[r00,r01,r02],...]");
    };
    if (!rows.is_array() || rows.size() != 3) malformed();
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
      if (!rows[i].is_array() || rows[i].size() != 3) malformed();
      for (int j = 0; j < 3; ++j) {
        if (!rows[i][j].is_number()) malformed();
        r(i, j) = rows[i][j].get<double>();
      }
    }
    if (const auto problem = validate_detail::rotation_problem(r)) fail("\"rotation\"", *problem);
    return r;
  }

  DecompositionBlock block(const json& entry, std::size_t index) const {
    const std::string name = "blocks[" + std::to_string(index) + "]";
    if (!entry.is_object()) fail("\"" + name + "\"", "is not an object");
    DecompositionBlock block;
    block.file = string_field(entry, "file", name + ".file");
    if (block.file.empty() || block.file.is_absolute()) {
      fail("\"" + name + ".file\"", "must be a path relative to the output folder");
    }
    const std::string direction = string_field(entry, "direction", name + ".direction");
    const std::optional<Direction> parsed = parse_direction(direction);
    if (!parsed)
      fail("\"" + name + ".direction\"", "is \"" + direction + "\", not one of +x -x +y -y +z -z");
    block.direction = *parsed;
    if (entry.contains("base")) {
      if (!entry["base"].is_number()) fail("\"" + name + ".base\"", "is not a number");
      block.base = entry["base"].get<double>();
    }
    return block;
  }

  fs::path path_;
};

}  // namespace

DecompositionManifest read_decomposition_manifest(const fs::path& outdir) {
  const fs::path path = outdir / decomposition_file_name;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(path.string() +
                     ": cannot be read; give the output folder of hfblocks decompose, "
                     "or the block files with --blocks");
  }
  json root;
  try {
    root = json::parse(file);
  } catch (const json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  return ManifestParser(path).parse(root);
}

Mesh read_block_mesh(const fs::path& path) {
  const PolygonSoup soup = read_polygon_soup(path);
  try {
    return triangulate_polygons(soup);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

std::vector<BlockInput> read_decomposition_blocks(const DecompositionManifest& manifest,
                                                  const fs::path& outdir) {
  std::vector<BlockInput> blocks;
  blocks.reserve(manifest.blocks.size());
  for (const DecompositionBlock& entry : manifest.blocks) {
    blocks.push_back({read_block_mesh(outdir / entry.file), entry.direction,
                      entry.file.generic_string(), entry.base});
  }
  return blocks;
}

}  // namespace hfb
