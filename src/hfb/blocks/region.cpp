#include "hfb/blocks/region.hpp"

#include <algorithm>
#include <cassert>

namespace hfb {

Region::Region(const Box& box, const std::vector<Box>& removed) : box_(box) {
  for (int a = 0; a < 3; ++a) {
    planes_[a] = {box.lo[a], box.hi[a]};
    for (const Box& r : removed) {
      if (!r.overlaps_interior(box)) continue;
      for (double p : {r.lo[a], r.hi[a]}) {
        if (box.lo[a] < p && p < box.hi[a]) planes_[a].push_back(p);
      }
    }
    std::sort(planes_[a].begin(), planes_[a].end());
    planes_[a].erase(std::unique(planes_[a].begin(), planes_[a].end()), planes_[a].end());
  }
  const int nx = cell_count(0), ny = cell_count(1), nz = cell_count(2);
  in_.assign(static_cast<std::size_t>(nx) * ny * nz, 1);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Vec3 centre(0.5 * (planes_[0][i] + planes_[0][i + 1]),
                          0.5 * (planes_[1][j] + planes_[1][j + 1]),
                          0.5 * (planes_[2][k] + planes_[2][k + 1]));
        const bool cut = std::any_of(removed.begin(), removed.end(), [&](const Box& r) {
          return r.overlaps_interior(box) && r.contains(centre);
        });
        in_[cell_index(i, j, k)] = cut ? 0 : 1;
      }
    }
  }
}

std::optional<Region> Region::union_of(const std::vector<Box>& cells, std::size_t max_cells) {
  assert(!cells.empty());
  Region region;
  for (const Box& c : cells) region.box_.extend(c);
  std::size_t count = 1;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& planes = region.planes_[a];
    for (const Box& c : cells) {
      planes.push_back(c.lo[a]);
      planes.push_back(c.hi[a]);
    }
    std::sort(planes.begin(), planes.end());
    planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
    count *= planes.size() - 1;
  }
  if (count > max_cells) return std::nullopt;
  region.in_.assign(count, 0);
  // Each box marks the cells between its planes.
  const auto index = [&](int a, double p) {
    const std::vector<double>& planes = region.planes_[a];
    return static_cast<int>(std::lower_bound(planes.begin(), planes.end(), p) - planes.begin());
  };
  for (const Box& c : cells) {
    for (int k = index(2, c.lo[2]); k < index(2, c.hi[2]); ++k) {
      for (int j = index(1, c.lo[1]); j < index(1, c.hi[1]); ++j) {
        for (int i = index(0, c.lo[0]); i < index(0, c.hi[0]); ++i)
          region.in_[region.cell_index(i, j, k)] = 1;
      }
    }
  }
  return region;
}

bool Region::inside(int i, int j, int k) const {
  const int nx = cell_count(0), ny = cell_count(1), nz = cell_count(2);
  if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
  return in_[cell_index(i, j, k)] != 0;
}

bool Region::empty() const {
  return std::none_of(in_.begin(), in_.end(), [](char c) { return c; });
}

bool Region::is_box() const {
  return std::all_of(in_.begin(), in_.end(), [](char c) { return c; });
}

std::vector<Box> Region::box_partition() const {
  return box_partition(in_);
}

std::vector<Box> Region::box_partition(const std::vector<char>& selected) const {
  assert(selected.size() == in_.size());
  const int nx = cell_count(0), ny = cell_count(1), nz = cell_count(2);
  std::vector<char> taken(in_.size(), 0);
  const auto free_cell = [&](int i, int j, int k) {
    return inside(i, j, k) && selected[cell_index(i, j, k)] && !taken[cell_index(i, j, k)];
  };
  std::vector<Box> boxes;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (!free_cell(i, j, k)) continue;
        int i1 = i + 1, j1 = j + 1, k1 = k + 1;
        while (free_cell(i1, j, k)) ++i1;
        const auto row_free = [&](int jj, int kk) {
          for (int ii = i; ii < i1; ++ii) {
            if (!free_cell(ii, jj, kk)) return false;
          }
          return true;
        };
        while (j1 < ny && row_free(j1, k)) ++j1;
        const auto slab_free = [&](int kk) {
          for (int jj = j; jj < j1; ++jj) {
            if (!row_free(jj, kk)) return false;
          }
          return true;
        };
        while (k1 < nz && slab_free(k1)) ++k1;
        for (int kk = k; kk < k1; ++kk) {
          for (int jj = j; jj < j1; ++jj) {
            for (int ii = i; ii < i1; ++ii) taken[cell_index(ii, jj, kk)] = 1;
          }
        }
        boxes.push_back({Vec3(planes_[0][i], planes_[1][j], planes_[2][k]),
                         Vec3(planes_[0][i1], planes_[1][j1], planes_[2][k1])});
      }
    }
  }
  return boxes;
}

}  // namespace hfb
