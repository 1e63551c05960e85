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

namespace {

// The rows only column c covers among the chosen ones.
std::vector<int> private_rows(int c, const std::vector<std::vector<int>>& column_rows,
                              const std::vector<int>& cover_count) {
  std::vector<int> rows;
  for (int r : column_rows[c]) {
    if (cover_count[r] == 1) rows.push_back(r);
  }
  return rows;
}

// The best replacement for chosen column c, or -1.
int best_replacement(int c, const std::vector<char>& is_chosen,
                     const std::vector<std::vector<int>>& column_rows,
                     const std::vector<std::vector<int>>& row_columns,
                     const std::vector<int>& quality, const std::vector<int>& cover_count) {
  const std::vector<int> only_c = private_rows(c, column_rows, cover_count);
  if (only_c.empty()) return -1;  // redundant: remove_redundant's business
  int best = -1;
  for (int b : row_columns[only_c.front()]) {
    if (is_chosen[b] || quality[b] <= quality[c]) continue;
    if (best >= 0 && quality[b] <= quality[best]) continue;  // increasing b: ties keep the lower
    if (std::includes(column_rows[b].begin(), column_rows[b].end(), only_c.begin(), only_c.end())) {
      best = b;
    }
  }
  return best;
}

}  // namespace

void improve_by_swaps(std::vector<int>& chosen, const std::vector<std::vector<int>>& column_rows,
                      const std::vector<std::vector<int>>& row_columns,
                      const std::vector<int>& quality) {
  std::vector<int> cover_count(row_columns.size(), 0);
  std::vector<char> is_chosen(column_rows.size(), 0);
  for (int c : chosen) {
    is_chosen[c] = 1;
    for (int r : column_rows[c]) ++cover_count[r];
  }
  // Every swap raises the quality sum, so this ends.
  for (bool swapped = true; swapped;) {
    swapped = false;
    std::sort(chosen.begin(), chosen.end(),
              [&](int a, int b) { return std::tie(quality[a], a) < std::tie(quality[b], b); });
    for (int& c : chosen) {
      const int b = best_replacement(c, is_chosen, column_rows, row_columns, quality, cover_count);
      if (b < 0) continue;
      for (int r : column_rows[c]) --cover_count[r];
      for (int r : column_rows[b]) ++cover_count[r];
      is_chosen[c] = 0;
      is_chosen[b] = 1;
      c = b;
      swapped = true;
    }
  }
  std::sort(chosen.begin(), chosen.end());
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
