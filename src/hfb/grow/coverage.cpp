#include "hfb/grow/coverage.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "hfb/mesh/facing.hpp"

namespace hfb {
namespace {

bool inside_open(const Box& inner, const Box& outer) {
  return (inner.lo.array() > outer.lo.array()).all() && (inner.hi.array() < outer.hi.array()).all();
}

// Puts distinct face indices in increasing order. Boxes hold up to every face and growth asks
// for thousands of boxes, so when the faces are dense in their range they are read back from
// a per-thread bit set (one word per 64 faces of the range) instead of sorted.
void sort_faces(std::vector<int>& faces) {
  if (faces.size() < 64) {
    std::sort(faces.begin(), faces.end());
    return;
  }
  const auto [lo, hi] = std::minmax_element(faces.begin(), faces.end());
  const int first_word = *lo / 64, last_word = *hi / 64;
  if (static_cast<std::size_t>(last_word - first_word) > 4 * faces.size()) {
    std::sort(faces.begin(), faces.end());
    return;
  }
  thread_local std::vector<std::uint64_t> bits;  // all zero between calls
  if (bits.size() <= static_cast<std::size_t>(last_word)) bits.resize(last_word + 1, 0);
  for (int f : faces) bits[f / 64] |= std::uint64_t{1} << (f % 64);
  faces.clear();
  for (int w = first_word; w <= last_word; ++w) {
    for (std::uint64_t word = bits[w]; word != 0; word &= word - 1) {
      faces.push_back(w * 64 + std::countr_zero(word));
    }
    bits[w] = 0;
  }
}

// covers(), with the face's bounding box given: a face lies in the plane p[axis] = c exactly
// when its bounding box is flat at c.
bool covers_face(const Mesh& mesh, int face, const Box& face_bounds, const Box& box) {
  if (!box.contains(face_bounds)) return false;
  const auto flat_at = [&](int axis, double c) {
    return face_bounds.lo[axis] == c && face_bounds.hi[axis] == c;
  };
  for (int axis = 0; axis < 3; ++axis) {
    if (flat_at(axis, box.lo[axis]) && facing_sign(mesh, face, make_direction(axis, -1)) <= 0) {
      return false;
    }
    if (flat_at(axis, box.hi[axis]) && facing_sign(mesh, face, make_direction(axis, +1)) <= 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool covers(const Mesh& mesh, int face, const Box& box) {
  return covers_face(mesh, face, face_box(mesh, face), box);
}

CoverageIndex::CoverageIndex(const Mesh& mesh) : mesh_(&mesh) {
  face_boxes_.reserve(mesh.faces.size());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    face_boxes_.push_back(face_box(mesh, f));
  tree_ = BoxTree(face_boxes_);
}

std::vector<int> CoverageIndex::covered_faces(const Box& box) const {
  // A node inside the open box holds only faces the box covers: none can lie in a box plane.
  const auto test = [&](const Box& node) {
    if (!node.intersects(box)) return BoxTree::NodeTest::skip;
    return inside_open(node, box) ? BoxTree::NodeTest::take : BoxTree::NodeTest::open;
  };
  std::vector<int> faces;
  tree_.traverse(
      test,
      [&](std::int32_t f) {
        if (covers_face(*mesh_, f, face_boxes_[f], box)) faces.push_back(f);
        return true;
      },
      [&](std::int32_t f) { faces.push_back(f); });
  sort_faces(faces);
  return faces;
}

std::vector<int> CoverageIndex::faces_meeting(const Box& box) const {
  std::vector<int> faces;
  tree_.traverse([&](const Box& b) { return b.intersects(box); },
                 [&](std::int32_t f) {
                   if (face_boxes_[f].intersects(box)) faces.push_back(f);
                   return true;
                 });
  sort_faces(faces);
  return faces;
}

}  // namespace hfb
