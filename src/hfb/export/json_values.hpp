// Geometry as JSON values, shared by the files the export stage writes.
#pragma once

#include <nlohmann/json.hpp>

#include "hfb/core/geometry.hpp"

namespace hfb {

/// [x, y, z].
inline nlohmann::json vector_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace hfb
