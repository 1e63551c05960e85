#include "hfb/resolve/material.hpp"

#include <array>

#include <CGAL/Side_of_triangle_mesh.h>

#include "hfb/core/box_tree.hpp"
#include "hfb/grow/obstacles.hpp"
#include "hfb/mesh/cgal_mesh.hpp"

namespace hfb {

struct MaterialProbe::Impl {
  const Mesh* solid;
  std::vector<Box> face_boxes;
  BoxTree tree;
  cgal::InexactMesh surface;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick>> side;
};

MaterialProbe::MaterialProbe(const Mesh& solid) : impl_(std::make_unique<Impl>()) {
  impl_->solid = &solid;
  for (int f = 0; f < static_cast<int>(solid.faces.size()); ++f) {
    impl_->face_boxes.push_back(face_box(solid, f));
  }
  impl_->tree = BoxTree(impl_->face_boxes);
  impl_->surface = cgal::to_surface_mesh<cgal::InexactMesh>(solid);
  impl_->side =
      std::make_unique<CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick>>(impl_->surface);
}

MaterialProbe::~MaterialProbe() = default;

bool MaterialProbe::strictly_inside(const Vec3& p) const {
  return (*impl_->side)(cgal::Epick::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
}

bool MaterialProbe::mid_plane_meets_interior(const Box& box) const {
  const Vec3 extent = box.extent();
  int thin = 0;
  for (int axis = 1; axis < 3; ++axis) {
    if (extent[axis] < extent[thin]) thin = axis;
  }
  return rectangle_meets_interior(thin, box.center()[thin], box);
}

bool MaterialProbe::rectangle_meets_interior(int axis, double value, const Box& rect) const {
  Box region = rect;
  region.lo[axis] = region.hi[axis] = value;
  const Mesh& solid = *impl_->solid;
  bool touched = false;
  impl_->tree.traverse(
      [&](const Box& b) { return b.intersects(region); },
      [&](std::int32_t f) {
        const Triangle& t = solid.faces[f];
        const Corners c = {solid.vertices[t[0]], solid.vertices[t[1]], solid.vertices[t[2]]};
        const bool in_plane = c[0][axis] == value && c[1][axis] == value && c[2][axis] == value;
        touched = !in_plane && triangle_meets_open_rectangle(c, axis, value, rect);
        return !touched;
      });
  if (touched) return true;
  // Nothing crosses the rectangle: it is wholly inside or wholly outside, apart from faces
  // lying in it. Probe points until one is off the surface.
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  static constexpr std::array<std::array<double, 2>, 5> fractions = {
      {{0.5, 0.5}, {0.25, 0.75}, {0.75, 0.25}, {0.3125, 0.1875}, {0.8125, 0.6875}}};
  for (const auto& [fu, fv] : fractions) {
    Vec3 p;
    p[axis] = value;
    p[u] = rect.lo[u] + fu * (rect.hi[u] - rect.lo[u]);
    p[v] = rect.lo[v] + fv * (rect.hi[v] - rect.lo[v]);
    const auto side = (*impl_->side)(cgal::Epick::Point_3(p.x(), p.y(), p.z()));
    if (side != CGAL::ON_BOUNDARY) return side == CGAL::ON_BOUNDED_SIDE;
  }
  return false;
}

}  // namespace hfb
