#include "hfb/blocks/region_clip.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <optional>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "hfb/core/disjoint_sets.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/repair.hpp"

namespace hfb {
namespace {

using K = cgal::Epeck;
using FT = K::FT;
// The exact number type behind FT: constructions are computed in it directly, which is several
// times cheaper than building and then evaluating CGAL's lazy expression trees for them.
using ET = std::decay_t<decltype(CGAL::exact(std::declval<FT>()))>;
using ExactPoint = K::Point_3;
using Planes = std::array<std::vector<double>, 3>;
using Codes = std::array<int, 3>;
using ExactCoordinates = std::array<ET, 3>;

constexpr int unknown_code = -100;

// Where a coordinate lies among m sorted planes: 2i on plane i, 2i + 1 strictly between planes
// i and i + 1, -1 below the first plane, 2m - 1 above the last.
int grid_code(double x, const std::vector<double>& planes) {
  const auto it = std::lower_bound(planes.begin(), planes.end(), x);
  const int i = static_cast<int>(it - planes.begin());
  return it != planes.end() && *it == x ? 2 * i : 2 * i - 1;
}
int grid_code(const ET& x, const std::vector<double>& planes) {
  const auto it = std::lower_bound(planes.begin(), planes.end(), x,
                                   [](double plane, const ET& v) { return ET(plane) < v; });
  const int i = static_cast<int>(it - planes.begin());
  return it != planes.end() && ET(*it) == x ? 2 * i : 2 * i - 1;
}

// The double an exact coordinate rounds to: itself when it is one, else a neighbour, as a
// function of the exact value only (so every construction of a point rounds it alike).
double round_to_double(const ET& x) {
  const std::pair<double, double> bounds = CGAL::to_interval(x);
  return bounds.first == bounds.second ? bounds.first : 0.5 * (bounds.first + bounds.second);
}

// Cell (slab) index along one axis of a piece whose vertices span the codes [lo, hi] on that
// axis and that does not lie in a plane of that axis: -1 below the first plane.
int slab_of(int lo, int hi) {
  return (lo + hi + 4) / 4 - 1;
}

// The two other axes (u, v) such that (u, v, axis) is right-handed.
int u_axis(int axis) {
  return (axis + 1) % 3;
}
int v_axis(int axis) {
  return (axis + 2) % 3;
}

std::array<int, 3> cell_index(int axis, int along, int u, int v) {
  std::array<int, 3> c{};
  c[axis] = along;
  c[u_axis(axis)] = u;
  c[v_axis(axis)] = v;
  return c;
}

bool inside(const Region& region, const std::array<int, 3>& c) {
  return region.inside(c[0], c[1], c[2]);
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

// The vertices of one clip, identified by exact equality, with their rounded coordinates and
// their grid codes per axis. Most are solid vertices and grid corners, whose coordinates are
// doubles: their exact coordinates are kept only for the points constructed on grid planes, so
// those need no multi-precision numbers (allocating them was a tenth of the cut's time).
class VertexPool {
 public:
  VertexPool(std::size_t solid_vertices, const Planes& planes)
      : planes_(planes), of_solid_(solid_vertices, -1) {}

  /// Solid vertex `v`, at `position` (its coordinates snapped to the grid planes).
  int solid_vertex(int v, const Vec3& position) {
    if (of_solid_[v] < 0) of_solid_[v] = find_or_add_double(position, codes_of(position));
    return of_solid_[v];
  }
  int corner(const Codes& plane_index) {
    const Vec3 p(planes_[0][plane_index[0]], planes_[1][plane_index[1]],
                 planes_[2][plane_index[2]]);
    return find_or_add_double(p, {2 * plane_index[0], 2 * plane_index[1], 2 * plane_index[2]});
  }
  /// A constructed point; `known` has the codes the construction guarantees, unknown_code
  /// elsewhere.
  int constructed(const ExactCoordinates& x, Codes known) {
    const Vec3 r(round_to_double(x[0]), round_to_double(x[1]), round_to_double(x[2]));
    for (int a = 0; a < 3; ++a) {
      if (known[a] == unknown_code) known[a] = grid_code(x[a], planes_[a]);
    }
    const int first = first_rounded_to(r);
    for (int v = first; v >= 0; v = next_[v]) {
      if (equal(v, x)) return v;
    }
    const int v = add(r, known, first);
    constructed_[v] = static_cast<int>(coordinates_.size());
    coordinates_.push_back(x);
    exact_.emplace_back(FT(x[0]), FT(x[1]), FT(x[2]));
    return v;
  }

  [[nodiscard]] const ExactPoint& exact(int v) const { return exact_[v]; }
  [[nodiscard]] const Vec3& rounded(int v) const { return rounded_[v]; }
  [[nodiscard]] int code(int v, int axis) const { return codes_[v][axis]; }
  /// The first vertex that rounds to the same double point as `v` (usually `v` itself).
  [[nodiscard]] int welded(int v) const { return welded_[v]; }
  [[nodiscard]] int size() const { return static_cast<int>(rounded_.size()); }

 private:
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      const std::hash<double> h;
      return h(k.x) ^ (h(k.y) * 1000003u) ^ (h(k.z) * 998244353u);
    }
  };

