// The shapes by name, for the CLI (`hfblocks generate`) and for scripts: each shape's
// parameters are the fields of its options struct in shapes.hpp, given as text.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb::shapes {

struct ShapeParameter {
  std::string name;           ///< as in the options struct, e.g. "resolution"
  std::string default_value;  ///< as text, e.g. "16" or "0.5"
  std::string description;    ///< meaning, unit and range
};

struct ShapeInfo {
  std::string name;  ///< e.g. "l-shape"
  std::string description;
  std::vector<ShapeParameter> parameters;
};

/// Every shape, in a fixed order.
std::vector<ShapeInfo> list_shapes();

/// Builds shape `name` with the given parameters (name -> value as text); parameters not
/// given keep their defaults. Throws UsageError for an unknown shape or parameter (the message
/// lists the valid ones), a value that is not a number of the parameter's type, or a value
/// out of range.
Mesh generate_shape(const std::string& name, const std::map<std::string, std::string>& parameters);

}  // namespace hfb::shapes
