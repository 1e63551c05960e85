#include "hfb/grow/contacts.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

namespace hfb {

namespace {

// The side (+1, -1) of `level` on which a coordinate range lies strictly; 0 if none.
int strict_side(double lo, double hi, double level) {
  return lo > level ? 1 : hi < level ? -1 : 0;
}

// Faces around a contact that rise towards `side` enclose outside space when their outward
// normals, summed with their areas, point that way too (they face into the cone or wedge).
bool encloses_outside(const Vec3& area_sum, int axis, int side) {
  return side * area_sum[axis] > 0.0;
}

void add_vertex_contacts(const Mesh& mesh, std::vector<ConcaveContact>& out) {
  // Per vertex, the range of its neighbours' coordinates and its faces' summed area vectors.
  const std::size_t n = mesh.vertices.size();
  std::vector<Box> around(n);
  std::vector<Vec3> area_sums(n, Vec3::Zero());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    const Vec3 area = area_vector(mesh, f);
    for (int i = 0; i < 3; ++i) {
      around[t[i]].extend(mesh.vertices[t[(i + 1) % 3]]);
      area_sums[t[i]] += area;
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (around[v].empty()) continue;
    const Vec3& p = mesh.vertices[v];
    for (int axis = 0; axis < 3; ++axis) {
      const int side = strict_side(around[v].lo[axis], around[v].hi[axis], p[axis]);
      if (side != 0 && encloses_outside(area_sums[v], axis, side)) {
        out.push_back({p, p, axis, side});
      }
    }
  }
}

// One side of an edge whose ends share a coordinate: the face's corner opposite it.
struct EdgeSide {
  int u, v;  // the edge's ends, u < v
  int face, opposite;
};

void add_edge_contacts(const Mesh& mesh, std::vector<ConcaveContact>& out) {
  // Only edges lying in an axis plane can be contacts: on curved surfaces, very few.
  std::vector<EdgeSide> sides;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    for (int i = 0; i < 3; ++i) {
      const auto [u, v] = std::minmax(t[i], t[(i + 1) % 3]);
      if ((mesh.vertices[u].array() == mesh.vertices[v].array()).any()) {
        sides.push_back({u, v, f, t[(i + 2) % 3]});
      }
    }
  }
  std::sort(sides.begin(), sides.end(), [](const EdgeSide& a, const EdgeSide& b) {
    return std::tie(a.u, a.v, a.face) < std::tie(b.u, b.v, b.face);
  });
  for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
    const EdgeSide& x = sides[i];
    const EdgeSide& y = sides[i + 1];
    if (x.u != y.u || x.v != y.v) continue;  // a closed manifold edge has exactly two sides
    const Vec3& a = mesh.vertices[x.u];
    const Vec3& b = mesh.vertices[x.v];
    const Vec3 area_sum = area_vector(mesh, x.face) + area_vector(mesh, y.face);
    for (int axis = 0; axis < 3; ++axis) {
      if (a[axis] != b[axis]) continue;
      const double p = mesh.vertices[x.opposite][axis], q = mesh.vertices[y.opposite][axis];
      const int side = strict_side(std::min(p, q), std::max(p, q), a[axis]);
      if (side != 0 && encloses_outside(area_sum, axis, side)) out.push_back({a, b, axis, side});
    }
  }
}

}  // namespace

ConcaveContacts::ConcaveContacts(const Mesh& mesh) {
  std::vector<ConcaveContact> all;
  add_vertex_contacts(mesh, all);
  add_edge_contacts(mesh, all);
  for (const ConcaveContact& c : all) by_axis_[c.axis].push_back(c);
  for (auto& list : by_axis_) {
    std::sort(list.begin(), list.end(), [](const ConcaveContact& x, const ConcaveContact& y) {
      return x.a[x.axis] < y.a[y.axis];
    });
  }
}

std::size_t ConcaveContacts::size() const {
  return by_axis_[0].size() + by_axis_[1].size() + by_axis_[2].size();
}

bool ConcaveContacts::touches(const Box& box, int axis, int box_side, int opening) const {
  const double level = box_side > 0 ? box.hi[axis] : box.lo[axis];
  const std::vector<ConcaveContact>& list = by_axis_[axis];
  const auto first =
      std::lower_bound(list.begin(), list.end(), level,
                       [](const ConcaveContact& c, double value) { return c.a[c.axis] < value; });
  for (auto it = first; it != list.end() && it->a[axis] == level; ++it) {
    if (it->side != opening) continue;
    Box segment;
    segment.extend(it->a);
    segment.extend(it->b);
    if (segment.intersects(box)) return true;
  }
  return false;
}

bool ConcaveContacts::pinches(const Box& box, int axis, int box_side) const {
  // The box lies on the -box_side side of its face.
  return touches(box, axis, box_side, -box_side);
}

bool ConcaveContacts::pinches_beyond(const Box& box, int axis, int box_side) const {
  return touches(box, axis, box_side, box_side);
}

Box clear_pinches(const Box& box, Direction d, const ConcaveContacts& contacts,
                  const ObstacleSet& obstacles, const SizeLimits& limits, double clearance) {
  Box result = box;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      if (!contacts.pinches(result, axis, side)) continue;
      double& face = side > 0 ? result.hi[axis] : result.lo[axis];
      const double start = face;
      face = start + side * clearance;
      if (!limits.holds(result, d) || obstacles.meets_open_box(result)) face = start;
    }
  }
  return result;
}

Box clear_contacts(const Box& box, Direction d, const ConcaveContacts& contacts,
                   const ObstacleSet& obstacles, const SizeLimits& limits, double clearance) {
  Box result = clear_pinches(box, d, contacts, obstacles, limits, clearance);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      if (!contacts.pinches_beyond(result, axis, side)) continue;
      double& face = side > 0 ? result.hi[axis] : result.lo[axis];
      const double start = face;
      face = start - side * clearance;
      if (!(result.extent().array() > 0.0).all()) face = start;
    }
  }
  return result;
}

}  // namespace hfb
