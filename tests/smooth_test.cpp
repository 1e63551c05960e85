#include <gtest/gtest.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/shapes/shapes.hpp"
#include "hfb/smooth/blunt.hpp"
#include "hfb/smooth/laplacian.hpp"
#include "hfb/smooth/taubin.hpp"

namespace hfb {
namespace {

double laplacian_norm(const Mesh& mesh) {
  double sum = 0.0;
  for (const Vec3& d : differential_coordinates(mesh, vertex_neighbours(mesh))) sum += d.norm();
  return sum;
}

TEST(Laplacian, RowsSumToZeroAndMatchTheDifferentialCoordinates) {
  const Mesh mesh = shapes::noisy_sphere({1.0, 2, 0.2, 3});
  const auto neighbours = vertex_neighbours(mesh);
  const Eigen::SparseMatrix<double> laplacian = uniform_laplacian(neighbours);
  Eigen::MatrixXd positions(mesh.vertices.size(), 3);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) positions.row(v) = mesh.vertices[v];
  const Eigen::MatrixXd product = laplacian * positions;
  const auto delta = differential_coordinates(mesh, neighbours);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    EXPECT_NEAR((product.row(v).transpose() - delta[v]).norm(), 0.0, 1e-12);
    EXPECT_TRUE(neighbours[v].size() == 5 || neighbours[v].size() == 6);  // an icosphere
  }
  EXPECT_NEAR((laplacian * Eigen::VectorXd::Ones(mesh.vertices.size())).norm(), 0.0, 1e-12);
}

TEST(Noise, IsDeterministicBoundedAndKeepsTheSolidValid) {
  const Mesh smooth = shapes::sphere({1.0, 3});
  const Mesh noisy = shapes::add_noise(smooth, {0.3, 7});
  EXPECT_TRUE(same_connectivity(smooth, noisy));
  EXPECT_EQ(noisy.vertices, shapes::add_noise(smooth, {0.3, 7}).vertices);
  EXPECT_NE(noisy.vertices, shapes::add_noise(smooth, {0.3, 8}).vertices);
  const double bound = 0.3 * mean_edge_length(smooth) + 1e-12;
  double largest = 0.0;
  for (std::size_t v = 0; v < smooth.vertices.size(); ++v)
    largest = std::max(largest, (noisy.vertices[v] - smooth.vertices[v]).norm());
  EXPECT_LE(largest, bound);
  EXPECT_GT(largest, 0.5 * bound);
  EXPECT_TRUE(check_solid(noisy).usable());
  EXPECT_THROW(shapes::add_noise(smooth, {0.31, 1}), UsageError);
}

TEST(Taubin, RemovesNoiseWithoutShrinking) {
  const Mesh clean = shapes::sphere({1.0, 3});
  const Mesh noisy = shapes::add_noise(clean, {0.3, 1});
  const Mesh smoothed = taubin_smooth(noisy, {20, 0.5, -0.53});
  EXPECT_TRUE(same_connectivity(noisy, smoothed));
  EXPECT_TRUE(check_solid(smoothed).usable());
  // Roughness: the sum of |delta| drops to near the clean sphere's.
  EXPECT_LT(laplacian_norm(smoothed), 0.5 * laplacian_norm(noisy));
  EXPECT_LT(laplacian_norm(smoothed), 1.5 * laplacian_norm(clean));
  // Taubin's mu step keeps the size: the volume stays within 2 % (plain Laplacian smoothing,
  // mu = 0 in effect, would shrink it by more).
  EXPECT_NEAR(signed_volume(smoothed) / signed_volume(clean), 1.0, 0.02);
}

TEST(Taubin, NoIterationsIsTheIdentityAndBadFactorsAreRefused) {
  const Mesh noisy = shapes::noisy_sphere();
  EXPECT_EQ(taubin_smooth(noisy, {0, 0.5, -0.53}).vertices, noisy.vertices);
  EXPECT_THROW(taubin_smooth(noisy, {1, 0.0, -0.53}), UsageError);
  EXPECT_THROW(taubin_smooth(noisy, {1, 0.5, -0.4}), UsageError);
  EXPECT_THROW(taubin_smooth(noisy, {-1, 0.5, -0.53}), UsageError);
}

