#include "hfb/smooth/blunt.hpp"

#include <string>

#include "hfb/core/box_tree.hpp"
#include "hfb/core/error.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace hfb {
namespace {

void check_range(const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw UsageError("blunt: " + std::string(name) + " = " + std::to_string(value) +
                     " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

void check_options(const BluntOptions& options) {
  check_range("rounds", options.rounds, 0, 10);
  check_range("rings", options.rings, 0, 10);
  check_range("steps", options.steps, 1, 100);
  check_range("refine_levels", options.refine_levels, 0, 3);
  check_range("refined_rounds", options.refined_rounds, 1, 10);
  check_range("remesh_iterations", options.remesh_iterations, 0, 20);
  if (!(options.refined_max_deviation > 0.0 && options.refined_max_deviation <= 1.0)) {
    throw UsageError("blunt: refined_max_deviation = " +
                     std::to_string(options.refined_max_deviation) + " is outside (0, 1]");
  }
  if (options.smooth_iterations.size() > 5) {
    throw UsageError("blunt: smooth_iterations lists " +
                     std::to_string(options.smooth_iterations.size()) + " counts; give at most 5");
  }
  for (const int iterations : options.smooth_iterations)
    check_range("smooth_iterations", iterations, 1, 1000);
}

int blunt_rings(const BluntOptions& options, int round) {
  return options.rings + round / 3;
}

int blunt_steps(const BluntOptions& options, int round) {
  return options.steps << round;
}

std::vector<char> vertices_near(const Mesh& mesh, const std::vector<Vec3>& points, double margin,
                                int rings) {
  std::vector<Box> face_boxes;
  face_boxes.reserve(mesh.faces.size());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Box b = face_box(mesh, f);
    face_boxes.push_back({b.lo.array() - margin, b.hi.array() + margin});
  }
  const BoxTree tree(face_boxes);
  std::vector<char> near(mesh.vertices.size(), 0);
  for (const Vec3& p : points) {
    tree.traverse([&](const Box& node) { return node.contains(p); },
                  [&](std::int32_t f) {
                    if (face_boxes[f].contains(p)) {
                      for (int v : mesh.faces[f]) near[v] = 1;
                    }
                    return true;
                  });
  }
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<char> wider = near;
    for (std::size_t v = 0; v < near.size(); ++v) {
      if (near[v] == 0) continue;
      for (int w : neighbours[v]) wider[w] = 1;
    }
    near = std::move(wider);
  }
  return near;
}

Mesh blunt(const Mesh& mesh, const std::vector<char>& moving, int steps) {
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  Mesh blunted = mesh;
  for (int step = 0; step < steps; ++step) umbrella_step(neighbours, 0.5, blunted.vertices, moving);
  return blunted;
}

}  // namespace hfb
