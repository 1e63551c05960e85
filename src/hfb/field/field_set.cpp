#include "hfb/field/field_set.hpp"

#include "hfb/core/error.hpp"

namespace hfb {

FieldSet build_fields(const Mesh& mesh, const FieldOptions& options) {
  if (!(options.overhang_degrees >= 0.0 && options.overhang_degrees < 90.0)) {
    throw UsageError("the overhang angle must be in [0, 90) degrees, got " +
                     std::to_string(options.overhang_degrees));
  }
  if (options.forbidden_value < 1 || options.forbidden_value > 1000000) {
    throw UsageError("the forbidden field value must be 1..1000000, got " +
                     std::to_string(options.forbidden_value));
  }
  FieldSet set;
  set.options = options;
  set.grid = make_grid(mesh, options.grid);
  std::vector<char> deep;
  if (options.max_height) {
    set.stats.max_height = options.max_height->in_model_units(mesh);
    DeepNodes depth = find_deep_nodes(mesh, set.grid, set.stats.max_height);
    set.stats.deep_nodes = depth.count;
    set.stats.distance_queries = depth.distance_queries;
    set.deep_points = std::move(depth.points);
    deep = std::move(depth.deep);
  }
  set.fields = build_direction_fields(mesh, set.grid, options.overhang_degrees,
                                      options.forbidden_value, deep);
  return set;
}

}  // namespace hfb
