#include "hfb/cover/reduce.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <tuple>

namespace hfb {
namespace {

// Per row: the original sets covering it, increasing.
using Rows = std::vector<std::vector<int>>;

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t hash_list(const std::vector<int>& list) {
  std::uint64_t h = list.size();
  for (int x : list) h = mix(h + 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(x));
  return h;
}

// One bit per member: a quick "cannot be a subset" test before the exact one.
std::uint64_t signature(const std::vector<int>& list) {
  std::uint64_t bits = 0;
  for (int x : list) bits |= std::uint64_t{1} << (mix(static_cast<std::uint64_t>(x)) & 63);
  return bits;
}

bool is_subset(const std::vector<int>& small, std::uint64_t small_signature,
               const std::vector<int>& big, std::uint64_t big_signature) {
  if ((small_signature & ~big_signature) != 0) return false;
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

template <class T>
void keep_flagged(std::vector<T>& items, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!keep[i]) continue;
    if (out != i) items[out] = std::move(items[i]);  // a self-move would empty the vector
    ++out;
  }
  items.resize(out);
}

// Rule 1: rows covered by exactly the same sets are one constraint; the first one stays.
int merge_identical_rows(Rows& rows) {
  std::vector<std::uint64_t> hashes(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) hashes[r] = hash_list(rows[r]);
  std::vector<int> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(hashes[a], rows[a], a) < std::tie(hashes[b], rows[b], b);
  });
  std::vector<char> keep(rows.size(), 1);
  int merged = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int a = order[i - 1], b = order[i];
    if (hashes[a] == hashes[b] && rows[a] == rows[b]) {
      keep[b] = 0;
      ++merged;
    }
  }
  keep_flagged(rows, keep);
  return merged;
}

// Rule 2: a row whose sets include all sets of another row is implied by it. Rows are
// distinct here, so inclusion is strict and the minimal rows, which stay, imply the others.
int drop_dominated_rows(Rows& rows, int set_count) {
  const std::vector<std::vector<int>> set_rows = transpose(rows, set_count);
  std::vector<std::uint64_t> signatures(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) signatures[r] = signature(rows[r]);
  std::vector<char> keep(rows.size(), 1);
  int dropped = 0;
  for (std::size_t s = 0; s < rows.size(); ++s) {
    if (!keep[s]) continue;    // whatever it implies, the row implying it implies too
    assert(!rows[s].empty());  // every element lies in some set, checked before
    // Every superset of row s contains its rarest set.
    const int rarest = *std::min_element(rows[s].begin(), rows[s].end(), [&](int a, int b) {
      return set_rows[a].size() < set_rows[b].size();
    });
    for (int r : set_rows[rarest]) {
      if (!keep[r] || rows[r].size() <= rows[s].size()) continue;
      if (is_subset(rows[s], signatures[s], rows[r], signatures[r])) {
        keep[r] = 0;
        ++dropped;
      }
    }
  }
  keep_flagged(rows, keep);
  return dropped;
}

struct ColumnDrops {
  int dominated = 0;
  int empty = 0;
};

// Rule 3: set a is dropped when a set b covers every remaining row a covers and has no lower
// quality; of two equal sets the one with more rows, then higher quality, then the lower index
// stays. This order is strict, so the undominated sets stay and dominate the others.
ColumnDrops drop_dominated_columns(Rows& rows, std::vector<char>& alive,
                                   const std::vector<int>& quality) {
  const int set_count = static_cast<int>(alive.size());
  const std::vector<std::vector<int>> set_rows = transpose(rows, set_count);
  std::vector<std::uint64_t> signatures(set_count);
  for (int s = 0; s < set_count; ++s) signatures[s] = signature(set_rows[s]);
  const auto ranks_above = [&](int b, int a) {
    const auto size_b = set_rows[b].size(), size_a = set_rows[a].size();
    return std::tie(size_b, quality[b], a) > std::tie(size_a, quality[a], b);
  };
  ColumnDrops drops;
  for (int a = 0; a < set_count; ++a) {
    if (!alive[a]) continue;
    if (set_rows[a].empty()) {
      alive[a] = 0;
      ++drops.empty;
      continue;
    }
    const int rarest = *std::min_element(set_rows[a].begin(), set_rows[a].end(), [&](int x, int y) {
      return rows[x].size() < rows[y].size();
    });
    for (int b : rows[rarest]) {
      if (b == a || !alive[b] || quality[b] < quality[a] || !ranks_above(b, a)) continue;
      if (is_subset(set_rows[a], signatures[a], set_rows[b], signatures[b])) {
        alive[a] = 0;
        ++drops.dominated;
        break;
      }
    }
  }
  if (drops.dominated > 0) {
    for (std::vector<int>& row : rows) std::erase_if(row, [&](int s) { return !alive[s]; });
  }
  return drops;
}

