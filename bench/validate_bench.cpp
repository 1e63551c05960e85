// Time of validate_decomposition and of its checks on a realistic case: a shared model cut
// into blocks by planes. Its bounding box is split into n x n columns; each column into the
// block S n C (C: the column's upper half on one side of its middle) and the L-shaped block
// S n (column \ C), so that the two blocks of a column touch along C's faces with
// overlapping bounding boxes, as blocks made by boxes and subtraction do. n = 2 gives 8
// blocks, n = 3 gives 18. The blocks are not height fields (only the time matters here).
// "Rotated" stores the solid and the blocks in a frame rotated away from the milling frame
// and validates them with the rotation, as decompose writes them after orienting.
//
// Usage: validate_bench [--benchmark_...]; the model is $HFB_BENCH_MODEL, default moai.obj
// in $HFB_MODELS_DIR or ../shared/models next to the repository.
// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/boost/graph/generators.h>
#pragma GCC diagnostic pop
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/validate/validate.hpp"

#include "bench_support.hpp"

namespace fs = std::filesystem;

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using hfb::cgal::Epeck;
using hfb::cgal::ExactMesh;

struct Case {
  hfb::Mesh solid;
  std::vector<hfb::BlockInput> blocks;
};

fs::path model_path() {
  if (const char* model = std::getenv("HFB_BENCH_MODEL")) return model;
  return hfb::bench::models_dir(nullptr).value_or(fs::path()) / "moai.obj";
}

Epeck::Iso_cuboid_3 cuboid(const hfb::Vec3& lo, const hfb::Vec3& hi) {
  return {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()};
}

ExactMesh box_mesh(const Epeck::Iso_cuboid_3& box) {
  ExactMesh mesh;
  CGAL::make_hexahedron(box.vertex(0), box.vertex(1), box.vertex(2), box.vertex(3), box.vertex(4),
                        box.vertex(5), box.vertex(6), box.vertex(7), mesh);
  PMP::triangulate_faces(mesh);
  if (PMP::volume(mesh) < 0) PMP::reverse_face_orientations(mesh);
  return mesh;
}

ExactMesh clipped(ExactMesh mesh, const Epeck::Iso_cuboid_3& box) {
  PMP::clip(mesh, box, CGAL::parameters::clip_volume(true));
  return mesh;
}

Case cut_into_columns(const hfb::Mesh& model, int n) {
  const ExactMesh solid = hfb::cgal::to_surface_mesh<ExactMesh>(model);
  const hfb::Box b = hfb::bounding_box(model);
  // Cut planes at generic positions, away from the model's vertex coordinates.
  const auto cut = [&](int axis, int k) {
    if (k == 0) return b.lo[axis] - 0.01 * b.extent()[axis];
    if (k == n) return b.hi[axis] + 0.01 * b.extent()[axis];
    return b.lo[axis] + (k + 0.0137 * k) / n * b.extent()[axis];
  };
  const double middle_z = b.lo.z() + 0.5123 * b.extent().z();
  Case c{model, {}};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const hfb::Vec3 lo(cut(0, i), cut(1, j), cut(2, 0));
      const hfb::Vec3 hi(cut(0, i + 1), cut(1, j + 1), cut(2, n));
      const double inner_x = 0.5 * (lo.x() + hi.x()) + 0.0131 * b.extent().x();
      const Epeck::Iso_cuboid_3 corner =
          cuboid(hfb::Vec3(inner_x, lo.y(), middle_z), hfb::Vec3(hi.x(), hi.y(), hi.z()));
      const ExactMesh in_column = clipped(solid, cuboid(lo, hi));
      ExactMesh column_copy = in_column;
      ExactMesh corner_mesh = box_mesh(corner);
      ExactMesh rest;
      if (!PMP::corefine_and_compute_difference(column_copy, corner_mesh, rest)) {
        throw std::runtime_error("cannot subtract a box from a column");
      }
      const std::string name = "column-" + std::to_string(n * i + j);
      c.blocks.push_back({hfb::cgal::from_surface_mesh(clipped(in_column, corner)),
                          std::nullopt,
                          name + "-corner",
                          {}});
      c.blocks.push_back({hfb::cgal::from_surface_mesh(rest), std::nullopt, name + "-rest", {}});
    }
  }
  return c;
}

const Eigen::Matrix3d& to_milling() {
  static const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.61, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return r;
}

hfb::Mesh to_input_frame(hfb::Mesh mesh) {
  for (hfb::Vec3& p : mesh.vertices) p = to_milling().transpose() * p;
  return mesh;
}

/// The case for n x n columns, made once; printed with its validation report.
const Case& bench_case(int n, bool rotated) {
  static std::map<std::pair<int, bool>, Case> cases;
  const auto key = std::make_pair(n, rotated);
  if (!cases.count(key)) {
    Case c = cut_into_columns(hfb::load_solid(model_path()).mesh, n);
    if (rotated) {
      c.solid = to_input_frame(c.solid);
      for (hfb::BlockInput& block : c.blocks) block.mesh = to_input_frame(block.mesh);
    }
    const auto report = hfb::validate_decomposition(
        c.solid, c.blocks, {}, rotated ? to_milling() : Eigen::Matrix3d::Identity());
    std::cerr << model_path().string() << ": " << c.solid.faces.size() << " faces, "
              << report.block_count << " blocks" << (rotated ? ", rotated" : "") << "\n"
              << hfb::to_text(report);
    cases.emplace(key, std::move(c));
  }
  return cases.at(key);
}

std::vector<hfb::Mesh> block_meshes(int n) {
  std::vector<hfb::Mesh> meshes;
  for (const hfb::BlockInput& b : bench_case(n, false).blocks) {
    for (hfb::Mesh& m : hfb::split_components(b.mesh)) meshes.push_back(std::move(m));
  }
  return meshes;
}

void BM_Validate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Case& c = bench_case(n, false);
  for (auto _ : state) benchmark::DoNotOptimize(hfb::validate_decomposition(c.solid, c.blocks));
}
BENCHMARK(BM_Validate)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_ValidateRotated(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Case& c = bench_case(n, true);
  for (auto _ : state)
    benchmark::DoNotOptimize(hfb::validate_decomposition(c.solid, c.blocks, {}, to_milling()));
}
BENCHMARK(BM_ValidateRotated)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_Topology(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const hfb::Mesh& b : blocks) benchmark::DoNotOptimize(hfb::check_topology(b));
  }
}
BENCHMARK(BM_Topology)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_Overlaps(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes(static_cast<int>(state.range(0)));
  const double snap = 1e-9 * hfb::bounding_box_diagonal(bench_case(3, false).solid);
  for (auto _ : state) state.counters["pairs"] = hfb::check_overlaps(blocks, snap).pairs_tested;
}
BENCHMARK(BM_Overlaps)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_Coverage(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes(static_cast<int>(state.range(0)));
  const hfb::Mesh& solid = bench_case(3, false).solid;
  const double tolerance = 1e-6 * hfb::bounding_box_diagonal(solid);
  for (auto _ : state) benchmark::DoNotOptimize(hfb::check_coverage(solid, blocks, tolerance));
}
BENCHMARK(BM_Coverage)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_Containment(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes(static_cast<int>(state.range(0)));
  const hfb::Mesh& solid = bench_case(3, false).solid;
  const double tolerance = 1e-6 * hfb::bounding_box_diagonal(solid);
  for (auto _ : state) benchmark::DoNotOptimize(hfb::check_containment(solid, blocks, tolerance));
}
BENCHMARK(BM_Containment)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