  Codes codes_of(const Vec3& p) const {
    return {grid_code(p.x(), planes_[0]), grid_code(p.y(), planes_[1]),
            grid_code(p.z(), planes_[2])};
  }
  // The first vertex rounding to `r`, or -1.
  int first_rounded_to(const Vec3& r) const {
    // + 0.0 turns -0.0 into +0.0, which compares equal and must hash equal.
    const auto it = first_.find(Key{r.x() + 0.0, r.y() + 0.0, r.z() + 0.0});
    return it == first_.end() ? -1 : it->second;
  }
  // Is vertex v exactly at x?
  bool equal(int v, const ExactCoordinates& x) const {
    if (constructed_[v] >= 0) return coordinates_[constructed_[v]] == x;
    const Vec3& p = rounded_[v];
    return ET(p.x()) == x[0] && ET(p.y()) == x[1] && ET(p.z()) == x[2];
  }
  // A point with double coordinates: equal to a vertex rounding to it that is no constructed
  // point, else to a constructed one with the same exact coordinates.
  int find_or_add_double(const Vec3& p, const Codes& codes) {
    const int first = first_rounded_to(p);
    for (int v = first; v >= 0; v = next_[v]) {
      if (constructed_[v] < 0) return v;
    }
    if (first >= 0) {
      const ExactCoordinates x{ET(p.x()), ET(p.y()), ET(p.z())};
      for (int v = first; v >= 0; v = next_[v]) {
        if (equal(v, x)) return v;
      }
    }
    const int v = add(p, codes, first);
    exact_.emplace_back(p.x(), p.y(), p.z());
    return v;
  }
  // A new vertex rounding to r after the others there (`first`, or -1 for none).
  int add(const Vec3& r, const Codes& codes, int first) {
    const int v = size();
    if (first < 0) {
      first_.emplace(Key{r.x() + 0.0, r.y() + 0.0, r.z() + 0.0}, v);
    } else {
      int last = first;
      while (next_[last] >= 0) last = next_[last];
      next_[last] = v;
    }
    next_.push_back(-1);
    welded_.push_back(first < 0 ? v : first);
    constructed_.push_back(-1);
    rounded_.push_back(r);
    codes_.push_back(codes);
    return v;
  }

  const Planes& planes_;
  std::vector<int> of_solid_;
  std::vector<ExactPoint> exact_;
  std::vector<Vec3> rounded_;
  std::vector<Codes> codes_;
  std::vector<int> welded_;
  std::vector<int> next_;         // the next vertex rounding to the same point, or -1
  std::vector<int> constructed_;  // index into coordinates_, -1 for double coordinates
  std::vector<ExactCoordinates> coordinates_;
  std::unordered_map<Key, int, KeyHash> first_;
};

// What a polygon edge lies on: edge `edge` of the solid's triangle (from its corner `edge` to
// the next), or, when edge < 0, the line where the triangle meets plane `plane` of `axis`.
struct Support {
  int edge = -1;
  int axis = -1;
  int plane = -1;
};

// A convex piece of a solid triangle, in the triangle's orientation; supports[k] is what the
// edge from vertices[k] to vertices[k + 1] lies on.
struct Polygon {
  std::vector<int> vertices;
  std::vector<Support> supports;
};

// Splits one solid triangle by every grid plane crossing it. A new vertex is computed from the
// triangle's own double corners and the planes it lies on, never from earlier constructions.
class TriangleSplitter {
 public:
  /// The triangle with corners at `corners`, pool vertices `vertices`.
  TriangleSplitter(const std::array<Vec3, 3>& corners, const std::array<int, 3>& vertices,
                   const Planes& planes, VertexPool& pool)
      : planes_(planes), pool_(pool), corners_(corners) {
    whole_.vertices = {vertices[0], vertices[1], vertices[2]};
    whole_.supports = {{0, -1, -1}, {1, -1, -1}, {2, -1, -1}};
  }

  /// The pieces, each lying in one closed cell of the grid (or outside it).
  std::vector<Polygon> pieces() {
    std::vector<Polygon> current = {whole_};
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Polygon> next;
      for (Polygon& polygon : current) split_along(std::move(polygon), axis, next);
      current = std::move(next);
    }
    return current;
  }

 private:
  void split_along(Polygon polygon, int axis, std::vector<Polygon>& out) {
    int lo = pool_.code(polygon.vertices[0], axis), hi = lo;
    for (int v : polygon.vertices) {
      lo = std::min(lo, pool_.code(v, axis));
      hi = std::max(hi, pool_.code(v, axis));
    }
    for (int plane = (lo + 2) / 2; 2 * plane < hi; ++plane) {
      auto [below, above] = split(polygon, axis, plane);
      out.push_back(std::move(below));
      polygon = std::move(above);
    }
    out.push_back(std::move(polygon));
  }

