#include "hfb/mesh/load.hpp"

#include "hfb/core/error.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/triangulate.hpp"
#include "hfb/mesh/unite.hpp"

namespace hfb {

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
  if (!loaded.check.usable() && options.repair == RepairMode::fix_harmless && options.unite_parts &&
      parts_can_be_united(loaded.check)) {
    if (std::optional<UnitedParts> united = unite_intersecting_parts(loaded.mesh, loaded.check)) {
      loaded.mesh = std::move(united->mesh);
      loaded.report.parts_united = united->parts_united;
      loaded.check = std::move(united->check);
    } else {
      throw InputError(path.string() + ": " + describe_problems(loaded.check) +
                       " (tried here: their exact union is no closed 2-manifold solid, as when "
                       "parts touch along an edge or at a point)");
    }
  }
  if (!loaded.check.usable())
    throw InputError(path.string() + ": " + describe_problems(loaded.check));
  return loaded;
}

}  // namespace hfb
