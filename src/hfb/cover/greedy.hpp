// The classic ratio greedy for set cover with a redundancy-removal pass (CBC's starting
// incumbent, and the answer when CBC fails), and a greedy lower bound.
#pragma once

#include <vector>

namespace hfb {

/// Greedy cover of rows 0..row_count-1 by columns (column_rows[c] = rows of column c,
/// increasing): repeatedly the column covering the most uncovered rows, ties to the higher
/// quality, then the lower index; then remove_redundant. Every row must lie in some column.
/// Returns column indices, increasing.
std::vector<int> greedy_cover(const std::vector<std::vector<int>>& column_rows, int row_count,
                              const std::vector<int>& quality);

/// Drops chosen columns whose rows are all covered by other chosen columns, trying the lowest
/// quality first, then the smaller column, then the higher index. `chosen` must cover every
/// row; it stays a cover and comes back increasing.
void remove_redundant(std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                      int row_count, const std::vector<int>& quality);

/// Tie-break by local search: while some chosen column can be replaced by one of higher
/// quality that covers every row only it covers, replace it (the highest quality, then the
/// lower index; chosen columns taken lowest quality first, then lower index). `chosen` stays a
/// cover of the same size and comes back increasing. row_columns is the transpose of
/// column_rows.
void improve_by_swaps(std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                      const std::vector<std::vector<int>>& row_columns,
                      const std::vector<int>& quality);

/// A lower bound on the size of any cover: rows no two of which share a column each need a
/// column of their own. Rows are taken greedily, fewest columns first, then lower index.
/// `rows[r]` lists the columns of row r (indices below column_count).
int disjoint_rows_bound(const std::vector<std::vector<int>>& rows, int column_count);

/// True when the chosen columns cover rows 0..row_count-1.
bool covers_all(const std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                int row_count);

}  // namespace hfb
