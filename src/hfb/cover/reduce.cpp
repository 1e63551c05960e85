#include "hfb/cover/reduce.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <tuple>

namespace hfb {
namespace {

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

// Which members a list may have, for a quick "cannot be a subset" test before the exact one:
// one hashed bit per member (selective for short lists) and one bit per 1/1024 of the index
// range (selective for long lists of nearby indices: faces of one region, boxes seeded there).
struct Signature {
  static constexpr int range_words = 16;
  std::uint64_t hashed = 0;
  std::array<std::uint64_t, range_words> ranged{};

  Signature(const std::vector<int>& list, int universe) {
    const std::uint64_t buckets = 64 * range_words;
    for (int x : list) {
      const auto u = static_cast<std::uint64_t>(x);
      hashed |= std::uint64_t{1} << (mix(u) & 63);
      const std::uint64_t bucket = u * buckets / static_cast<std::uint64_t>(universe);
      ranged[bucket / 64] |= std::uint64_t{1} << (bucket % 64);
    }
  }
  [[nodiscard]] bool may_be_subset_of(const Signature& big) const {
    if ((hashed & ~big.hashed) != 0) return false;
    for (int w = 0; w < range_words; ++w) {
      if ((ranged[w] & ~big.ranged[w]) != 0) return false;
    }
    return true;
  }
};

std::vector<Signature> signatures(const std::vector<std::vector<int>>& lists, int universe) {
  std::vector<Signature> result;
  result.reserve(lists.size());
  for (const auto& list : lists) result.emplace_back(list, std::max(universe, 1));
  return result;
}

bool is_subset(const std::vector<int>& small, const Signature& small_signature,
               const std::vector<int>& big, const Signature& big_signature) {
  return small_signature.may_be_subset_of(big_signature) &&
         std::includes(big.begin(), big.end(), small.begin(), small.end());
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

// The program being reduced. A row or column is "dirty" when it lost members since it was
// last checked: only then can it newly imply a row (a row's sets shrank) or newly be
// dominated (a column's rows shrank), so the other ones are not checked again.
struct Work {
  std::vector<std::vector<int>> rows;  ///< per row, the original sets covering it, increasing
  std::vector<char> row_dirty;
  std::vector<char> alive;  ///< per original set
  std::vector<char> column_dirty;

  void keep_rows(const std::vector<char>& keep) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (keep[r]) continue;
      for (int s : rows[r]) column_dirty[s] = 1;  // those sets lose this row
    }
    keep_flagged(rows, keep);
    keep_flagged(row_dirty, keep);
  }
};

// Rule 1: rows covered by exactly the same sets are one constraint; the first one stays.
// Merging changes no inclusion between sets, so no set becomes dirty.
int merge_identical_rows(Work& work) {
  std::vector<std::vector<int>>& rows = work.rows;
  std::vector<std::uint64_t> hashes(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) hashes[r] = hash_list(rows[r]);
  std::vector<int> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(hashes[a], rows[a], a) < std::tie(hashes[b], rows[b], b);
  });
  std::vector<char> keep(rows.size(), 1);
  int merged = 0;
  int first = order.empty() ? 0 : order[0];  // the row of the current group that stays
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int b = order[i];
    if (hashes[first] == hashes[b] && rows[first] == rows[b]) {
      keep[b] = 0;
      work.row_dirty[first] = work.row_dirty[first] || work.row_dirty[b];
      ++merged;
    } else {
      first = b;
    }
  }
  keep_flagged(rows, keep);
  keep_flagged(work.row_dirty, keep);
  return merged;
}

// Rule 2: a row whose sets include all sets of another row is implied by it. Rows are
// distinct here, so inclusion is strict and the minimal rows, which stay, imply the others.
int drop_dominated_rows(Work& work) {
  const std::vector<std::vector<int>>& rows = work.rows;
  const int set_count = static_cast<int>(work.alive.size());
  const std::vector<std::vector<int>> set_rows = transpose(rows, set_count);
  const std::vector<Signature> row_signatures = signatures(rows, set_count);
  std::vector<char> keep(rows.size(), 1);
  int dropped = 0;
  for (std::size_t s = 0; s < rows.size(); ++s) {
    if (!keep[s] || !work.row_dirty[s]) continue;  // a dropped row's implier implies as much
    assert(!rows[s].empty());                      // every element lies in some set
    // Every superset of row s contains its rarest set.
    const int rarest = *std::min_element(rows[s].begin(), rows[s].end(), [&](int a, int b) {
      return set_rows[a].size() < set_rows[b].size();
    });
    for (int r : set_rows[rarest]) {
      if (!keep[r] || rows[r].size() <= rows[s].size()) continue;
      if (is_subset(rows[s], row_signatures[s], rows[r], row_signatures[r])) {
        keep[r] = 0;
        ++dropped;
      }
    }
  }
  std::fill(work.row_dirty.begin(), work.row_dirty.end(), 0);
  work.keep_rows(keep);
  return dropped;
}

