#include "hfb/cover/greedy.hpp"

#include <algorithm>
#include <cassert>
#include <queue>
#include <tuple>

namespace hfb {

std::vector<int> greedy_cover(const std::vector<std::vector<int>>& column_rows, int row_count,
                              const std::vector<int>& quality) {
  const int column_count = static_cast<int>(column_rows.size());
  std::vector<char> covered(row_count, 0);
  const auto gain_of = [&](int c) {
    return static_cast<int>(std::count_if(column_rows[c].begin(), column_rows[c].end(),
                                          [&](int r) { return !covered[r]; }));
  };
  // Lazy evaluation: gains only shrink, so a column whose refreshed key still beats every
  // stored key is the eager greedy's choice. Keys: (gain, quality, -index).
  using Key = std::tuple<int, int, int>;
  std::priority_queue<Key> queue;
  for (int c = 0; c < column_count; ++c) {
    if (!column_rows[c].empty())
      queue.emplace(static_cast<int>(column_rows[c].size()), quality[c], -c);
  }
  std::vector<int> chosen;
  int uncovered = row_count;
  while (uncovered > 0) {
    assert(!queue.empty());  // every row lies in some column
    const auto [stored_gain, q, negative_c] = queue.top();
    queue.pop();
    const int c = -negative_c;
    const Key refreshed{gain_of(c), q, negative_c};
    if (std::get<0>(refreshed) == 0) continue;
    if (!queue.empty() && refreshed < queue.top()) {
      queue.push(refreshed);
      continue;
    }
    chosen.push_back(c);
    for (int r : column_rows[c]) {
      uncovered -= covered[r] ? 0 : 1;
      covered[r] = 1;
    }
  }
  remove_redundant(chosen, column_rows, row_count, quality);
  return chosen;
}

void remove_redundant(std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                      int row_count, const std::vector<int>& quality) {
  std::vector<int> cover_count(row_count, 0);
  for (int c : chosen) {
    for (int r : column_rows[c]) ++cover_count[r];
  }
  std::vector<int> order = chosen;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto size_a = column_rows[a].size(), size_b = column_rows[b].size();
    return std::tie(quality[a], size_a, b) < std::tie(quality[b], size_b, a);
  });
  std::vector<int> kept;
  for (int c : order) {
    const bool redundant = std::all_of(column_rows[c].begin(), column_rows[c].end(),
                                       [&](int r) { return cover_count[r] >= 2; });
    if (redundant) {
      for (int r : column_rows[c]) --cover_count[r];
    } else {
      kept.push_back(c);
    }
  }
  std::sort(kept.begin(), kept.end());
  chosen = std::move(kept);
}

int disjoint_rows_bound(const std::vector<std::vector<int>>& rows, int column_count) {
  std::vector<int> order(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) order[r] = static_cast<int>(r);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return rows[a].size() < rows[b].size(); });
  std::vector<char> used(column_count, 0);
  int bound = 0;
  for (int r : order) {
    if (std::any_of(rows[r].begin(), rows[r].end(), [&](int c) { return used[c] != 0; })) {
      continue;
    }
    for (int c : rows[r]) used[c] = 1;
    ++bound;
  }
  return bound;
}

bool covers_all(const std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                int row_count) {
  std::vector<char> covered(row_count, 0);
  for (int c : chosen) {
    for (int r : column_rows[c]) covered[r] = 1;
  }
  return std::all_of(covered.begin(), covered.end(), [](char x) { return x != 0; });
}

}  // namespace hfb
