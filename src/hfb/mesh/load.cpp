#include "hfb/mesh/load.hpp"

#include <string>

#include "hfb/core/error.hpp"
#include "hfb/mesh/holes.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/scan_repair.hpp"
#include "hfb/mesh/separate.hpp"
#include "hfb/mesh/triangulate.hpp"
#include "hfb/mesh/unite.hpp"

namespace hfb {
namespace {

// Parts that touch at shared edges or vertices, each given its own vertices, so that they can be
// united like parts that pass through each other; `mesh` and `check` are left as they are
// when that does not give parts to unite.
void separate_touching(Mesh& mesh, SolidCheck& check) {
  if (check.non_manifold_edges == 0 && check.non_manifold_vertices == 0) return;
  SeparatedParts separated = separate_touching_parts(mesh);
  if (separated.vertices_copied == 0) return;
  SolidCheck separated_check = check_solid(separated.mesh);
  if (!parts_can_be_united(separated_check)) return;
  mesh = std::move(separated.mesh);
  check = std::move(separated_check);
}

// Closes the holes and checks again; the faces added change nothing else that was repaired.
void fill_holes_of(LoadedMesh& loaded) {
  const HoleFilling filling = fill_holes(loaded.mesh);
  loaded.report.holes_filled += filling.holes_filled;
  loaded.report.hole_faces_added += filling.faces_added;
  loaded.check = check_solid(loaded.mesh);
}

// Cuts out the non-manifold spots within parts (those between parts that touch are left to
// uniting) and closes the cut, then the holes the cut reached if they are to be filled.
void cut_non_manifold_of(LoadedMesh& loaded, const LoadOptions& options) {
  const auto spots = [&] {
    const SolidCheck& check = loaded.check;
    return check.non_manifold_edges + check.misoriented_edges + check.non_manifold_vertices;
  };
  if (spots() == 0) return;
  if (options.unite_parts) separate_touching(loaded.mesh, loaded.check);
  if (spots() == 0) return;
  const NonManifoldCut cut = cut_out_non_manifold(loaded.mesh);
  loaded.report.non_manifold_cut = cut.edges + cut.vertices;
  loaded.report.cut_faces_removed = cut.faces_removed;
  loaded.report.cut_faces_added = cut.faces_added;
  loaded.check = check_solid(loaded.mesh);
  if (options.fill_holes && loaded.check.boundary_edges > 0) fill_holes_of(loaded);
}

// Cuts out non-manifold spots, removes specks, then remeshes faces of one part that cross each
// other apart (which can leave new specks), and checks again.
void repair_scan_of(LoadedMesh& loaded, const LoadOptions& options) {
  cut_non_manifold_of(loaded, options);
  const double speck_fraction = options.speck_fraction;
  const auto remove_and_count_specks = [&] {
    const SpeckRemoval specks = remove_specks(loaded.mesh, speck_fraction);
    loaded.report.specks_removed += specks.specks_removed;
    loaded.report.speck_faces_removed += specks.faces_removed;
    return specks.specks_removed > 0;
  };
  if (remove_and_count_specks()) loaded.check = check_solid(loaded.mesh);
  const int crossing = loaded.check.intersecting_face_pairs_within_components;
  if (crossing == 0) return;
  Mesh repaired = loaded.mesh;
  if (!remove_self_intersections(repaired)) return;
  loaded.mesh = std::move(repaired);
  remove_and_count_specks();
  loaded.check = check_solid(loaded.mesh);
  loaded.report.self_intersections_removed =
      crossing - loaded.check.intersecting_face_pairs_within_components;
}

// What a refusal adds about holes: that they can be filled, or what filling did.
std::string about_holes(const LoadedMesh& loaded, const LoadOptions& options) {
  const int filled = loaded.report.holes_filled;
  if (filled > 0) {
    const int faces = loaded.report.hole_faces_added;
    return " (after " + std::to_string(filled) + (filled == 1 ? " hole was" : " holes were") +
           " closed by " + std::to_string(faces) + (faces == 1 ? " triangle)" : " triangles)");
  }
  if (loaded.check.boundary_edges == 0 || options.repair == RepairMode::strict) return {};
  return options.fill_holes ? " (no hole could be closed: each boundary passes a vertex twice or "
                              "the mesh is also non-manifold)"
                            : " (--fill-holes closes holes with triangles on their boundaries)";
}

// What a refusal adds about the repairs for scans: that they may help, or what they did.
std::string about_scan(const LoadedMesh& loaded, const LoadOptions& options) {
  const SolidCheck& check = loaded.check;
  const bool scan_defects = check.intersecting_face_pairs_within_components > 0 ||
                            check.misoriented_components() > 0 || check.non_manifold_edges > 0 ||
                            check.misoriented_edges > 0 || check.non_manifold_vertices > 0;
  if (!scan_defects || options.repair == RepairMode::strict) return {};
  if (!options.repair_scan) {
    return " (--repair-scan cuts out non-manifold spots within a part and closes them again, "
           "remeshes a part that passes through itself and removes specks, as raw and decimated "
           "scans have)";
  }
  const RepairReport& r = loaded.report;
  return " (after --repair-scan cut out " + std::to_string(r.non_manifold_cut) +
         " non-manifold edge(s) and vertices, removed " + std::to_string(r.specks_removed) +
         " speck(s) and " + std::to_string(r.self_intersections_removed) + " self-intersection(s))";
}

}  // namespace

LoadedMesh load_solid(const std::filesystem::path& path, const LoadOptions& options) {
  const PolygonSoup soup = read_polygon_soup(path);
  LoadedMesh loaded;
  int triangulated = 0;
  try {
    loaded.mesh = triangulate_polygons(soup, &triangulated);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  loaded.report = repair_solid(loaded.mesh, options.repair);
  loaded.report.polygons_triangulated = triangulated;
  loaded.check = check_solid(loaded.mesh);
  if (options.fill_holes && options.repair == RepairMode::fix_harmless &&
      loaded.check.boundary_edges > 0) {
    fill_holes_of(loaded);
  }
  if (options.repair_scan && options.repair == RepairMode::fix_harmless) {
    repair_scan_of(loaded, options);
  }
  const bool unite = options.repair == RepairMode::fix_harmless && options.unite_parts;
  if (!loaded.check.usable() && unite) {
    const SolidCheck as_read = loaded.check;
    separate_touching(loaded.mesh, loaded.check);
    if (parts_can_be_united(loaded.check)) {
      if (std::optional<UnitedParts> united = unite_intersecting_parts(loaded.mesh, loaded.check)) {
        loaded.mesh = std::move(united->mesh);
        loaded.report.parts_united = united->parts_united;
        loaded.check = std::move(united->check);
      } else {
        throw InputError(path.string() + ": " + describe_problems(as_read) +
                         " (tried here: their exact union is no closed 2-manifold solid, as when "
                         "parts touch along an edge or at a point)");
      }
    }
  }
  if (!loaded.check.usable()) {
    throw InputError(path.string() + ": " + describe_problems(loaded.check) +
                     about_holes(loaded, options) + about_scan(loaded, options));
  }
  return loaded;
}

}  // namespace hfb