struct ForcedDrops {
  int columns = 0;
  int rows = 0;
};

// Rule 4: a row with a single set forces it; the rows it covers are then satisfied.
ForcedDrops fix_forced_columns(Rows& rows, std::vector<char>& alive, std::vector<int>& forced) {
  ForcedDrops drops;
  std::vector<char> is_forced(alive.size(), 0);
  for (const std::vector<int>& row : rows) {
    if (row.size() == 1 && !is_forced[row[0]]) {
      is_forced[row[0]] = 1;
      alive[row[0]] = 0;
      forced.push_back(row[0]);
      ++drops.columns;
    }
  }
  if (drops.columns == 0) return drops;
  std::vector<char> keep(rows.size(), 1);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    keep[r] = std::none_of(rows[r].begin(), rows[r].end(), [&](int s) { return is_forced[s]; });
    drops.rows += keep[r] ? 0 : 1;
  }
  keep_flagged(rows, keep);
  return drops;
}

// Runs the four rules until a pass changes nothing.
void reduce_to_fixpoint(Rows& rows, std::vector<char>& alive, const std::vector<int>& quality,
                        std::vector<int>& forced, ReductionStats& stats) {
  const int set_count = static_cast<int>(alive.size());
  bool changed = true;
  while (changed) {
    ++stats.rounds;
    const int identical = merge_identical_rows(rows);
    const int dominated_rows = drop_dominated_rows(rows, set_count);
    const ColumnDrops columns = drop_dominated_columns(rows, alive, quality);
    const ForcedDrops forced_drops = fix_forced_columns(rows, alive, forced);
    stats.identical_rows += identical;
    stats.dominated_rows += dominated_rows;
    stats.dominated_columns += columns.dominated;
    stats.empty_columns += columns.empty;
    stats.forced_columns += forced_drops.columns;
    stats.rows_covered_by_forced += forced_drops.rows;
    changed =
        identical + dominated_rows + columns.dominated + columns.empty + forced_drops.columns > 0;
  }
}

long long count_entries(const std::vector<std::vector<int>>& lists) {
  long long n = 0;
  for (const auto& list : lists) n += static_cast<long long>(list.size());
  return n;
}

}  // namespace

std::vector<std::vector<int>> transpose(const std::vector<std::vector<int>>& lists,
                                        int item_count) {
  std::vector<int> sizes(item_count, 0);
  for (const auto& list : lists) {
    for (int x : list) ++sizes[x];
  }
  std::vector<std::vector<int>> result(item_count);
  for (int x = 0; x < item_count; ++x) result[x].reserve(sizes[x]);
  for (int i = 0; i < static_cast<int>(lists.size()); ++i) {
    for (int x : lists[i]) result[x].push_back(i);
  }
  return result;
}

ReducedProblem reduce_cover(const std::vector<std::vector<int>>& element_sets, int set_count,
                            const std::vector<int>& quality, bool apply) {
  const auto start = std::chrono::steady_clock::now();
  ReducedProblem reduced;
  ReductionStats& stats = reduced.stats;
  stats.elements = static_cast<int>(element_sets.size());
  stats.sets = set_count;
  stats.nonzeros = count_entries(element_sets);

  Rows rows = element_sets;
  std::vector<char> alive(set_count, 1);
  if (apply) reduce_to_fixpoint(rows, alive, quality, reduced.forced, stats);
  std::sort(reduced.forced.begin(), reduced.forced.end());

  std::vector<int> position(set_count, -1);
  for (int s = 0; s < set_count; ++s) {
    if (!alive[s]) continue;
    position[s] = static_cast<int>(reduced.columns.size());
    reduced.columns.push_back(s);
  }
  for (std::vector<int>& row : rows) {
    for (int& s : row) s = position[s];  // increasing stays increasing
  }
  reduced.rows = std::move(rows);
  stats.rows = static_cast<int>(reduced.rows.size());
  stats.columns = static_cast<int>(reduced.columns.size());
  stats.reduced_nonzeros = count_entries(reduced.rows);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return reduced;
}

}  // namespace hfb