  // Sutherland-Hodgman on exact codes: the plane crosses the polygon's interior.
  std::pair<Polygon, Polygon> split(const Polygon& polygon, int axis, int plane) {
    const int n = static_cast<int>(polygon.vertices.size());
    const auto side = [&](int v) {
      const int c = pool_.code(v, axis) - 2 * plane;
      return c < 0 ? -1 : (c > 0 ? 1 : 0);
    };
    struct Corner {
      int vertex;
      int origin;  // the input edge the output edge starting here lies on, unless on the cut
    };
    std::vector<Corner> below, above;
    for (int k = 0; k < n; ++k) {
      const int from = polygon.vertices[k], to = polygon.vertices[(k + 1) % n];
      const int s_from = side(from), s_to = side(to);
      if (s_from <= 0) below.push_back({from, k});
      if (s_from >= 0) above.push_back({from, k});
      if (s_from * s_to < 0) {
        const int x = crossing(polygon.supports[k], axis, plane);
        below.push_back({x, k});
        above.push_back({x, k});
      }
    }
    const auto assemble = [&](const std::vector<Corner>& corners) {
      Polygon out;
      const int m = static_cast<int>(corners.size());
      for (int j = 0; j < m; ++j) {
        const int a = corners[j].vertex, b = corners[(j + 1) % m].vertex;
        out.vertices.push_back(a);
        const bool on_cut = side(a) == 0 && side(b) == 0;
        out.supports.push_back(on_cut ? Support{-1, axis, plane}
                                      : polygon.supports[corners[j].origin]);
      }
      return out;
    };
    return {assemble(below), assemble(above)};
  }

  // The vertex where the line `support` crosses plane `plane` of `axis`.
  int crossing(const Support& support, int axis, int plane) {
    const double c = planes_[axis][plane];
    Codes known = {unknown_code, unknown_code, unknown_code};
    known[axis] = 2 * plane;
    std::array<ET, 3> x;
    x[axis] = ET(c);
    if (support.edge >= 0) {
      const Vec3& p = corners_[support.edge];
      const Vec3& q = corners_[(support.edge + 1) % 3];
      const ET t = (ET(c) - ET(p[axis])) / (ET(q[axis]) - ET(p[axis]));
      for (int b = 0; b < 3; ++b) {
        if (b != axis) x[b] = ET(p[b]) + t * (ET(q[b]) - ET(p[b]));
      }
    } else {
      // On the triangle's plane n.(X - A) = 0 with X[axis] = c and X[b] = d: solve for X[e].
      // The cut line crosses the plane, so it is not parallel to it and n[e] != 0.
      const int b = support.axis, e = 3 - axis - b;
      const double d = planes_[b][support.plane];
      known[b] = 2 * support.plane;
      const std::array<ET, 3>& n = normal();
      const Vec3& a = corners_[0];
      x[b] = ET(d);
      x[e] = ET(a[e]) - (n[axis] * (ET(c) - ET(a[axis])) + n[b] * (ET(d) - ET(a[b]))) / n[e];
    }
    return pool_.constructed(x, known);
  }

  const std::array<ET, 3>& normal() {
    if (!normal_) {
      std::array<ET, 3> u, w;
      for (int k = 0; k < 3; ++k) {
        u[k] = ET(corners_[1][k]) - ET(corners_[0][k]);
        w[k] = ET(corners_[2][k]) - ET(corners_[0][k]);
      }
      normal_ = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    }
    return *normal_;
  }

  const Planes& planes_;
  VertexPool& pool_;
  std::array<Vec3, 3> corners_;
  Polygon whole_;
  std::optional<std::array<ET, 3>> normal_;
};

// The sign of a triangle's normal along `axis` (exact on the double corners).
int facing(const std::array<Vec3, 3>& corners, int axis) {
  const int u = u_axis(axis), v = v_axis(axis);
  const auto project = [&](int k) { return cgal::Epick::Point_2(corners[k][u], corners[k][v]); };
  return static_cast<int>(CGAL::orientation(project(0), project(1), project(2)));
}

struct Piece {
  std::vector<int> vertices;
  int face = -1;           ///< the solid triangle it is part of
  int in_plane_axis = -1;  ///< the axis of the grid plane the piece lies in, if any
  bool kept = false;       ///< its material lies in a cell of the region
};

// An edge of a piece lying in a grid plane (inside the region's box), in the piece's
// orientation.
struct PlaneEdge {
  int from, to;
  int face;
  bool of_in_plane_piece;
};

using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb =
    CGAL::Constrained_triangulation_face_base_2<K,
                                                CGAL::Triangulation_face_base_with_info_2<int, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

using SideOfSolid = CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick>;

struct Output {
  std::vector<Triangle> faces;  // pool indices
  std::vector<char> on_solid;
  int failed_caps = 0;
};

// The solid's surface along one cross-section edge: the pieces running along it.
struct SurfaceEdge {
  std::uint64_t key;
  std::vector<PlaneEdge> uses;
};

}  // namespace

struct PreparedSolid {
  Mesh solid;
  double snap_tolerance = 0.0;  ///< model units
  std::vector<Box> face_boxes;
  cgal::InexactMesh inexact;
  std::unique_ptr<SideOfSolid> side;
};

namespace {

class Clip {
 public:
  Clip(const PreparedSolid& prepared, const Region& region)
      : solid_(prepared.solid),
        prepared_(prepared),
        region_(region),
        planes_(region.planes()),
        pool_(prepared.solid.vertices.size(), planes_),
        snapped_(prepared.solid.vertices.size()),
        snapped_known_(prepared.solid.vertices.size(), 0),
        plane_vertices_(planes_count()),
        plane_edges_(planes_count()) {}

