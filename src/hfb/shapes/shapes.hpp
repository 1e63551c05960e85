// Procedural closed test meshes for tests, benchmarks and the demo. Every shape is a closed,
// outward oriented 2-manifold without self-intersections or degenerate faces, with a
// resolution parameter for small (tests) or large (benchmarks) meshes, and the same output on
// every run. All lengths are in model units. Invalid options throw UsageError naming the
// option. docs/shapes.md describes each shape and what it is good for testing.
#pragma once

#include <cstdint>

#include "hfb/mesh/mesh.hpp"

namespace hfb::shapes {

/// An axis-aligned box with its minimum corner at the origin, each face a grid of quads.
struct BoxOptions {
  double size_x = 2.0;  ///< extent along x, model units, (0, 1e6]
  double size_y = 2.0;  ///< extent along y, model units, (0, 1e6]
  double size_z = 2.0;  ///< extent along z, model units, (0, 1e6]
  int resolution = 8;   ///< grid cells along the longest side, [1, 1000]
};
Mesh box(const BoxOptions& options = {});

/// An L profile in the xz plane (a foot along x, an upright along z, meeting at the origin)
/// extruded along y.
struct LShapeOptions {
  double width = 2.0;      ///< foot length along x, model units, (0, 1e6]
  double height = 2.0;     ///< upright height along z, model units, (0, 1e6]
  double depth = 1.0;      ///< extrusion along y, model units, (0, 1e6]
  double thickness = 0.5;  ///< thickness of foot and upright, model units, (0, min(width, height))
  int resolution = 16;     ///< grid cells along the longest side, [1, 1000]
};
Mesh l_shape(const LShapeOptions& options = {});

/// A staircase profile in the xz plane extruded along y: step i (from 0) spans
/// x in [i, i + 1] * tread and rises to (i + 1) * rise.
struct StairsOptions {
  int steps = 4;        ///< number of steps, [1, 1000]
  double tread = 0.5;   ///< step length along x, model units, (0, 1e6]
  double rise = 0.5;    ///< step height along z, model units, (0, 1e6]
  double depth = 1.0;   ///< extrusion along y, model units, (0, 1e6]
  int resolution = 16;  ///< grid cells along the longest side, [1, 1000]
};
Mesh stairs(const StairsOptions& options = {});

/// A square stem under a wider square cap, both centred on the z axis, stem base at z = 0.
/// The cap's underside overhangs the stem on all four sides, and its top is domed by
/// dome_height * (1 - (2x / cap_width)^2) * (1 - (2y / cap_width)^2), which vanishes at the
/// cap's edges: with a dome no direction mills the whole shape; with dome_height = 0 the
/// shape is a single height field along -z.
struct MushroomOptions {
  double stem_width = 0.6;   ///< stem side length, model units, (0, cap_width)
  double stem_height = 1.0;  ///< model units, (0, 1e6]
  double cap_width = 1.6;    ///< cap side length, model units, (stem_width, 1e6]
  double cap_height = 0.5;   ///< cap thickness at its edges, model units, (0, 1e6]
  double dome_height = 0.3;  ///< rise of the cap's top at its centre, model units, [0, 1e6]
  int resolution = 16;       ///< grid cells along the longest side, [1, 1000]
};
Mesh mushroom(const MushroomOptions& options = {});

/// A slab with a row of square through-holes along x (genus = holes), minimum corner at the
/// origin; the holes are evenly spaced along x and centred along y.
struct HoledSlabOptions {
  double width = 4.0;      ///< extent along x, model units, (holes * hole_size, 1e6]
  double depth = 1.5;      ///< extent along y, model units, (hole_size, 1e6]
  double thickness = 0.5;  ///< extent along z, model units, (0, 1e6]
  int holes = 3;           ///< number of through-holes (the genus), [1, 100]
  double hole_size = 0.5;  ///< side length of each square hole, model units, (0, 1e6]
  int resolution = 32;     ///< grid cells along the longest side, [1, 1000]
};
Mesh holed_slab(const HoledSlabOptions& options = {});

/// A cube with a cubic cavity in its middle (walls of equal thickness), minimum corner at the
/// origin: two components, the cavity's wall facing into the cavity.
struct HollowBoxOptions {
  double size = 2.0;   ///< side length, model units, (0, 1e6]
  double wall = 0.5;   ///< wall thickness, model units, (0, size / 2)
  int resolution = 8;  ///< grid cells along a side, [1, 1000]
};
Mesh hollow_box(const HollowBoxOptions& options = {});

/// A cube centred at the origin with square-pyramid spikes on its six faces (after the
/// paper's cube-spike model, Figure 6): each face is split into spikes x spikes tiles, and
/// each tile carries one pyramid on a centred square base.
struct SpikyCubeOptions {
  double size = 2.0;          ///< cube side length, model units, (0, 1e6]
  int spikes = 1;             ///< spikes along each side of a face (spikes^2 per face), [1, 50]
  double spike_height = 1.0;  ///< pyramid height above the face, model units, (0, 1e6]
  double spike_base = 0.6;    ///< pyramid base side as a fraction of its tile side, (0, 1)
  int resolution = 15;        ///< grid cells along a cube side, [spikes, 1000]
};
Mesh spiky_cube(const SpikyCubeOptions& options = {});

/// A sphere centred at the origin: an icosahedron whose faces are split `subdivisions`
/// times into four, projected onto the sphere (20 * 4^subdivisions faces).
struct SphereOptions {
  double radius = 1.0;   ///< model units, (0, 1e6]
  int subdivisions = 3;  ///< [0, 9]
};
Mesh sphere(const SphereOptions& options = {});

/// A sphere around a concentric spherical cavity, both icospheres like `sphere` (two
/// components, 40 * 4^subdivisions faces; the cavity's wall faces into the cavity). Each has a
/// vertex on every axis, where the planes through the cavity's extremes touch it.
struct HollowSphereOptions {
  double radius = 1.0;  ///< model units, (0, 1e6]
  /// model units, (0, r): r is the outer faces' least distance to the centre (0.795 radius at
  /// subdivisions 0, 0.98 at 2)
  double cavity_radius = 0.6;
  int subdivisions = 2;  ///< of both icospheres, [0, 9]
};
Mesh hollow_sphere(const HollowSphereOptions& options = {});

/// A torus (genus 1) around the z axis, centred at the origin.
struct TorusOptions {
  double major_radius = 1.0;   ///< centre of the tube to the z axis, model units, (0, 1e6]
  double minor_radius = 0.35;  ///< tube radius, model units, (0, major_radius)
  int major_segments = 48;     ///< segments around the z axis, [3, 4000]
  int minor_segments = 16;     ///< segments around the tube, [3, 4000]
};
Mesh torus(const TorusOptions& options = {});

/// An organic genus-0 blob: a metaball body with a head, a thin ear and a thin arm, meshed by
/// CGAL's surface mesher, spanning about [-1, 1.4] x [-0.7, 1.46] x [-0.7, 1.37].
struct BlobOptions {
  double thickness = 0.16;  ///< ear thickness and arm diameter, model units, [0.08, 0.4]
  int resolution = 24;      ///< facets have circumradii of at most 2 / resolution model units
                            ///< (finer on the thin parts), [4, 400]
  std::uint64_t seed = 1;   ///< chooses the initial surface samples; any value gives a valid
                            ///< mesh, the same value the same mesh, [0, 2^64)
};
Mesh blob(const BlobOptions& options = {});

/// High-frequency detail for the smoothing tests (paper 4.5): every vertex moved along its
/// (area-weighted) normal by amplitude * mean edge length * u, u uniform in [-1, 1] from a
/// fixed random sequence in vertex order.
struct NoiseOptions {
  double amplitude = 0.2;  ///< fraction of the mean edge length, [0, 0.3] (more may fold faces)
  std::uint64_t seed = 1;  ///< of the displacements; same seed, same mesh, [0, 2^64)
};
Mesh add_noise(const Mesh& mesh, const NoiseOptions& options = {});

/// The icosphere with noise: a smooth shape that needs few blocks, made detailed.
struct NoisySphereOptions {
  double radius = 1.0;     ///< model units, (0, 1e6]
  int subdivisions = 3;    ///< [0, 9]
  double amplitude = 0.2;  ///< NoiseOptions::amplitude, [0, 0.3]
  std::uint64_t seed = 1;  ///< NoiseOptions::seed, [0, 2^64)
};
Mesh noisy_sphere(const NoisySphereOptions& options = {});

}  // namespace hfb::shapes