struct ColumnDrops {
  int dominated = 0;
  int empty = 0;
};

// Rule 3: set a is dropped when a set b covers every remaining row a covers and has no lower
// quality; of two equal sets the one with more rows, then higher quality, then the lower index
// stays. This order is strict, so the undominated sets stay and dominate the others.
ColumnDrops drop_dominated_columns(Work& work, const std::vector<int>& quality) {
  std::vector<std::vector<int>>& rows = work.rows;
  const int set_count = static_cast<int>(work.alive.size());
  const std::vector<std::vector<int>> set_rows = transpose(rows, set_count);
  const std::vector<Signature> set_signatures = signatures(set_rows, static_cast<int>(rows.size()));
  const auto ranks_above = [&](int b, int a) {
    const auto size_b = set_rows[b].size(), size_a = set_rows[a].size();
    return std::tie(size_b, quality[b], a) > std::tie(size_a, quality[a], b);
  };
  ColumnDrops drops;
  for (int a = 0; a < set_count; ++a) {
    if (!work.alive[a] || !work.column_dirty[a]) continue;
    work.column_dirty[a] = 0;
    if (set_rows[a].empty()) {
      work.alive[a] = 0;
      ++drops.empty;
      continue;
    }
    const int rarest = *std::min_element(set_rows[a].begin(), set_rows[a].end(), [&](int x, int y) {
      return rows[x].size() < rows[y].size();
    });
    for (int b : rows[rarest]) {
      if (b == a || !work.alive[b] || quality[b] < quality[a] || !ranks_above(b, a)) continue;
      if (is_subset(set_rows[a], set_signatures[a], set_rows[b], set_signatures[b])) {
        work.alive[a] = 0;
        ++drops.dominated;
        break;
      }
    }
  }
  if (drops.dominated > 0) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::size_t before = rows[r].size();
      std::erase_if(rows[r], [&](int s) { return !work.alive[s]; });
      if (rows[r].size() != before) work.row_dirty[r] = 1;
    }
  }
  return drops;
}

struct ForcedDrops {
  int columns = 0;
  int rows = 0;
};

// Rule 4: a row with a single set forces it; the rows it covers are then satisfied.
ForcedDrops fix_forced_columns(Work& work, std::vector<int>& forced) {
  ForcedDrops drops;
  std::vector<char> is_forced(work.alive.size(), 0);
  for (const std::vector<int>& row : work.rows) {
    if (row.size() == 1 && !is_forced[row[0]]) {
      is_forced[row[0]] = 1;
      work.alive[row[0]] = 0;
      forced.push_back(row[0]);
      ++drops.columns;
    }
  }
  if (drops.columns == 0) return drops;
  std::vector<char> keep(work.rows.size(), 1);
  for (std::size_t r = 0; r < work.rows.size(); ++r) {
    const std::vector<int>& row = work.rows[r];
    keep[r] = std::none_of(row.begin(), row.end(), [&](int s) { return is_forced[s]; });
    drops.rows += keep[r] ? 0 : 1;
  }
  work.keep_rows(keep);
  return drops;
}

// Runs the four rules until a pass changes nothing.
void reduce_to_fixpoint(Work& work, const std::vector<int>& quality, std::vector<int>& forced,
                        ReductionStats& stats) {
  bool changed = true;
  while (changed) {
    ++stats.rounds;
    const int identical = merge_identical_rows(work);
    const int dominated_rows = drop_dominated_rows(work);
    const ColumnDrops columns = drop_dominated_columns(work, quality);
    const ForcedDrops forced_drops = fix_forced_columns(work, forced);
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

ReducedProblem reduce_cover(std::vector<std::vector<int>> element_sets, int set_count,
                            const std::vector<int>& quality, bool apply) {
  const auto start = std::chrono::steady_clock::now();
  ReducedProblem reduced;
  ReductionStats& stats = reduced.stats;
  stats.elements = static_cast<int>(element_sets.size());
  stats.sets = set_count;
  stats.nonzeros = count_entries(element_sets);

  Work work{std::move(element_sets), {}, std::vector<char>(set_count, 1), {}};
  work.row_dirty.assign(work.rows.size(), 1);
  work.column_dirty.assign(set_count, 1);
  if (apply) reduce_to_fixpoint(work, quality, reduced.forced, stats);
  std::sort(reduced.forced.begin(), reduced.forced.end());

  std::vector<int> position(set_count, -1);
  for (int s = 0; s < set_count; ++s) {
    if (!work.alive[s]) continue;
    position[s] = static_cast<int>(reduced.columns.size());
    reduced.columns.push_back(s);
  }
  for (std::vector<int>& row : work.rows) {
    for (int& s : row) s = position[s];  // increasing stays increasing
  }
  reduced.rows = std::move(work.rows);
  stats.rows = static_cast<int>(reduced.rows.size());
  stats.columns = static_cast<int>(reduced.columns.size());
  stats.reduced_nonzeros = count_entries(reduced.rows);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return reduced;
}

}  // namespace hfb