  ClippedSolid run() {
    Box reach = region_.box();
    reach.lo.array() -= 2 * prepared_.snap_tolerance;
    reach.hi.array() += 2 * prepared_.snap_tolerance;
    for (int f = 0; f < static_cast<int>(solid_.faces.size()); ++f) {
      if (prepared_.face_boxes[f].intersects(reach)) add_pieces(f);
    }
    collect_plane_geometry();
    Output out;
    for (const Piece& piece : pieces_) {
      if (!piece.kept) continue;
      for (std::size_t k = 1; k + 1 < piece.vertices.size(); ++k) {
        out.faces.push_back({piece.vertices[0], piece.vertices[k], piece.vertices[k + 1]});
        out.on_solid.push_back(1);
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (int plane = 0; plane < static_cast<int>(planes_[axis].size()); ++plane)
        add_caps(axis, plane, out);
    }
    ClippedSolid result = assemble(out, rounding_welds());
    if (result.defects.ok()) return result;
    // Where the solid grazes a grid line, exact vertices a few ulps apart can round into a
    // fold; welding those closer than the snap tolerance removes it.
    ClippedSolid welded = assemble(out, near_welds(prepared_.snap_tolerance));
    return welded.defects.ok() ? welded : result;
  }

 private:
  [[nodiscard]] std::size_t planes_count() const {
    return planes_[0].size() + planes_[1].size() + planes_[2].size();
  }
  [[nodiscard]] std::size_t plane_slot(int axis, int plane) const {
    std::size_t slot = static_cast<std::size_t>(plane);
    for (int a = 0; a < axis; ++a) slot += planes_[a].size();
    return slot;
  }
  // Inside the closed box on the axes other than `axis`.
  [[nodiscard]] bool in_box_across(int v, int axis) const {
    for (int b = 0; b < 3; ++b) {
      if (b == axis) continue;
      const int c = pool_.code(v, b);
      if (c < 0 || c > 2 * static_cast<int>(planes_[b].size()) - 2) return false;
    }
    return true;
  }

  // Solid vertex v with each coordinate within the snap tolerance of a grid plane moved onto
  // the nearest such plane: a vertex a few ulps off a plane would otherwise give pieces and
  // caps a few ulps wide, which rounding collapses.
  const Vec3& snapped(int v) {
    if (!snapped_known_[v]) {
      Vec3 p = solid_.vertices[v];
      for (int a = 0; a < 3; ++a) {
        const std::vector<double>& planes = planes_[a];
        const auto it = std::lower_bound(planes.begin(), planes.end(), p[a]);
        double best = prepared_.snap_tolerance;
        double target = p[a];
        for (auto c = it == planes.begin() ? it : it - 1; c != planes.end() && c <= it; ++c) {
          if (std::abs(*c - p[a]) <= best) {
            best = std::abs(*c - p[a]);
            target = *c;
          }
        }
        p[a] = target;
      }
      snapped_[v] = p;
      snapped_known_[v] = 1;
    }
    return snapped_[v];
  }
  std::array<Vec3, 3> corners(int face) {
    const Triangle& t = solid_.faces[face];
    return {snapped(t[0]), snapped(t[1]), snapped(t[2])};
  }
  ExactPoint corner_point(int face, int k) const {
    const Vec3& p = snapped_[solid_.faces[face][k]];
    return {p.x(), p.y(), p.z()};
  }

  void add_pieces(int face) {
    const std::array<Vec3, 3> at = corners(face);
    const Triangle& t = solid_.faces[face];
    const std::array<int, 3> vertices = {pool_.solid_vertex(t[0], at[0]),
                                         pool_.solid_vertex(t[1], at[1]),
                                         pool_.solid_vertex(t[2], at[2])};
    TriangleSplitter splitter(at, vertices, planes_, pool_);
    for (Polygon& polygon : splitter.pieces()) {
      Piece piece;
      piece.vertices = std::move(polygon.vertices);
      piece.face = face;
      std::array<int, 3> cell{};
      for (int axis = 0; axis < 3; ++axis) {
        int lo = pool_.code(piece.vertices[0], axis), hi = lo;
        for (int v : piece.vertices) {
          lo = std::min(lo, pool_.code(v, axis));
          hi = std::max(hi, pool_.code(v, axis));
        }
        if (lo == hi && lo % 2 == 0) {
          // In a grid plane: the material is on the side its outward normal points away from.
          piece.in_plane_axis = axis;
          cell[axis] = facing(at, axis) > 0 ? lo / 2 - 1 : lo / 2;
        } else {
          cell[axis] = slab_of(lo, hi);
        }
      }
      piece.kept = inside(region_, cell);
      pieces_.push_back(std::move(piece));
    }
  }

  // Buckets the vertices and piece edges lying in each grid plane inside the box.
  void collect_plane_geometry() {
    for (int v = 0; v < pool_.size(); ++v) {
      for (int axis = 0; axis < 3; ++axis) {
        const int c = pool_.code(v, axis);
        if (c % 2 == 0 && c >= 0 && in_box_across(v, axis))
          plane_vertices_[plane_slot(axis, c / 2)].push_back(v);
      }
    }
    for (const Piece& piece : pieces_) {
      const int n = static_cast<int>(piece.vertices.size());
      for (int k = 0; k < n; ++k) {
        const int a = piece.vertices[k], b = piece.vertices[(k + 1) % n];
        // A piece may repeat a vertex where a cut passed through it: no edge there (and a
        // constraint from a vertex to itself crashes the triangulation).
        if (a == b) continue;
        for (int axis = 0; axis < 3; ++axis) {
          const int c = pool_.code(a, axis);
          if (c % 2 != 0 || c < 0 || pool_.code(b, axis) != c) continue;
          if (!in_box_across(a, axis) || !in_box_across(b, axis)) continue;
          plane_edges_[plane_slot(axis, c / 2)].push_back(
              {a, b, piece.face, piece.in_plane_axis == axis});
        }
      }
    }
  }

  // Whether the cell face (u, v) of plane `plane` of `axis` separates a region cell from a
  // non-region cell; `lower_in` tells which side is the region's.
  [[nodiscard]] bool boundary_face(int axis, int plane, int u, int v, bool& lower_in) const {
    lower_in = inside(region_, cell_index(axis, plane - 1, u, v));
    return lower_in != inside(region_, cell_index(axis, plane, u, v));
  }

  // The caps of one grid plane: its boundary faces where they lie inside the solid, as the
  // triangles of a constrained Delaunay triangulation of the plane's vertices, constrained by
  // the solid's cross-section and the grid lines.
  void add_caps(int axis, int plane, Output& out) {
    const int u = u_axis(axis), v = v_axis(axis);
    const int nu = region_.cell_count(u), nv = region_.cell_count(v);
    bool any = false, lower_in = false;
    for (int j = 0; j < nu && !any; ++j) {
      for (int k = 0; k < nv && !any; ++k) any = boundary_face(axis, plane, j, k, lower_in);
    }
    if (!any) return;

    std::vector<int>& points = plane_vertices_[plane_slot(axis, plane)];
    std::vector<std::vector<int>> corner(nu + 1, std::vector<int>(nv + 1));
    for (int j = 0; j <= nu; ++j) {
      for (int k = 0; k <= nv; ++k) {
        corner[j][k] = pool_.corner(cell_index(axis, plane, j, k));
        points.push_back(corner[j][k]);
      }
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());

    Cdt cdt;
    std::vector<std::pair<K::Point_2, int>> located;
    located.reserve(points.size());
    for (int p : points) {
      const ExactPoint& x = pool_.exact(p);
      located.emplace_back(K::Point_2(x[u], x[v]), p);
    }
    cdt.insert(located.begin(), located.end());
    std::unordered_map<int, Cdt::Vertex_handle> handle;
    for (auto vh : cdt.finite_vertex_handles()) handle.emplace(vh->info(), vh);
    const auto endpoint = [&](std::uint64_t key, int end) {
      return handle.at(static_cast<int>(end == 0 ? key >> 32 : key & 0xffffffffu));
    };

    const std::vector<SurfaceEdge> surface = surface_edges(axis, plane);
    try {
      for (const SurfaceEdge& e : surface)
        cdt.insert_constraint(endpoint(e.key, 0), endpoint(e.key, 1));
      for (int j = 0; j <= nu; ++j) {
        for (int k = 0; k <= nv; ++k) {
          if (k < nv) cdt.insert_constraint(handle.at(corner[j][k]), handle.at(corner[j][k + 1]));
          if (j < nu) cdt.insert_constraint(handle.at(corner[j][k]), handle.at(corner[j + 1][k]));
        }
      }
    } catch (const Cdt::Intersection_of_constraints_exception&) {
      ++out.failed_caps;  // crossing cross-section edges: the solid intersects itself
      return;
    }
    for (const SurfaceEdge& e : surface) {
      if (!cdt.is_edge(endpoint(e.key, 0), endpoint(e.key, 1))) {
        ++out.failed_caps;  // a vertex on a cross-section edge: the solid touches itself
        return;
      }
    }
    emit_inside_triangles(cdt, surface, axis, plane, out);
  }

  // The solid's surface in the plane, as the edges that separate inside from outside there:
  // the edges of pieces crossing or touching the plane, and the outline of the pieces lying in
  // it. Sorted by key.
  std::vector<SurfaceEdge> surface_edges(int axis, int plane) const {
    std::vector<PlaneEdge> edges = plane_edges_[plane_slot(axis, plane)];
    std::sort(edges.begin(), edges.end(), [](const PlaneEdge& x, const PlaneEdge& y) {
      return std::make_pair(edge_key(x.from, x.to), x.face) <
             std::make_pair(edge_key(y.from, y.to), y.face);
    });
    std::vector<SurfaceEdge> surface;
    for (std::size_t i = 0; i < edges.size();) {
      SurfaceEdge e{edge_key(edges[i].from, edges[i].to), {}};
      int in_plane = 0;
      for (; i < edges.size() && edge_key(edges[i].from, edges[i].to) == e.key; ++i) {
        // A triangle crossing the plane contributes the edge twice, once per side.
        if (e.uses.empty() || e.uses.back().face != edges[i].face) e.uses.push_back(edges[i]);
        in_plane += edges[i].of_in_plane_piece ? 1 : 0;
      }
      if (in_plane != static_cast<int>(e.uses.size()) || in_plane == 1)
        surface.push_back(std::move(e));
    }
    return surface;
  }

  // Groups the triangulation's faces into components bounded by the solid's surface, decides
  // each component from the pieces along one of its surface edges, and outputs the faces of
  // components inside the solid that lie in a boundary face, oriented out of the region.
  void emit_inside_triangles(Cdt& cdt, const std::vector<SurfaceEdge>& surface, int axis, int plane,
                             Output& out) {
    const auto surface_edge = [&](int a, int b) -> const SurfaceEdge* {
      const std::uint64_t key = edge_key(a, b);
      const auto it =
          std::lower_bound(surface.begin(), surface.end(), key,
                           [](const SurfaceEdge& e, std::uint64_t k) { return e.key < k; });
      return it != surface.end() && it->key == key ? &*it : nullptr;
    };
    std::vector<int> state = components(cdt, surface_edge);
    for (auto f : cdt.finite_face_handles()) {
      for (int i = 0; i < 3 && state[f->info()] < 0; ++i) {
        const int a = f->vertex(Cdt::ccw(i))->info(), b = f->vertex(Cdt::cw(i))->info();
        if (const SurfaceEdge* e = surface_edge(a, b))
          state[f->info()] = inside_beside(*e, f->vertex(i)->info(), axis) ? 1 : 0;
      }
    }
    const int u = u_axis(axis), v = v_axis(axis);
    for (auto f : cdt.finite_face_handles()) {
      std::array<int, 3> t = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
      const auto slab = [&](int along) {
        int lo = pool_.code(t[0], along), hi = lo;
        for (int x : t) {
          lo = std::min(lo, pool_.code(x, along));
          hi = std::max(hi, pool_.code(x, along));
        }
        return slab_of(lo, hi);
      };
      bool lower_in = false;
      if (!boundary_face(axis, plane, slab(u), slab(v), lower_in)) continue;
      // A component without surface edges is the whole plane, which the solid's surface then
      // meets at most in isolated points.
      if (state[f->info()] < 0) state[f->info()] = plane_inside(cdt, axis, plane) ? 1 : 0;
      if (state[f->info()] == 0) continue;
      if (!lower_in) std::swap(t[1], t[2]);
      out.faces.push_back(t);
      out.on_solid.push_back(0);
    }
  }

  // Labels the finite faces with component indices (in face_info); faces of one component are
  // connected across edges that are not on the solid's surface. Returns an undecided state
  // (-1) per component.
  template <class SurfaceLookup>
  static std::vector<int> components(Cdt& cdt, const SurfaceLookup& surface_edge) {
    for (auto f : cdt.finite_face_handles()) f->info() = -1;
    std::vector<int> state;
    std::vector<Cdt::Face_handle> stack;
    for (auto seed : cdt.finite_face_handles()) {
      if (seed->info() >= 0) continue;
      seed->info() = static_cast<int>(state.size());
      state.push_back(-1);
      stack.push_back(seed);
      while (!stack.empty()) {
        const Cdt::Face_handle f = stack.back();
        stack.pop_back();
        for (int i = 0; i < 3; ++i) {
          const Cdt::Face_handle g = f->neighbor(i);
          if (cdt.is_infinite(g) || g->info() >= 0) continue;
          if (surface_edge(f->vertex(Cdt::ccw(i))->info(), f->vertex(Cdt::cw(i))->info())) continue;
          g->info() = f->info();
          stack.push_back(g);
        }
      }
    }
    return state;
  }

  // Whether the points of the plane next to surface edge `e`, on the side of vertex `w`, are
  // inside the solid, from the one or two solid triangles along e (exact).
  bool inside_beside(const SurfaceEdge& e, int w, int axis) const {
    const ExactPoint& beside = pool_.exact(w);
    const auto side_of = [&](int face) {
      return CGAL::orientation(corner_point(face, 0), corner_point(face, 1), corner_point(face, 2),
                               beside);
    };
    if (e.uses.size() == 1) return side_of(e.uses[0].face) == CGAL::NEGATIVE;
    const PlaneEdge& first = e.uses[0];
    const PlaneEdge& second = e.uses[1];
    // Reflex: the second triangle's far corner lies outside the first triangle's plane.
    const int far = far_corner(second.face, first.face);
    const CGAL::Orientation fold =
        CGAL::orientation(corner_point(first.face, 0), corner_point(first.face, 1),
                          corner_point(first.face, 2), corner_point(second.face, far));
    for (int which = 0; which < 2; ++which) {
      const PlaneEdge& flat = e.uses[which];
      const PlaneEdge& other = e.uses[1 - which];
      if (!flat.of_in_plane_piece) continue;
      const auto project = [&](int x) {
        const ExactPoint& p = pool_.exact(x);
        return K::Point_2(p[u_axis(axis)], p[v_axis(axis)]);
      };
      const int flat_side = facing(corners_of(flat.face), axis);
      if (static_cast<int>(CGAL::orientation(project(flat.from), project(flat.to), project(w))) ==
          flat_side)
        return false;  // on the piece lying in the plane: surface, not inside
      const CGAL::Orientation other_fold = CGAL::orientation(
          corner_point(flat.face, 0), corner_point(flat.face, 1), corner_point(flat.face, 2),
          corner_point(other.face, far_corner(other.face, flat.face)));
      return other_fold == CGAL::POSITIVE;
    }
    const bool in_first = side_of(first.face) == CGAL::NEGATIVE;
    const bool in_second = side_of(second.face) == CGAL::NEGATIVE;
    return fold == CGAL::POSITIVE ? in_first || in_second : in_first && in_second;
  }

  // The corner of `face` that is not a corner of `other` (they share an edge).
  int far_corner(int face, int other) const {
    const Triangle& t = solid_.faces[face];
    const Triangle& o = solid_.faces[other];
    for (int k = 0; k < 3; ++k) {
      if (std::find(o.begin(), o.end(), t[k]) == o.end()) return k;
    }
    return 0;
  }
  std::array<Vec3, 3> corners_of(int face) const {
    const Triangle& t = solid_.faces[face];
    return {snapped_[t[0]], snapped_[t[1]], snapped_[t[2]]};
  }

  // Whether a plane that the solid's surface does not cross lies inside the solid, from a
  // point well inside its largest triangle.
  bool plane_inside(const Cdt& cdt, int axis, int plane) const {
    Vec3 best = Vec3::Zero();
    double best_area = -1.0;
    for (auto f : cdt.finite_face_handles()) {
      const Vec3& a = pool_.rounded(f->vertex(0)->info());
      const Vec3& b = pool_.rounded(f->vertex(1)->info());
      const Vec3& c = pool_.rounded(f->vertex(2)->info());
      const double area = (b - a).cross(c - a).norm();
      if (area > best_area) {
        best_area = area;
        best = (a + b + c) / 3.0;
      }
    }
    best[axis] = planes_[axis][plane];
    return (*prepared_.side)(cgal::Epick::Point_3(best.x(), best.y(), best.z())) ==
           CGAL::ON_BOUNDED_SIDE;
  }

  ClippedSolid assemble(const Output& out, const std::vector<int>& weld) const;
  [[nodiscard]] std::vector<int> rounding_welds() const;
  [[nodiscard]] std::vector<int> near_welds(double tolerance) const;

  const Mesh& solid_;
  const PreparedSolid& prepared_;
  const Region& region_;
  const Planes& planes_;
  VertexPool pool_;
  std::vector<Vec3> snapped_;
  std::vector<char> snapped_known_;
  std::vector<Piece> pieces_;
  std::vector<std::vector<int>> plane_vertices_;
  std::vector<std::vector<PlaneEdge>> plane_edges_;
};

// Edge and vertex manifoldness of an indexed triangle mesh.
void count_topology_defects(const Mesh& mesh, ClipDefects& defects) {
  const ManifoldDefects counted = count_manifold_defects(mesh);
  defects.boundary_edges = counted.boundary_edges;
  defects.non_manifold_edges = counted.non_manifold_edges + counted.misoriented_edges;
  defects.non_manifold_vertices = counted.non_manifold_vertices;
}

cgal::Epick::Point_3 point_of(const Mesh& mesh, int v) {
  const Vec3& p = mesh.vertices[v];
  return {p.x(), p.y(), p.z()};
}

bool collinear(const Mesh& mesh, const Triangle& t) {
  return CGAL::collinear(point_of(mesh, t[0]), point_of(mesh, t[1]), point_of(mesh, t[2]));
}

// Pairs of faces that rounding made cross each other.
void count_self_intersections(const Mesh& mesh, ClipDefects& defects) {
  const auto pairs = intersecting_faces(mesh);
  defects.self_intersecting_pairs = pairs ? static_cast<int>(pairs->size()) : 1;
}

// Faces whose rounded corners are collinear (distinct points, after welding).
void count_degenerate_faces(const Mesh& mesh, ClipDefects& defects) {
  for (const Triangle& t : mesh.faces) defects.degenerate_faces += collinear(mesh, t) ? 1 : 0;
}

// A face whose rounded corners are collinear, C strictly between A and B, is repaired by
// flipping AB (flip_thin_faces): the two new faces cover the same rounded surface (A-B-C had
// none) with positive areas, on the solid when either old one was. Returns the flips made.
int flip_collinear_faces(Mesh& mesh, std::vector<char>& on_solid) {
  return flip_thin_faces(
      mesh, [](const Mesh& m, const Triangle& t) { return collinear(m, t); },
      [&](int f, int g) {
        on_solid[f] = on_solid[g] = static_cast<char>(on_solid[f] || on_solid[g]);
      });
}

// Zero-area faces whose edges cancel each other, as a face and its reverse that welding and
// flips can leave where the solid grazes a grid line, bound nothing and make their edges
// non-manifold: they are dropped, with the vertices no other face uses. Returns how many.
int drop_cancelling_faces(ClippedSolid& clip) {
  const std::vector<int> cancelling = cancelling_zero_area_faces(clip.mesh);
  if (cancelling.empty()) return 0;
  std::vector<char> drop(clip.mesh.faces.size(), 0);
  for (int f : cancelling) drop[f] = 1;
  std::vector<char> on_solid;
  std::vector<int> index(clip.mesh.vertices.size(), -1);
  Mesh mesh;
  std::vector<K::Point_3> exact;
  for (std::size_t f = 0; f < drop.size(); ++f) {
    if (drop[f]) continue;
    Triangle t = clip.mesh.faces[f];
    for (int& x : t) {
      if (index[x] < 0) {
        index[x] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(clip.mesh.vertices[x]);
        exact.push_back(clip.exact_vertices[x]);
      }
      x = index[x];
    }
    mesh.faces.push_back(t);
    on_solid.push_back(clip.on_solid[f]);
  }
  clip.mesh = std::move(mesh);
  clip.exact_vertices = std::move(exact);
  clip.on_solid = std::move(on_solid);
  return static_cast<int>(cancelling.size());
}

// Distinct exact vertices that round to one double point (where the solid's surface passes
// within a few ulps of a grid line or corner) become one vertex; the faces between them had no
// rounded area and are dropped.
ClippedSolid Clip::assemble(const Output& out, const std::vector<int>& weld) const {
  ClippedSolid result;
  std::vector<int> index(pool_.size(), -1);
  result.mesh.faces.reserve(out.faces.size());
  for (std::size_t f = 0; f < out.faces.size(); ++f) {
    Triangle welded{};
    for (int k = 0; k < 3; ++k) welded[k] = weld[out.faces[f][k]];
    if (welded[0] == welded[1] || welded[1] == welded[2] || welded[2] == welded[0]) {
      ++result.dropped_faces;
      continue;
    }
    for (int& x : welded) {
      if (index[x] < 0) {
        index[x] = static_cast<int>(result.exact_vertices.size());
        result.exact_vertices.push_back(pool_.exact(x));
        result.mesh.vertices.push_back(pool_.rounded(x));
      }
      x = index[x];
    }
    result.mesh.faces.push_back(welded);
    result.on_solid.push_back(out.on_solid[f]);
  }
  for (int v = 0; v < pool_.size(); ++v) result.welded_vertices += weld[v] != v ? 1 : 0;
  result.flipped_edges = flip_collinear_faces(result.mesh, result.on_solid);
  result.dropped_faces += drop_cancelling_faces(result);
  result.defects.failed_caps = out.failed_caps;
  count_topology_defects(result.mesh, result.defects);
  count_degenerate_faces(result.mesh, result.defects);
  if (result.defects.ok()) count_self_intersections(result.mesh, result.defects);
  return result;
}

std::vector<int> Clip::rounding_welds() const {
  std::vector<int> weld(pool_.size());
  for (int v = 0; v < pool_.size(); ++v) weld[v] = pool_.welded(v);
  return weld;
}

// Vertices whose rounded points are within `tolerance` on every axis (chains of them) become
// one. Each group keeps the member on the most grid planes, then the least rounded point, so
// that clips of neighbouring regions, which share these vertices, weld them alike.
std::vector<int> Clip::near_welds(double tolerance) const {
  const int n = pool_.size();
  std::vector<int> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  const auto key = [&](int v) {
    const Vec3& r = pool_.rounded(v);
    return std::make_tuple(r.x(), r.y(), r.z());
  };
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) { return key(a) < key(b); });
  DisjointSets groups(n);
  for (int i = 0; i < n; ++i) {
    const Vec3& a = pool_.rounded(by_x[i]);
    for (int j = i + 1; j < n && pool_.rounded(by_x[j]).x() - a.x() <= tolerance; ++j) {
      if ((pool_.rounded(by_x[j]) - a).cwiseAbs().maxCoeff() <= tolerance)
        groups.unite(by_x[i], by_x[j]);
    }
  }
  const auto planes_on = [&](int v) {
    int count = 0;
    for (int axis = 0; axis < 3; ++axis)
      count += pool_.code(v, axis) >= 0 && pool_.code(v, axis) % 2 == 0;
    return count;
  };
  std::vector<int> keeper(n, -1);
  for (int v : by_x) {
    int& k = keeper[groups.find(v)];
    if (k < 0 || planes_on(v) > planes_on(k)) k = v;
  }
  std::vector<int> weld(n);
  for (int v = 0; v < n; ++v) weld[v] = keeper[groups.find(v)];
  return weld;
}

}  // namespace

RegionClipper::RegionClipper(const Mesh& solid, double snap_tolerance)
    : prepared_(std::make_unique<PreparedSolid>()) {
  prepared_->solid = solid;
  prepared_->snap_tolerance = snap_tolerance * bounding_box_diagonal(solid);
  prepared_->face_boxes.reserve(solid.faces.size());
  for (int f = 0; f < static_cast<int>(solid.faces.size()); ++f)
    prepared_->face_boxes.push_back(face_box(solid, f));
  prepared_->inexact = cgal::to_surface_mesh<cgal::InexactMesh>(solid);
  prepared_->side = std::make_unique<SideOfSolid>(prepared_->inexact);
  if (!solid.vertices.empty()) {
    // Builds the point-location tree now rather than in the first concurrent query.
    const Vec3& p = solid.vertices[0];
    (*prepared_->side)(cgal::Epick::Point_3(p.x(), p.y(), p.z()));
  }
}

RegionClipper::~RegionClipper() = default;

ClippedSolid RegionClipper::clip(const Region& region) const {
  if (region.empty()) return {};
  return Clip(*prepared_, region).run();
}

}  // namespace hfb