// A point inside one face only (its centroid, off every other face's bounding box on a
// sphere) selects that face's three vertices; each ring adds the edge neighbours.
TEST(Blunt, VerticesNearAPointAreItsFacesVerticesAndTheirRings) {
  const Mesh mesh = shapes::sphere({1.0, 2});
  const Triangle& t = mesh.faces[0];
  const Vec3 centroid = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
  const std::vector<char> own = vertices_near(mesh, {centroid}, 0.0, 0);
  ASSERT_EQ(own.size(), mesh.vertices.size());
  for (int v : t) EXPECT_EQ(own[v], 1);
  const auto count = [](const std::vector<char>& marks) {
    return std::count(marks.begin(), marks.end(), 1);
  };
  EXPECT_GE(count(own), 3);
  const std::vector<char> ring = vertices_near(mesh, {centroid}, 0.0, 1);
  EXPECT_GT(count(ring), count(own));
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  for (std::size_t v = 0; v < own.size(); ++v) {
    if (own[v] == 0) continue;
    for (int w : neighbours[v]) EXPECT_EQ(ring[w], 1);
  }
  EXPECT_EQ(count(vertices_near(mesh, {Vec3(5.0, 5.0, 5.0)}, 0.0, 3)), 0);
}

// Only the marked vertices move, each towards its neighbours' mean; the faces stay.
TEST(Blunt, MovesOnlyTheMarkedVerticesTowardsTheirNeighbours) {
  const Mesh mesh = shapes::noisy_sphere({1.0, 3, 0.2, 1});
  std::vector<char> moving(mesh.vertices.size(), 0);
  for (std::size_t v = 0; v < moving.size(); v += 7) moving[v] = 1;
  const Mesh blunted = blunt(mesh, moving, 1);
  ASSERT_EQ(blunted.faces, mesh.faces);
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  int moved = 0;
  for (std::size_t v = 0; v < moving.size(); ++v) {
    if (moving[v] == 0) {
      EXPECT_EQ(blunted.vertices[v], mesh.vertices[v]);
      continue;
    }
    Vec3 mean = Vec3::Zero();
    for (int w : neighbours[v]) mean += mesh.vertices[w];
    mean /= static_cast<double>(neighbours[v].size());
    EXPECT_NEAR((blunted.vertices[v] - mean).norm(), 0.5 * (mesh.vertices[v] - mean).norm(), 1e-12);
    moved += blunted.vertices[v] != mesh.vertices[v] ? 1 : 0;
  }
  EXPECT_GT(moved, 0);
  EXPECT_TRUE(check_solid(blunted).usable());
}

// The steps double every round; every third round adds a ring.
TEST(Blunt, RoundsSmoothLongerAndEveryThirdOneWider) {
  BluntOptions options;
  options.rings = 1;
  options.steps = 3;
  EXPECT_EQ(blunt_steps(options, 0), 3);
  EXPECT_EQ(blunt_steps(options, 1), 6);
  EXPECT_EQ(blunt_steps(options, 4), 48);
  EXPECT_EQ(blunt_rings(options, 0), 1);
  EXPECT_EQ(blunt_rings(options, 2), 1);
  EXPECT_EQ(blunt_rings(options, 3), 2);
  EXPECT_EQ(blunt_rings(options, 6), 3);
}

TEST(Blunt, OptionsOutOfRangeAreRefused) {
  EXPECT_NO_THROW(check_options(BluntOptions{}));
  BluntOptions rounds;
  rounds.rounds = -1;
  EXPECT_THROW(check_options(rounds), UsageError);
  BluntOptions rings;
  rings.rings = 11;
  EXPECT_THROW(check_options(rings), UsageError);
  BluntOptions steps;
  steps.steps = 101;
  EXPECT_THROW(check_options(steps), UsageError);
}

}  // namespace
}  // namespace hfb
