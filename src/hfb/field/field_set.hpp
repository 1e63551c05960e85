// Everything the paper's growth method needs from the field stage (paper 4.2.1): the grid,
// the six direction fields and, under a height limit, the deep points.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "hfb/field/depth.hpp"
#include "hfb/field/direction_field.hpp"
#include "hfb/field/grid.hpp"

namespace hfb {

struct FieldOptions {
  GridOptions grid;
  /// Overhang allowed for support-free printing, degrees (0 = strict height fields, 0..89).
  /// Must equal the growth stage's, which decides validity exactly.
  double overhang_degrees = 0.0;
  /// The node value standing for the paper's "infinity", in units of the -1 reward of a
  /// millable node (integer, 1..10^6). The reference used 800 against -10: 80 here.
  int forbidden_value = 80;
  /// Maximal block height (`--max-height`); nullopt: unlimited.
  std::optional<MaxHeight> max_height;
};

struct FieldStats {
  double max_height = 0.0;   ///< the limit in model units (0: none)
  int deep_nodes = 0;        ///< nodes deeper than max_height
  int distance_queries = 0;  ///< exact distances the depth classification needed
};

struct FieldSet {
  FieldOptions options;
  Grid grid;
  std::array<DirectionField, 6> fields;  ///< indexed by Direction
  /// Points no box may hold in its open interior (see DeepNodes::points); empty without a
  /// height limit. Pass them to grow_candidates.
  std::vector<Vec3> deep_points;
  FieldStats stats;

  [[nodiscard]] const DirectionField& operator[](Direction d) const {
    return fields[static_cast<int>(d)];
  }
};

/// Builds the grid, the depth classification when a height limit is set, and the six fields.
/// Throws UsageError for options out of range.
FieldSet build_fields(const Mesh& mesh, const FieldOptions& options);

}  // namespace hfb
