#include "hfb/grow/coverage.hpp"

#include <algorithm>

#include "hfb/mesh/facing.hpp"

namespace hfb {
namespace {

bool lies_in_plane(const Mesh& mesh, int face, int axis, double value) {
  const Triangle& t = mesh.faces[face];
  return std::all_of(t.begin(), t.end(), [&](int v) { return mesh.vertices[v][axis] == value; });
}

bool contained(const Box& inner, const Box& outer) {
  return (inner.lo.array() >= outer.lo.array()).all() &&
         (inner.hi.array() <= outer.hi.array()).all();
}

}  // namespace

bool covers(const Mesh& mesh, int face, const Box& box) {
  if (!contained(face_box(mesh, face), box)) return false;
  for (int axis = 0; axis < 3; ++axis) {
    if (lies_in_plane(mesh, face, axis, box.lo[axis]) &&
        facing_sign(mesh, face, make_direction(axis, -1)) <= 0) {
      return false;
    }
    if (lies_in_plane(mesh, face, axis, box.hi[axis]) &&
        facing_sign(mesh, face, make_direction(axis, +1)) <= 0) {
      return false;
    }
  }
  return true;
}

CoverageIndex::CoverageIndex(const Mesh& mesh) : mesh_(&mesh) {
  face_boxes_.reserve(mesh.faces.size());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    face_boxes_.push_back(face_box(mesh, f));
  tree_ = BoxTree(face_boxes_);
}

std::vector<int> CoverageIndex::covered_faces(const Box& box) const {
  std::vector<int> faces;
  tree_.traverse([&](const Box& b) { return b.intersects(box); },
                 [&](std::int32_t f) {
                   if (covers(*mesh_, f, box)) faces.push_back(f);
                   return true;
                 });
  std::sort(faces.begin(), faces.end());
  return faces;
}

std::vector<int> CoverageIndex::faces_meeting(const Box& box) const {
  std::vector<int> faces;
  tree_.traverse([&](const Box& b) { return b.intersects(box); },
                 [&](std::int32_t f) {
                   if (face_boxes_[f].intersects(box)) faces.push_back(f);
                   return true;
                 });
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace hfb
