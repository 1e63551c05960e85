#include "hfb/resolve/measure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace hfb {
namespace {

// The cells of the arrangement inside the box: which are kept (not removed) and their
// material, x fastest.
struct Cells {
  std::array<std::vector<double>, 3> planes;
  std::array<int, 3> count{};
  std::vector<char> kept;
  std::vector<double> material;

  [[nodiscard]] int index(int i, int j, int k) const { return i + count[0] * (j + count[1] * k); }
  [[nodiscard]] bool full(int c) const { return kept[c] && material[c] > 0.0; }
};

// Marks the cells inside a removed box as not kept: each removed box overlapping `box` spans
// a range of cells along each axis, between its own planes (or the box's).
void remove_covered_cells(Cells& cells, const Box& box, const std::vector<Box>& removed) {
  for (const Box& r : removed) {
    if (!r.overlaps_interior(box)) continue;
    std::array<int, 3> from{}, to{};
    for (int a = 0; a < 3; ++a) {
      const std::vector<double>& p = cells.planes[a];
      const auto index = [&p](double x) {
        return static_cast<int>(std::lower_bound(p.begin(), p.end(), x) - p.begin());
      };
      from[a] = index(std::max(r.lo[a], box.lo[a]));
      to[a] = index(std::min(r.hi[a], box.hi[a]));
    }
    for (int k = from[2]; k < to[2]; ++k) {
      for (int j = from[1]; j < to[1]; ++j) {
        for (int i = from[0]; i < to[0]; ++i) cells.kept[cells.index(i, j, k)] = 0;
      }
    }
  }
}

// The material of each kept cell; the cumulative measure is evaluated once per corner that a
// kept cell uses, shared by the cells around it.
void measure_kept_cells(Cells& cells, const MaterialVolume& volume) {
  const std::array<int, 3> corners = {cells.count[0] + 1, cells.count[1] + 1, cells.count[2] + 1};
  std::vector<double> below(static_cast<std::size_t>(corners[0]) * corners[1] * corners[2],
                            std::numeric_limits<double>::quiet_NaN());
  const auto below_at = [&](int i, int j, int k) {
    double& value = below[i + corners[0] * (j + corners[1] * k)];
    if (std::isnan(value)) {
      value = volume.below(Vec3(cells.planes[0][i], cells.planes[1][j], cells.planes[2][k]));
    }
    return value;
  };
  for (int k = 0; k < cells.count[2]; ++k) {
    for (int j = 0; j < cells.count[1]; ++j) {
      for (int i = 0; i < cells.count[0]; ++i) {
        const int c = cells.index(i, j, k);
        if (!cells.kept[c]) continue;
        cells.material[c] = corner_sum([&](int n) {
                              return below_at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
                            }) *
                            volume.unit_volume;
      }
    }
  }
}

Cells arrangement(const Box& box, const std::vector<Box>& removed, const MaterialVolume& volume) {
  Cells cells;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& p = cells.planes[a];
    p = {box.lo[a], box.hi[a]};
    for (const Box& r : removed) {
      if (!r.overlaps_interior(box)) continue;
      for (double x : {r.lo[a], r.hi[a]}) {
        if (box.lo[a] < x && x < box.hi[a]) p.push_back(x);
      }
    }
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    cells.count[a] = static_cast<int>(p.size()) - 1;
  }
  const int total = cells.count[0] * cells.count[1] * cells.count[2];
  cells.kept.assign(total, 1);
  cells.material.assign(total, 0.0);
  remove_covered_cells(cells, box, removed);
  measure_kept_cells(cells, volume);
  return cells;
}

// Material volume of each connected group of full cells (union-find over face neighbours).
std::vector<double> piece_volumes(const Cells& cells) {
  std::vector<int> parent(cells.kept.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  for (int k = 0; k < cells.count[2]; ++k) {
    for (int j = 0; j < cells.count[1]; ++j) {
      for (int i = 0; i < cells.count[0]; ++i) {
        const int c = cells.index(i, j, k);
        if (!cells.full(c)) continue;
        const std::array<int, 3> at = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          if (at[a] + 1 == cells.count[a]) continue;
          std::array<int, 3> next = at;
          ++next[a];
          const int n = cells.index(next[0], next[1], next[2]);
          if (cells.full(n)) parent[find(c)] = find(n);
        }
      }
    }
  }
  std::vector<double> by_root(parent.size(), 0.0);
  for (int c = 0; c < static_cast<int>(parent.size()); ++c) {
    if (cells.full(c)) by_root[find(c)] += cells.material[c];
  }
  std::vector<double> volumes;
  for (int c = 0; c < static_cast<int>(parent.size()); ++c) {
    if (cells.full(c) && find(c) == c) volumes.push_back(by_root[c]);
  }
  return volumes;
}

// Along each axis, the runs of kept cells that hold material and end on a removed cell.
double narrowest_run(const Cells& cells) {
  double narrowest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int y = 0; y < cells.count[u]; ++y) {
      for (int z = 0; z < cells.count[v]; ++z) {
        const auto cell = [&](int x) {
          std::array<int, 3> at{};
          at[a] = x, at[u] = y, at[v] = z;
          return cells.index(at[0], at[1], at[2]);
        };
        for (int start = 0; start < cells.count[a];) {
          if (!cells.kept[cell(start)]) {
            ++start;
            continue;
          }
          int end = start;
          bool material = false;
          for (; end < cells.count[a] && cells.kept[cell(end)]; ++end) {
            material = material || cells.material[cell(end)] > 0.0;
          }
          const bool cut = start > 0 || end < cells.count[a];
          if (material && cut) {
            narrowest = std::min(narrowest, cells.planes[a][end] - cells.planes[a][start]);
          }
          start = end;
        }
      }
    }
  }
  return narrowest;
}

}  // namespace

RegionMeasure measure_region(const Box& box, const std::vector<Box>& removed,
                             const MaterialVolume& volume) {
  const Cells cells = arrangement(box, removed, volume);
  RegionMeasure m;
  for (std::size_t c = 0; c < cells.kept.size(); ++c) m.volume += cells.material[c];
  const std::vector<double> pieces = piece_volumes(cells);
  m.pieces = static_cast<int>(pieces.size());
  if (!pieces.empty()) m.smallest_piece = *std::min_element(pieces.begin(), pieces.end());
  m.narrowest = narrowest_run(cells);
  return m;
}

bool is_poor(const RegionMeasure& m, const QualityThresholds& t) {
  return m.pieces > 0 && (m.smallest_piece < t.tiny_volume || m.narrowest < t.narrow_width);
}

}  // namespace hfb
