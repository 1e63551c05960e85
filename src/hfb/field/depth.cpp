#include "hfb/field/depth.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/parallel_for.h>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Epick::Point_2;

// Side of p relative to the directed line a -> b, with p moved by (e, e^2) for an
// infinitesimal e when it lies on the line: every line then misses all vertices and edges.
// Assumes a != b.
int perturbed_side(const Point2& a, const Point2& b, const Point2& p) {
  const CGAL::Orientation o = CGAL::orientation(a, b, p);
  if (o != CGAL::COLLINEAR) return o == CGAL::LEFT_TURN ? 1 : -1;
  // cross(b - a, p - a) gains (b.x - a.x) e^2 - (b.y - a.y) e.
  if (b.y() != a.y()) return b.y() > a.y() ? -1 : 1;
  return b.x() > a.x() ? 1 : -1;
}

struct Crossing {
  double x = 0.0;
  int delta = 0;  ///< +1 entering the solid along +x, -1 leaving it
  friend bool operator<(const Crossing& a, const Crossing& b) {
    return a.x != b.x ? a.x < b.x : a.delta < b.delta;
  }
};

struct LineHit {
  std::size_t line = 0;
  Crossing crossing;
};

// The scanlines along x that cross face f, with where and which way.
std::vector<LineHit> face_hits(const Mesh& mesh, int f, const Grid& grid, double offset,
                               int count) {
  std::array<Vec3, 3> v;
  std::array<Point2, 3> q;
  for (int c = 0; c < 3; ++c) {
    v[c] = mesh.vertices[mesh.faces[f][c]];
    q[c] = Point2(v[c].y(), v[c].z());
  }
  std::vector<LineHit> hits;
  const CGAL::Orientation orientation = CGAL::orientation(q[0], q[1], q[2]);
  if (orientation == CGAL::COLLINEAR) return hits;  // seen edge-on: no line crosses it
  const int side = orientation == CGAL::LEFT_TURN ? 1 : -1;
  const auto range = [&](int axis) {
    const double lo = std::min({v[0][axis], v[1][axis], v[2][axis]});
    const double hi = std::max({v[0][axis], v[1][axis], v[2][axis]});
    const double h = grid.spacing();
    const double first = std::ceil((lo - grid.origin()[axis]) / h - offset) - 1.0;
    const double last = std::floor((hi - grid.origin()[axis]) / h - offset) + 1.0;
    return std::pair<int, int>(static_cast<int>(std::max(first, 0.0)),
                               static_cast<int>(std::min(last, count - 1.0)));
  };
  const auto [j0, j1] = range(1);
  const auto [k0, k1] = range(2);
  const Vec3 ab = v[1] - v[0], ac = v[2] - v[0];
  const double area = ab.y() * ac.z() - ab.z() * ac.y();
  for (int k = k0; k <= k1; ++k) {
    for (int j = j0; j <= j1; ++j) {
      const Point2 p(grid.coordinate(1, j + offset), grid.coordinate(2, k + offset));
      if (perturbed_side(q[0], q[1], p) != side || perturbed_side(q[1], q[2], p) != side ||
          perturbed_side(q[2], q[0], p) != side) {
        continue;
      }
      const double py = p.x() - v[0].y(), pz = p.y() - v[0].z();
      const double lb = (py * ac.z() - pz * ac.y()) / area;
      const double lc = (ab.y() * pz - ab.z() * py) / area;
      // The normal's x component has the sign of the projected orientation: entering along +x
      // means crossing a face that points towards -x.
      hits.push_back(
          {static_cast<std::size_t>(k) * count + j, {v[0].x() + lb * ab.x() + lc * ac.x(), -side}});
    }
  }
  return hits;
}

}  // namespace

double MaxHeight::in_model_units(const Mesh& mesh) const {
  if (!(value > 0.0)) {
    throw UsageError("the maximal block height must be > 0, got " + std::to_string(value));
  }
  return unit == Unit::diagonal_fraction ? value * bounding_box_diagonal(mesh) : value;
}

std::vector<char> inside_flags(const Mesh& mesh, const Grid& grid, Lattice lattice) {
  const double offset = lattice == Lattice::nodes ? 0.0 : 0.5;
  const int count = lattice == Lattice::nodes ? grid.nodes() : grid.cells();
  std::vector<std::vector<LineHit>> per_face(mesh.faces.size());
  tbb::parallel_for(0, static_cast<int>(mesh.faces.size()),
                    [&](int f) { per_face[f] = face_hits(mesh, f, grid, offset, count); });
  const auto lines = static_cast<std::size_t>(count) * count;
  std::vector<std::vector<Crossing>> crossings(lines);
  for (const std::vector<LineHit>& hits : per_face) {
    for (const LineHit& hit : hits) crossings[hit.line].push_back(hit.crossing);
  }
  per_face.clear();
  std::vector<char> inside(lines * count, 0);
  tbb::parallel_for(std::size_t{0}, lines, [&](std::size_t line) {
    std::vector<Crossing>& along = crossings[line];
    std::sort(along.begin(), along.end());
    int winding = 0;
    std::size_t next = 0;
    for (int i = 0; i < count; ++i) {
      const double x = grid.coordinate(0, i + offset);
      while (next < along.size() && along[next].x < x) winding += along[next++].delta;
      inside[line * count + i] = winding > 0;
    }
  });
  return inside;
}

