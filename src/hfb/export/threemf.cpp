#include "hfb/export/threemf.hpp"

#include <charconv>

#include "hfb/export/zip.hpp"

namespace hfb {
namespace {

constexpr const char* content_types_xml =
    R"(<?xml version="1.0" encoding="UTF-8"?>
<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">
  <Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>
  <Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>
</Types>
)";

constexpr const char* relationships_xml =
    R"(<?xml version="1.0" encoding="UTF-8"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">
  <Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>
</Relationships>
)";

// The shortest decimal that reads back as the same double (3MF's ST_Number allows exponents).
void put_number(std::string& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  out.append(text, result.ptr);
}

void put_mesh(std::string& out, const Mesh& mesh) {
  out += "      <mesh>\n        <vertices>\n";
  for (const Vec3& v : mesh.vertices) {
    out += "          <vertex x=\"";
    put_number(out, v.x());
    out += "\" y=\"";
    put_number(out, v.y());
    out += "\" z=\"";
    put_number(out, v.z());
    out += "\"/>\n";
  }
  out += "        </vertices>\n        <triangles>\n";
  for (const Triangle& f : mesh.faces) {
    out += "          <triangle v1=\"" + std::to_string(f[0]) + "\" v2=\"" + std::to_string(f[1]) +
           "\" v3=\"" + std::to_string(f[2]) + "\"/>\n";
  }
  out += "        </triangles>\n      </mesh>\n";
}

// 3MF multiplies row vectors from the left, [x y z 1] * M with M's last row the translation:
// "m00 m01 m02 m10 ... m32" is the transpose of the rotation, row by row, then the translation.
std::string transform_attribute(const Eigen::Matrix4d& t) {
  std::string out;
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 3; ++row) {
      if (!out.empty()) out += ' ';
      put_number(out, t(row, column));
    }
  }
  return out;
}

}  // namespace

std::string threemf_model_xml(const std::vector<LaidBlock>& blocks) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<model unit=\"millimeter\" xml:lang=\"en-US\" "
      "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
      "  <metadata name=\"Application\">hfblocks 0.1.0</metadata>\n"
      "  <resources>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    xml += "    <object id=\"" + std::to_string(i + 1) + "\" type=\"model\" name=\"" +
           blocks[i].name + "\">\n";
    put_mesh(xml, blocks[i].mesh_mm);
    xml += "    </object>\n";
  }
  xml += "  </resources>\n  <build>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    xml += "    <item objectid=\"" + std::to_string(i + 1) + "\" transform=\"" +
           transform_attribute(blocks[i].to_assembly_mm) + "\"/>\n";
  }
  xml += "  </build>\n</model>\n";
  return xml;
}

void write_threemf(const std::vector<LaidBlock>& blocks, const std::filesystem::path& path) {
  write_zip({{"[Content_Types].xml", content_types_xml},
             {"_rels/.rels", relationships_xml},
             {"3D/3dmodel.model", threemf_model_xml(blocks)}},
            path);
}

}  // namespace hfb
