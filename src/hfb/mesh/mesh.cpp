#include "hfb/mesh/mesh.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace hfb {

Box bounding_box(const Mesh& mesh) {
  Box box;
  for (const Triangle& t : mesh.faces) {
    for (int v : t) box.extend(mesh.vertices[v]);
  }
  return box;
}

double bounding_box_diagonal(const Mesh& mesh) {
  return bounding_box(mesh).diagonal();
}

Vec3 area_vector(const Mesh& mesh, int f) {
  const Triangle& t = mesh.faces[f];
  const Vec3& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
}

double face_area(const Mesh& mesh, int f) {
  return 0.5 * area_vector(mesh, f).norm();
}

Vec3 face_normal(const Mesh& mesh, int f) {
  const Vec3 n = area_vector(mesh, f);
  const double length = n.norm();
  return length > 0.0 ? Vec3(n / length) : Vec3::Zero();
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) area += face_area(mesh, f);
  return area;
}

double signed_volume(const Mesh& mesh) {
  // Sum of tetrahedra against a point near the mesh, for accuracy far from the origin.
  const Vec3 origin = bounding_box(mesh).center();
  double volume = 0.0;
  for (const Triangle& t : mesh.faces) {
    const Vec3 a = mesh.vertices[t[0]] - origin;
    const Vec3 b = mesh.vertices[t[1]] - origin;
    const Vec3 c = mesh.vertices[t[2]] - origin;
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

double mean_edge_length(const Mesh& mesh) {
  if (mesh.faces.empty()) return 0.0;
  double total = 0.0;
  for (const Triangle& t : mesh.faces) {
    for (int i = 0; i < 3; ++i)
      total += (mesh.vertices[t[i]] - mesh.vertices[t[(i + 1) % 3]]).norm();
  }
  return total / (3.0 * static_cast<double>(mesh.faces.size()));
}

Box face_box(const Mesh& mesh, int f) {
  Box box;
  for (int v : mesh.faces[f]) box.extend(mesh.vertices[v]);
  return box;
}

Mesh in_canonical_order(const Mesh& mesh) {
  std::vector<int> by_position(mesh.vertices.size());
  std::iota(by_position.begin(), by_position.end(), 0);
  std::stable_sort(by_position.begin(), by_position.end(), [&](int a, int b) {
    const Vec3& p = mesh.vertices[a];
    const Vec3& q = mesh.vertices[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  Mesh sorted;
  std::vector<int> new_index(mesh.vertices.size());
  for (int v : by_position) {
    new_index[v] = static_cast<int>(sorted.vertices.size());
    sorted.vertices.push_back(mesh.vertices[v]);
  }
  for (const Triangle& t : mesh.faces) {
    Triangle f = {new_index[t[0]], new_index[t[1]], new_index[t[2]]};
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    sorted.faces.push_back(f);
  }
  std::sort(sorted.faces.begin(), sorted.faces.end());
  return sorted;
}

}  // namespace hfb