namespace {

using Triangle3 = Epick::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Epick, std::vector<Triangle3>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Epick, Primitive>>;

struct NodeBlock {
  std::array<int, 3> lo{};
  std::array<int, 3> size{};
};

class DepthClassifier {
 public:
  DepthClassifier(const Grid& grid, const Tree& tree, const std::vector<char>& inside,
                  double max_height, DeepNodes& out)
      : grid_(grid), tree_(tree), inside_(inside), max_height_(max_height), out_(out) {}

  // Settles every node of the block; returns the number of distance queries made.
  int classify(const NodeBlock& block) const {
    if (!any_inside(block)) return 0;
    Vec3 centre;
    double radius_squared = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      centre[axis] = grid_.coordinate(axis, block.lo[axis] + 0.5 * (block.size[axis] - 1));
      const double half = 0.5 * grid_.spacing() * (block.size[axis] - 1);
      radius_squared += half * half;
    }
    const double distance =
        std::sqrt(tree_.squared_distance(Epick::Point_3(centre.x(), centre.y(), centre.z())));
    const double radius = std::sqrt(radius_squared);
    if (distance - radius > max_height_) {
      mark_inside(block);
      return 1;
    }
    if (distance + radius <= max_height_) return 1;
    if (block.size == std::array<int, 3>{1, 1, 1}) {
      if (distance > max_height_) mark_inside(block);
      return 1;
    }
    int queries = 1;
    for (int octant = 0; octant < 8; ++octant) {
      NodeBlock child;
      bool empty = false;
      for (int axis = 0; axis < 3; ++axis) {
        const int low_half = (block.size[axis] + 1) / 2;
        const bool upper = (octant >> axis) & 1;
        child.lo[axis] = block.lo[axis] + (upper ? low_half : 0);
        child.size[axis] = upper ? block.size[axis] - low_half : low_half;
        empty = empty || child.size[axis] == 0;
      }
      if (!empty) queries += classify(child);
    }
    return queries;
  }

 private:
  template <class Visit>
  void for_each_node(const NodeBlock& b, Visit&& visit) const {
    for (int k = b.lo[2]; k < b.lo[2] + b.size[2]; ++k) {
      for (int j = b.lo[1]; j < b.lo[1] + b.size[1]; ++j) {
        for (int i = b.lo[0]; i < b.lo[0] + b.size[0]; ++i) visit(grid_.node_index(i, j, k));
      }
    }
  }
  [[nodiscard]] bool any_inside(const NodeBlock& b) const {
    bool any = false;
    for_each_node(b, [&](std::size_t v) { any = any || inside_[v]; });
    return any;
  }
  void mark_inside(const NodeBlock& b) const {
    for_each_node(b, [&](std::size_t v) { out_.deep[v] = inside_[v]; });
  }

  const Grid& grid_;
  const Tree& tree_;
  const std::vector<char>& inside_;
  double max_height_;
  DeepNodes& out_;
};

// Deep nodes with a 6-neighbour that is not deep (or all of them, see DeepNodes::points).
std::vector<Vec3> obstacle_points(const Grid& grid, const std::vector<char>& deep,
                                  bool boundary_only) {
  const int n = grid.nodes();
  const auto is_deep = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < n && j < n && k < n && deep[grid.node_index(i, j, k)];
  };
  std::vector<Vec3> points;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (!is_deep(i, j, k)) continue;
        const bool interior = is_deep(i - 1, j, k) && is_deep(i + 1, j, k) &&
                              is_deep(i, j - 1, k) && is_deep(i, j + 1, k) &&
                              is_deep(i, j, k - 1) && is_deep(i, j, k + 1);
        if (!boundary_only || !interior) points.push_back(grid.node_position(i, j, k));
      }
    }
  }
  return points;
}

}  // namespace

