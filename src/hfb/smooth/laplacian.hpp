// The uniform ("umbrella") Laplacian of a triangle mesh, shared by the Taubin filter and the
// detail restoration (paper 4.5, after Sorkine 2006): (L v)_i = v_i - mean of its neighbours.
#pragma once

#include <vector>

#include <Eigen/SparseCore>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// For each vertex, its edge neighbours in increasing index order (empty for unused ones).
std::vector<std::vector<int>> vertex_neighbours(const Mesh& mesh);

/// One Jacobi step v += factor (mean of its neighbours - v) for each vertex `moving` marks (every
/// vertex when it is empty), from the previous positions only, so that the result does not
/// depend on the vertex order. Vertices without neighbours stay.
void umbrella_step(const std::vector<std::vector<int>>& neighbours, double factor,
                   std::vector<Vec3>& vertices, const std::vector<char>& moving = {});

/// (L v)_i = v_i - mean_j v_j over the neighbours of i; zero rows for vertices without any.
Eigen::SparseMatrix<double> uniform_laplacian(const std::vector<std::vector<int>>& neighbours);

/// The differential coordinates delta_i = (L v)_i of the mesh's vertices.
std::vector<Vec3> differential_coordinates(const Mesh& mesh,
                                           const std::vector<std::vector<int>>& neighbours);

/// True when `other` has as many vertices and the same oriented faces as `mesh` (in any
/// order, each starting at any of its corners): the same connectivity, whatever the
/// positions.
bool same_connectivity(const Mesh& mesh, const Mesh& other);

}  // namespace hfb
