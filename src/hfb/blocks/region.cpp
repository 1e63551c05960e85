#include "hfb/blocks/region.hpp"

#include <algorithm>
#include <map>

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
        in_[(static_cast<std::size_t>(k) * ny + j) * nx + i] = cut ? 0 : 1;
      }
    }
  }
}

bool Region::inside(int i, int j, int k) const {
  const int nx = cell_count(0), ny = cell_count(1), nz = cell_count(2);
  if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
  return in_[(static_cast<std::size_t>(k) * ny + j) * nx + i] != 0;
}

bool Region::empty() const {
  return std::none_of(in_.begin(), in_.end(), [](char c) { return c; });
}

bool Region::is_box() const {
  return std::all_of(in_.begin(), in_.end(), [](char c) { return c; });
}

Mesh Region::boundary(bool& manifold) const {
  Mesh mesh;
  std::map<std::array<int, 3>, int> vertex_of;
  const auto vertex = [&](std::array<int, 3> g) {
    const auto [it, added] = vertex_of.emplace(g, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.emplace_back(planes_[0][g[0]], planes_[1][g[1]], planes_[2][g[2]]);
    return it->second;
  };
  const int n[3] = {cell_count(0), cell_count(1), cell_count(2)};
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        if (!inside(i, j, k)) continue;
        for (int a = 0; a < 3; ++a) {
          for (int side : {-1, 1}) {
            std::array<int, 3> c = {i, j, k};
            c[a] += side;
            if (inside(c[0], c[1], c[2])) continue;
            // The face of cell (i,j,k) on (a, side): corners in the (b, c) plane.
            const int b = (a + 1) % 3, e = (a + 2) % 3;
            std::array<int, 3> g = {i, j, k};
            if (side > 0) ++g[a];
            std::array<int, 3> g1 = g, g2 = g, g3 = g;
            ++g1[b];
            ++g2[b];
            ++g2[e];
            ++g3[e];
            const int v0 = vertex(g), v1 = vertex(g1), v2 = vertex(g2), v3 = vertex(g3);
            if (side > 0) {
              mesh.faces.push_back({v0, v1, v2});
              mesh.faces.push_back({v0, v2, v3});
            } else {
              mesh.faces.push_back({v0, v2, v1});
              mesh.faces.push_back({v0, v3, v2});
            }
          }
        }
      }
    }
  }
  // Manifold when every grid edge is shared by exactly two faces (no two cells meeting only
  // along an edge) and no vertex joins two cell groups that touch only there.
  std::map<std::pair<int, int>, int> edge_use;
  for (const Triangle& t : mesh.faces) {
    for (int q = 0; q < 3; ++q)
      ++edge_use[{std::min(t[q], t[(q + 1) % 3]), std::max(t[q], t[(q + 1) % 3])}];
  }
  manifold =
      std::all_of(edge_use.begin(), edge_use.end(), [](const auto& e) { return e.second == 2; });
  if (manifold) {
    // A vertex is manifold when its faces form one fan.
    std::vector<std::vector<int>> faces_at(mesh.vertices.size());
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      for (int v : mesh.faces[f]) faces_at[v].push_back(f);
    }
    for (int v = 0; v < static_cast<int>(faces_at.size()) && manifold; ++v) {
      // Walk around v through faces sharing an edge at v.
      std::vector<char> seen(faces_at[v].size(), 0);
      std::vector<int> stack = {0};
      seen[0] = 1;
      int reached = 1;
      while (!stack.empty()) {
        const int f = faces_at[v][stack.back()];
        stack.pop_back();
        for (std::size_t o = 0; o < faces_at[v].size(); ++o) {
          if (seen[o]) continue;
          const Triangle& a = mesh.faces[f];
          const Triangle& b = mesh.faces[faces_at[v][o]];
          int shared = 0;
          for (int x : a) shared += std::count(b.begin(), b.end(), x) > 0 ? 1 : 0;
          if (shared >= 2) {
            seen[o] = 1;
            ++reached;
            stack.push_back(static_cast<int>(o));
          }
        }
      }
      manifold = reached == static_cast<int>(faces_at[v].size());
    }
  }
  return mesh;
}

std::vector<Box> Region::box_partition() const {
  const int nx = cell_count(0), ny = cell_count(1), nz = cell_count(2);
  std::vector<char> taken(in_.size(), 0);
  const auto free_cell = [&](int i, int j, int k) {
    return inside(i, j, k) && !taken[(static_cast<std::size_t>(k) * ny + j) * nx + i];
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
            for (int ii = i; ii < i1; ++ii)
              taken[(static_cast<std::size_t>(kk) * ny + jj) * nx + ii] = 1;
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