DeepNodes find_deep_nodes(const Mesh& mesh, const Grid& grid, double max_height) {
  assert(max_height > 0.0);
  DeepNodes result;
  result.deep.assign(grid.node_count(), 0);
  const std::vector<char> inside = inside_flags(mesh, grid, Lattice::nodes);
  std::vector<Triangle3> triangles;
  triangles.reserve(mesh.faces.size());
  for (const Triangle& t : mesh.faces) {
    const auto point = [&](int c) {
      const Vec3& p = mesh.vertices[t[c]];
      return Epick::Point_3(p.x(), p.y(), p.z());
    };
    const Triangle3 triangle(point(0), point(1), point(2));
    // Zero-area triangles add no surface point their neighbours' edges do not already have.
    if (!triangle.is_degenerate()) triangles.push_back(triangle);
  }
  if (triangles.empty()) throw InputError("the mesh has no triangle of positive area");
  Tree tree(triangles.begin(), triangles.end());
  tree.build();
  tree.accelerate_distance_queries();

  // Top-level blocks of 16^3 nodes, classified in parallel; each writes only its own nodes.
  constexpr int block = 16;
  const int per_axis = (grid.nodes() + block - 1) / block;
  std::vector<int> queries(static_cast<std::size_t>(per_axis) * per_axis * per_axis, 0);
  const DepthClassifier classifier(grid, tree, inside, max_height, result);
  tbb::parallel_for(0, static_cast<int>(queries.size()), [&](int b) {
    NodeBlock nodes;
    for (int axis = 0, rest = b; axis < 3; ++axis, rest /= per_axis) {
      nodes.lo[axis] = (rest % per_axis) * block;
      nodes.size[axis] = std::min(block, grid.nodes() - nodes.lo[axis]);
    }
    queries[b] = classifier.classify(nodes);
  });
  for (int q : queries) result.distance_queries += q;
  result.count = static_cast<int>(std::count(result.deep.begin(), result.deep.end(), 1));
  const bool boundary_only = max_height >= std::sqrt(3.0) * grid.spacing();
  result.points = obstacle_points(grid, result.deep, boundary_only);
  return result;
}

MaterialGrid::MaterialGrid(const Mesh& mesh, const Grid& grid) : grid_(grid) {
  const int n = grid.cells();
  const auto side = static_cast<std::size_t>(n) + 1;
  const std::vector<char> inside = inside_flags(mesh, grid, Lattice::cell_centres);
  prefix_.assign(side * side * side, 0);
  const auto at = [&](int i, int j, int k) -> std::uint32_t& {
    return prefix_[(static_cast<std::size_t>(k) * side + static_cast<std::size_t>(j)) * side +
                   static_cast<std::size_t>(i)];
  };
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        at(i + 1, j + 1, k + 1) =
            inside[(static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)) * n +
                   static_cast<std::size_t>(i)] != 0;
      }
    }
  }
  for (int k = 1; k <= n; ++k) {
    for (int j = 1; j <= n; ++j) {
      for (int i = 1; i <= n; ++i) {
        at(i, j, k) += at(i - 1, j, k) + at(i, j - 1, k) + at(i, j, k - 1) - at(i - 1, j - 1, k) -
                       at(i - 1, j, k - 1) - at(i, j - 1, k - 1) + at(i - 1, j - 1, k - 1);
      }
    }
  }
}

double MaterialGrid::count_below(int i, int j, int k) const {
  const auto side = static_cast<std::size_t>(grid_.cells()) + 1;
  return prefix_[(static_cast<std::size_t>(k) * side + static_cast<std::size_t>(j)) * side +
                 static_cast<std::size_t>(i)];
}

bool MaterialGrid::cell_inside(int i, int j, int k) const {
  double count = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
    count += ((a + b + c) % 2 == 1 ? 1.0 : -1.0) * count_below(i + a, j + b, k + c);
  }
  return count > 0.5;
}

// The cumulative inside volume is trilinear in each cell: the multilinear interpolation of the
// integer prefix sums at the cell's corners.
double MaterialGrid::volume_below(const Vec3& g) const {
  const int n = grid_.cells();
  std::array<int, 3> cell{};
  std::array<double, 3> t{};
  for (int axis = 0; axis < 3; ++axis) {
    const double x = std::clamp(g[axis], 0.0, static_cast<double>(n));
    cell[axis] = std::min(static_cast<int>(x), n - 1);
    t[axis] = x - cell[axis];
  }
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1.0;
    std::array<int, 3> index = cell;
    for (int axis = 0; axis < 3; ++axis) {
      const bool upper = (corner >> axis) & 1;
      weight *= upper ? t[axis] : 1.0 - t[axis];
      index[axis] += upper;
    }
    value += weight * count_below(index[0], index[1], index[2]);
  }
  return value;
}

double MaterialGrid::volume(const Box& box) const {
  if (box.empty()) return 0.0;
  const Box in_grid{grid_.to_grid(box.lo), grid_.to_grid(box.hi)};
  return corner_sum([&](int c) { return volume_below(in_grid.corner(c)); }) * cell_volume();
}

double MaterialGrid::cell_volume() const {
  const double h = grid_.spacing();
  return h * h * h;
}

}  // namespace hfb
