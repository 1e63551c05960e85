#include "hfb/export/report.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/export/direction_colours.hpp"
#include "hfb/export/viewer_assets.hpp"
#include "hfb/validate/validate.hpp"

namespace hfb {
namespace {

using nlohmann::json;

std::string base64(const std::string& bytes) {
  static constexpr char alphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t word = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      word = (word << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0U);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? alphabet[(word >> (18 - 6 * k)) & 63U] : '=';
    }
  }
  return out;
}

// Little-endian bytes of 32-bit values, as JavaScript's typed arrays read them on every
// browser platform.
void append_le32(std::string& bytes, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((value >> (8 * k)) & 0xFFU);
}

// A mesh as base64 Float32Array positions and Uint32Array triangle indices.
json mesh_json(const Mesh& mesh) {
  std::string positions;
  for (const Vec3& v : mesh.vertices) {
    for (int axis = 0; axis < 3; ++axis) {
      const auto value = static_cast<float>(v[axis]);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      append_le32(positions, bits);
    }
  }
  std::string indices;
  for (const auto& face : mesh.faces) {
    for (int corner = 0; corner < 3; ++corner) {
      append_le32(indices, static_cast<std::uint32_t>(face[corner]));
    }
  }
  return {{"positions", base64(positions)}, {"indices", base64(indices)}};
}

std::string hex(const Rgb& c) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string out = "#";
  for (const std::uint8_t channel : {c.r, c.g, c.b}) {
    out += digits[channel >> 4];
    out += digits[channel & 15];
  }
  return out;
}

json page_data(const Decomposition& d, const json& manifest) {
  json colours = json::object();
  for (Direction direction : all_directions) {
    colours[std::string(to_string(direction))] = hex(colour_of(direction));
  }
  json meshes = json::array();
  for (const Block& b : d.blocks.blocks) meshes.push_back(mesh_json(b.mesh));
  json data = {{"decomposition", manifest},
               {"colours", colours},
               {"meshes", meshes},
               {"three_version", std::string(viewer_assets::three_version())}};
  if (d.validation) data["validation_text"] = to_text(*d.validation);
  return data;
}

// Text inside <script> ends at the first "</script"; "<!--" changes how it is parsed. JSON
// has '<' only inside strings, where \u003c means the same.
std::string json_for_script(const json& data) {
  std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

bool starts_with_ignoring_case(std::string_view text, std::size_t at, std::string_view prefix) {
  if (text.size() - at < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[at + i])) != prefix[i]) return false;
  }
  return true;
}

// Script text: "</script" and "<!--" occur only in strings and comments of the scripts we
// embed, where "<\/" and "<\!" mean the same.
std::string script_text(std::string_view code) {
  std::string out;
  out.reserve(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    out += code[i];
    if (code[i] == '<' && (starts_with_ignoring_case(code, i, "</script") ||
                           starts_with_ignoring_case(code, i, "<!--"))) {
      out += '\\';
    }
  }
  return out;
}

std::string html_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Turns the embedded texts into modules: three.module.js imports './three.core.js', which a
// page opened from disk cannot fetch, so both become blob: URLs.
constexpr std::string_view loader = R"(
const text = (id) => document.getElementById(id).textContent;
const moduleUrl = (code) => URL.createObjectURL(new Blob([code], {type: 'text/javascript'}));
try {
  const core = moduleUrl(text('three-core'));
  const three = moduleUrl(text('three-module').replaceAll("'./three.core.js'", JSON.stringify(core)));
  const THREE = await import(three);
  const report = await import(moduleUrl(text('hfb-report')));
  report.start(THREE, JSON.parse(text('hfb-data')));
} catch (error) {
  document.getElementById('status').textContent = 'The 3D view could not start: ' + error;
  throw error;
}
)";

}  // namespace

std::string report_html(const Decomposition& d, const json& manifest) {
  const std::string input = manifest.value("input", std::string());
  const std::string name = std::filesystem::path(input).filename().string();
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page += "<title>hfblocks: " + html_escape(name) + "</title>\n";
  page += "<style>\n" + std::string(viewer_assets::report_css()) + "</style>\n</head>\n<body>\n";
  page += "<noscript>This report needs JavaScript for its 3D view and tables.</noscript>\n";
  page += "<div id=\"status\"></div>\n";
  page += "<script type=\"application/json\" id=\"hfb-data\">" +
          json_for_script(page_data(d, manifest)) + "</script>\n";
  page += "<script type=\"text/plain\" id=\"three-core\">" +
          script_text(viewer_assets::three_core_js()) + "</script>\n";
  page += "<script type=\"text/plain\" id=\"three-module\">" +
          script_text(viewer_assets::three_module_js()) + "</script>\n";
  page += "<script type=\"text/plain\" id=\"hfb-report\">" +
          script_text(viewer_assets::report_js()) + "</script>\n";
  page += "<script type=\"module\">" + std::string(loader) + "</script>\n</body>\n</html>\n";
  return page;
}

void write_report(const Decomposition& d, const json& manifest, const std::filesystem::path& path) {
  std::ofstream file(path, std::ios::binary);
  file << report_html(d, manifest);
  if (!file) throw IoError("cannot write '" + path.string() + "'");
}

}  // namespace hfb
