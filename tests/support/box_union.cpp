#include "support/box_union.hpp"

#include <algorithm>
#include <array>
#include <map>

namespace hfb::test {
namespace {

std::vector<double> coordinates(const std::vector<Box>& boxes, int axis) {
  std::vector<double> values;
  for (const Box& b : boxes) {
    values.push_back(b.lo[axis]);
    values.push_back(b.hi[axis]);
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

}  // namespace

Mesh union_of_boxes(const std::vector<Box>& boxes) {
  const std::array<std::vector<double>, 3> grid = {coordinates(boxes, 0), coordinates(boxes, 1),
                                                   coordinates(boxes, 2)};
  const std::array<int, 3> cells = {static_cast<int>(grid[0].size()) - 1,
                                    static_cast<int>(grid[1].size()) - 1,
                                    static_cast<int>(grid[2].size()) - 1};
  const auto inside = [&](std::array<int, 3> c) {
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0 || c[a] >= cells[a]) return false;
    }
    const Vec3 center(0.5 * (grid[0][c[0]] + grid[0][c[0] + 1]),
                      0.5 * (grid[1][c[1]] + grid[1][c[1] + 1]),
                      0.5 * (grid[2][c[2]] + grid[2][c[2] + 1]));
    return std::any_of(boxes.begin(), boxes.end(),
                       [&](const Box& b) { return b.contains(center); });
  };

  Mesh mesh;
  std::map<std::array<int, 3>, int> node_index;
  const auto node = [&](std::array<int, 3> n) {
    const auto [it, inserted] = node_index.try_emplace(n, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.emplace_back(grid[0][n[0]], grid[1][n[1]], grid[2][n[2]]);
    return it->second;
  };
  // Every grid face between an inside and an outside cell, seen from the outside cell.
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3;
    const int v = (axis + 2) % 3;
    std::array<int, 3> c{};
    for (c[axis] = 0; c[axis] <= cells[axis]; ++c[axis]) {
      for (c[u] = 0; c[u] < cells[u]; ++c[u]) {
        for (c[v] = 0; c[v] < cells[v]; ++c[v]) {
          std::array<int, 3> below = c;
          --below[axis];
          const bool in_above = inside(c);
          const bool in_below = inside(below);
          if (in_above == in_below) continue;
          std::array<int, 3> n0 = c, n1 = c, n2 = c, n3 = c;
          ++n1[u];
          ++n2[u];
          ++n2[v];
          ++n3[v];
          // (u, v, axis) is right-handed: n0 n1 n2 n3 runs counter-clockwise seen from +axis.
          std::array<int, 4> quad = {node(n0), node(n1), node(n2), node(n3)};
          if (in_above) std::reverse(quad.begin(), quad.end());  // outside is below: face -axis
          mesh.faces.push_back({quad[0], quad[1], quad[2]});
          mesh.faces.push_back({quad[0], quad[2], quad[3]});
        }
      }
    }
  }
  return mesh;
}

Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  Mesh out = mesh;
  for (Vec3& p : out.vertices) p = rotation * p;
  return out;
}

Mesh concatenated(const std::vector<Mesh>& parts) {
  Mesh out;
  for (const Mesh& part : parts) {
    const int offset = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const Triangle& t : part.faces)
      out.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return out;
}

}  // namespace hfb::test
