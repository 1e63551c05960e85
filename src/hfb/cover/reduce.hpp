// Exact reductions of a set-cover program (docs/cover.md, "Reductions"): every cover of the
// reduced program plus the forced sets is a cover of the original with the same objective, and
// an optimal one stays optimal, tie-break included.
#pragma once

#include <vector>

#include "hfb/cover/set_cover.hpp"

namespace hfb {

struct ReducedProblem {
  std::vector<int> columns;            ///< original set index of each column, increasing
  std::vector<std::vector<int>> rows;  ///< per row, the positions in `columns`, increasing
  std::vector<int> forced;             ///< original sets in every cover, increasing
  ReductionStats stats;
};

/// `quality[s]` is set s's quantised preference (larger is better; all 0 without tie-break):
/// a column only dominates another of no greater quality. `element_sets[e]` lists the sets
/// covering element e, increasing, none empty. With apply false the program is returned as is.
ReducedProblem reduce_cover(std::vector<std::vector<int>> element_sets, int set_count,
                            const std::vector<int>& quality, bool apply);

/// The transpose of `lists` (item -> the lists containing it), each increasing.
std::vector<std::vector<int>> transpose(const std::vector<std::vector<int>>& lists, int item_count);

}  // namespace hfb
