#include "hfb/mesh/info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

namespace hfb {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

std::string triple(const Vec3& v, const char* separator) {
  return number(v.x()) + separator + number(v.y()) + separator + number(v.z());
}

std::string components_text(const MeshInfo& info) {
  std::map<int, int> by_genus;
  for (const MeshInfo::Component& c : info.components) ++by_genus[c.genus];
  std::string text = std::to_string(info.components.size()) + " (";
  if (info.components.size() == 1)
    return text + "genus " + std::to_string(info.components[0].genus) + ")";
  bool first = true;
  for (const auto& [genus, count] : by_genus) {
    text += (first ? "" : ", ") + std::to_string(count) + " of genus " + std::to_string(genus);
    first = false;
  }
  return text + ")";
}

std::string fixed_text(const RepairReport& fixed) {
  if (fixed.nothing_fixed()) return "nothing";
  std::string text;
  const auto add = [&text](int count, const char* singular, const char* plural) {
    if (count == 0) return;
    text +=
        (text.empty() ? "" : ", ") + std::to_string(count) + " " + (count == 1 ? singular : plural);
  };
  add(fixed.polygons_triangulated, "polygon triangulated", "polygons triangulated");
  add(fixed.unreferenced_vertices_removed, "unreferenced vertex removed",
      "unreferenced vertices removed");
  add(fixed.duplicate_vertices_merged, "duplicate vertex merged", "duplicate vertices merged");
  add(fixed.degenerate_faces_removed, "degenerate face removed", "degenerate faces removed");
  add(fixed.opposite_faces_removed, "face between touching parts removed",
      "faces between touching parts removed");
  add(fixed.components_flipped, "inward component flipped", "inward components flipped");
  add(fixed.parts_united, "touching or intersecting part united",
      "touching or intersecting parts united");
  add(fixed.holes_filled, "hole filled", "holes filled");
  add(fixed.hole_faces_added, "face added to fill them", "faces added to fill them");
  add(fixed.self_intersections_removed, "self-intersection removed by remeshing",
      "self-intersections removed by remeshing");
  add(fixed.specks_removed, "speck removed", "specks removed");
  add(fixed.speck_faces_removed, "speck face removed", "speck faces removed");
  add(fixed.non_manifold_cut, "non-manifold edge or vertex cut out",
      "non-manifold edges and vertices cut out");
  add(fixed.cut_faces_removed, "face cut out", "faces cut out");
  add(fixed.cut_faces_added, "face added to close the cut", "faces added to close the cut");
  return text;
}

}  // namespace

MeshInfo mesh_info(const LoadedMesh& loaded, std::string file, Unit unit) {
  MeshInfo info;
  info.file = std::move(file);
  info.unit = unit;
  info.faces = loaded.check.faces;
  info.vertices = loaded.check.vertices;
  for (const ComponentCheck& c : loaded.check.components) {
    info.components.push_back({c.faces, c.vertices, c.genus().value_or(-1), c.signed_volume});
  }
  info.closed_manifold = loaded.check.closed_manifold();
  info.outward = loaded.check.misoriented_components() == 0;
  info.intersecting_face_pairs = loaded.check.intersecting_face_pairs;
  info.nested_components = static_cast<int>(loaded.check.nested_components.size());
  info.cavities =
      static_cast<int>(std::count_if(loaded.check.components.begin(), loaded.check.components.end(),
                                     [](const ComponentCheck& c) { return c.cavity_wall(); }));
  info.box = bounding_box(loaded.mesh);
  info.surface_area = surface_area(loaded.mesh);
  info.volume = signed_volume(loaded.mesh);
  info.fixed = loaded.report;
  return info;
}

std::string format_text(const MeshInfo& info) {
  const double mm = millimetres_per_unit(info.unit);
  const std::string unit(to_string(info.unit));
  std::string size = triple(info.box.extent(), " x ") + " " + unit;
  if (info.unit != Unit::mm) size += " = " + triple(info.box.extent() * mm, " x ") + " mm";
  std::string surface = info.closed_manifold ? "closed 2-manifold" : "not a closed 2-manifold";
  surface += info.outward ? ", outward oriented" : ", inward components";
  surface += info.intersecting_face_pairs == 0 ? ", no self-intersections" : ", self-intersecting";
  if (info.cavities > 0) {
    surface +=
        ", " + std::to_string(info.cavities) + (info.cavities == 1 ? " cavity" : " cavities");
  }
  if (info.nested_components > info.cavities) surface += ", parts inside cavities";
  std::string text = info.file + "\n";
  const auto line = [&text](const char* label, const std::string& value) {
    char padded[24];
    std::snprintf(padded, sizeof(padded), "  %-14s", label);
    text += padded + value + "\n";
  };
  line("faces", std::to_string(info.faces) + " triangles");
  line("vertices", std::to_string(info.vertices));
  line("components", components_text(info));
  line("surface", surface);
  line("bounding box",
       "[" + triple(info.box.lo, ", ") + "] to [" + triple(info.box.hi, ", ") + "] (" + unit + ")");
  line("size", size);
  line("surface area", number(info.surface_area * mm * mm) + " mm^2");
  line("volume", number(info.volume * mm * mm * mm) + " mm^3");
  line("fixed", fixed_text(info.fixed));
  return text;
}

nlohmann::json to_json(const MeshInfo& info) {
  const double mm = millimetres_per_unit(info.unit);
  const auto array = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json components = nlohmann::json::array();
  for (const MeshInfo::Component& c : info.components) {
    components.push_back(
        {{"faces", c.faces}, {"vertices", c.vertices}, {"genus", c.genus}, {"volume", c.volume}});
  }
  return {
      {"file", info.file},
      {"unit", std::string(to_string(info.unit))},
      {"faces", info.faces},
      {"vertices", info.vertices},
      {"components", components},
      {"closed_manifold", info.closed_manifold},
      {"outward", info.outward},
      {"intersecting_face_pairs", info.intersecting_face_pairs},
      {"nested_components", info.nested_components},
      {"cavities", info.cavities},
      {"bounding_box", {{"min", array(info.box.lo)}, {"max", array(info.box.hi)}}},
      {"size", array(info.box.extent())},
      {"size_mm", array(info.box.extent() * mm)},
      {"surface_area", info.surface_area},
      {"surface_area_mm2", info.surface_area * mm * mm},
      {"volume", info.volume},
      {"volume_mm3", info.volume * mm * mm * mm},
      {"fixed", to_json(info.fixed)},
  };
}

nlohmann::json to_json(const RepairReport& fixed) {
  return {{"polygons_triangulated", fixed.polygons_triangulated},
          {"unreferenced_vertices_removed", fixed.unreferenced_vertices_removed},
          {"duplicate_vertices_merged", fixed.duplicate_vertices_merged},
          {"degenerate_faces_removed", fixed.degenerate_faces_removed},
          {"opposite_faces_removed", fixed.opposite_faces_removed},
          {"components_flipped", fixed.components_flipped},
          {"parts_united", fixed.parts_united},
          {"holes_filled", fixed.holes_filled},
          {"hole_faces_added", fixed.hole_faces_added},
          {"self_intersections_removed", fixed.self_intersections_removed},
          {"specks_removed", fixed.specks_removed},
          {"speck_faces_removed", fixed.speck_faces_removed},
          {"non_manifold_cut", fixed.non_manifold_cut},
          {"cut_faces_removed", fixed.cut_faces_removed},
          {"cut_faces_added", fixed.cut_faces_added}};
}

}  // namespace hfb
