// hfblocks info INPUT [--unit U] [--json]: read, repair and check a mesh, print its figures.
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "hfb/mesh/info.hpp"
#include "hfb/mesh/load.hpp"

#include "commands.hpp"

namespace hfb::cli {
namespace {

struct InfoArguments {
  std::string input;
  Unit unit = Unit::mm;
  bool json = false;
  LoadOptions load;
};

void add_info_command(CLI::App& root, int& exit_status) {
  CLI::App* command = root.add_subcommand(
      "info",
      "Read a mesh (.obj, .off, .stl, .ply), fix harmless defects (unreferenced or duplicate "
      "vertices, degenerate faces, inward orientation; closed parts that touch or pass "
      "through each other are united) and print faces, vertices, components, genus, bounding box, "
      "area, "
      "volume and what was fixed. Exits 3 when the mesh does not bound a usable solid (open, "
      "non-manifold, self-intersecting, nested...); --fill-holes closes the holes of an open one, "
      "--repair-scan cuts out a scan's non-manifold spots and removes its specks and "
      "self-intersections.");
  auto arguments = std::make_shared<InfoArguments>();
  command->add_option("INPUT", arguments->input, "Mesh file: .obj, .off, .stl or .ply")->required();
  add_unit_option(*command, arguments->unit);
  command->add_flag("--json", arguments->json, "Print JSON instead of text (default: text)");
  add_repair_flags(*command, arguments->load);
  command->callback([arguments, &exit_status] {
    const LoadedMesh loaded = load_solid(arguments->input, arguments->load);
    const MeshInfo info = mesh_info(loaded, arguments->input, arguments->unit);
    if (arguments->json) {
      std::cout << to_json(info).dump(2) << '\n';
    } else {
      std::cout << format_text(info);
    }
    exit_status = 0;
  });
}

const bool registered = register_command(10, add_info_command);

}  // namespace
}  // namespace hfb::cli
