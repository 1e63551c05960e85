// Inside and depth (paper 4.2.1, Fig. 5 middle, Fig. 6): which grid points lie inside the
// solid, which nodes lie deeper than the maximal block height (forbidden in every direction
// field, and obstacles for the exact box test), and a material grid that estimates the
// volume of the solid inside any box in O(1).
#pragma once

#include <cstdint>
#include <vector>

#include "hfb/field/grid.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// The maximal height of a block: the distance from its top surface to its base (paper
/// Table 1 gives it as a fraction of the bounding-box diagonal).
struct MaxHeight {
  enum class Unit { diagonal_fraction, model_units };
  double value = 0.0;  ///< > 0, in `unit`
  Unit unit = Unit::diagonal_fraction;
  /// Model units; throws UsageError when value is not > 0.
  [[nodiscard]] double in_model_units(const Mesh& mesh) const;
};

/// Points of a lattice: the grid nodes (nodes() per axis) or the cell centres (cells() per
/// axis, at half-integer grid coordinates). Stored x fastest, then y, then z.
enum class Lattice { nodes, cell_centres };

/// Inside flags of the lattice points of a closed, outward-oriented mesh, by scanlines along
/// x: exact crossing tests of each line with the triangles, symbolically perturbed so that a
/// line through a vertex or along an edge counts every crossing once; a point is inside when
/// the signed crossings before it sum to more than 0. Points on the surface may go either way.
std::vector<char> inside_flags(const Mesh& mesh, const Grid& grid, Lattice lattice);

struct DeepNodes {
  std::vector<char> deep;  ///< per node (Grid::node_index): inside, farther than H from the surface
  int count = 0;           ///< deep nodes
  /// What the exact box test needs: the deep nodes with a 6-neighbour that is not deep. A box
  /// holding its seed triangle and a deep node in its open interior also holds one of these,
  /// as long as H >= sqrt(3) h (the node nearest the seed within the box is within sqrt(3) h
  /// of the surface, hence not deep, and the nodes inside a box are 6-connected). With a
  /// smaller H every deep node is listed.
  std::vector<Vec3> points;
  int distance_queries = 0;  ///< exact point-surface distances computed
};

/// The nodes deeper than `max_height` (model units, > 0). Distances come from an octree over
/// the nodes: a block of nodes whose centre lies at distance d from the surface, with radius
/// r, is settled at once when d - r > H (all inside nodes deep) or d + r <= H (none), since the
/// distance is 1-Lipschitz; only blocks near the threshold are split down to single nodes.
DeepNodes find_deep_nodes(const Mesh& mesh, const Grid& grid, double max_height);

/// Inside flags of the cell centres with a 3D prefix sum: the volume of the solid inside a box,
/// estimated as the volume of the cells whose centre is inside, clipped to the box. Accuracy:
/// one cell; the error is at most h^3 times the number of cells that meet both the box and the
/// surface (only cells the surface passes through can be misclassified in part).
class MaterialGrid {
 public:
  MaterialGrid(const Mesh& mesh, const Grid& grid);

  [[nodiscard]] const Grid& grid() const { return grid_; }
  /// Whether the centre of cell (i, j, k) is inside the solid.
  [[nodiscard]] bool cell_inside(int i, int j, int k) const;
  /// Estimated volume of the solid inside `box` (model units cubed); 0 for an empty box.
  [[nodiscard]] double volume(const Box& box) const;
  /// The cumulative estimate `volume` sums over a box's corners (corner_sum): the inside cell
  /// volume, in cells, below model point p along every axis.
  [[nodiscard]] double cells_below(const Vec3& p) const { return volume_below(grid_.to_grid(p)); }
  /// Model units cubed per cell.
  [[nodiscard]] double cell_volume() const;

 private:
  /// Number of inside cells with indices < (i, j, k), each index in [0, cells].
  [[nodiscard]] double count_below(int i, int j, int k) const;
  /// The same, continuous: the inside cell volume (in cells) below grid point g.
  [[nodiscard]] double volume_below(const Vec3& g) const;

  Grid grid_;
  std::vector<std::uint32_t> prefix_;  ///< (cells + 1)^3
};

}  // namespace hfb
