#include "hfb/smooth/laplacian.hpp"

#include <algorithm>

namespace hfb {

std::vector<std::vector<int>> vertex_neighbours(const Mesh& mesh) {
  std::vector<std::vector<int>> neighbours(mesh.vertices.size());
  for (const Triangle& t : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[k]].push_back(t[(k + 2) % 3]);
    }
  }
  for (std::vector<int>& n : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return neighbours;
}

void umbrella_step(const std::vector<std::vector<int>>& neighbours, double factor,
                   std::vector<Vec3>& vertices, const std::vector<char>& moving) {
  const std::vector<Vec3> previous = vertices;
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    if (neighbours[i].empty() || (!moving.empty() && moving[i] == 0)) continue;
    Vec3 mean = Vec3::Zero();
    for (int j : neighbours[i]) mean += previous[j];
    mean /= static_cast<double>(neighbours[i].size());
    vertices[i] = previous[i] + factor * (mean - previous[i]);
  }
}

Eigen::SparseMatrix<double> uniform_laplacian(const std::vector<std::vector<int>>& neighbours) {
  const int n = static_cast<int>(neighbours.size());
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    if (neighbours[i].empty()) continue;
    entries.emplace_back(i, i, 1.0);
    const double weight = -1.0 / static_cast<double>(neighbours[i].size());
    for (int j : neighbours[i]) entries.emplace_back(i, j, weight);
  }
  Eigen::SparseMatrix<double> laplacian(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  return laplacian;
}

std::vector<Vec3> differential_coordinates(const Mesh& mesh,
                                           const std::vector<std::vector<int>>& neighbours) {
  std::vector<Vec3> delta(mesh.vertices.size(), Vec3::Zero());
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    if (neighbours[i].empty()) continue;
    Vec3 mean = Vec3::Zero();
    for (int j : neighbours[i]) mean += mesh.vertices[j];
    delta[i] = mesh.vertices[i] - mean / static_cast<double>(neighbours[i].size());
  }
  return delta;
}

namespace {

// The faces, each rotated to start at its smallest index (same orientation), sorted.
std::vector<Triangle> canonical_faces(const Mesh& mesh) {
  std::vector<Triangle> faces = mesh.faces;
  for (Triangle& t : faces) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace

bool same_connectivity(const Mesh& mesh, const Mesh& other) {
  return mesh.vertices.size() == other.vertices.size() && mesh.faces.size() == other.faces.size() &&
         (mesh.faces == other.faces || canonical_faces(mesh) == canonical_faces(other));
}

}  // namespace hfb
