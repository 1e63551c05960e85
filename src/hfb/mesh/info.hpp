// The figures `hfblocks info` prints about a loaded mesh, as text or JSON.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hfb/core/geometry.hpp"
#include "hfb/core/units.hpp"
#include "hfb/mesh/load.hpp"

namespace hfb {

struct MeshInfo {
  struct Component {
    int faces = 0;
    int vertices = 0;
    int genus = 0;
    double volume = 0.0;  ///< model units^3
  };

  std::string file;
  Unit unit = Unit::mm;  ///< what one model unit is
  int faces = 0;
  int vertices = 0;
  std::vector<Component> components;
  bool closed_manifold = false;
  bool outward = false;  ///< every component faces away from the material
  int intersecting_face_pairs = 0;
  int nested_components = 0;  ///< (inner, outer) pairs
  int cavities = 0;           ///< components inside an odd number of others
  Box box;                    ///< model units
  double surface_area = 0.0;  ///< model units^2
  double volume = 0.0;        ///< model units^3
  RepairReport fixed;
};

/// Figures of a mesh accepted by load_solid; `file` is only used as a label.
MeshInfo mesh_info(const LoadedMesh& loaded, std::string file, Unit unit);

/// A short human-readable report, sizes in model units and millimetres.
std::string format_text(const MeshInfo& info);
/// The same figures for programs; lengths in model units plus *_mm fields.
nlohmann::json to_json(const MeshInfo& info);
/// What was fixed, one count per repair (the "fixed" of to_json(MeshInfo)).
nlohmann::json to_json(const RepairReport& fixed);

}  // namespace hfb
