#include "hfb/mesh/load.hpp"

#include "hfb/core/error.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/triangulate.hpp"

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
  if (!loaded.check.usable())
    throw InputError(path.string() + ": " + describe_problems(loaded.check));
  return loaded;
}

}  // namespace hfb
