#include "hfb/field/direction_field.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <tbb/parallel_for.h>

#include "hfb/mesh/facing.hpp"

namespace hfb {
namespace {

// The Catmull-Rom kernel: f(x) = sum_i v_i phi(x - i) interpolates the nodes, and its
// derivative at node i is the central difference (v_{i+1} - v_{i-1}) / 2.
double phi(double s) {
  const double r = std::abs(s);
  if (r <= 1.0) return 1.0 + r * r * (-2.5 + 1.5 * r);
  if (r <= 2.0) return 2.0 + r * (-4.0 + r * (2.5 - 0.5 * r));
  return 0.0;
}

// Tail integral H(r) = integral of phi from r to 2, for r >= 0. H(0) = 1/2 (phi integrates
// to 1), H(1) = -1/24, H(2) = 0.
double tail(double r) {
  if (r <= 1.0) return 0.5 + r * (-1.0 + r * r * (5.0 / 6.0 - 0.375 * r));
  if (r <= 2.0) return 2.0 / 3.0 + r * (-2.0 + r * (2.0 + r * (-5.0 / 6.0 + 0.125 * r)));
  return 0.0;
}

// The 9 sums of one axis from its 10 prefix entries (rows of `width` values each): the range
// P(m_hi - 2) - P(m_lo - 2), then the single layers at lo and at hi.
void difference_rows(const std::int64_t* in, std::int64_t* out, int width) {
  const auto row = [width](auto* p, int q) { return p + q * width; };
  for (int k = 0; k < width; ++k) out[k] = row(in, 5)[k] - row(in, 0)[k];
  for (int q = 1; q < 5; ++q) {
    for (int k = 0; k < width; ++k) {
      row(out, q)[k] = row(in, q)[k] - row(in, q - 1)[k];
      row(out, 4 + q)[k] = row(in, 5 + q)[k] - row(in, 4 + q)[k];
    }
  }
}

}  // namespace

// One axis of a box [lo, hi]. Along it, the interpolant's integral weighs node i by
// K(hi - i) - K(lo - i), K the integral of phi up to its argument: 1 between lo + 2 and hi - 2,
// and at the four stencil nodes m - 1 .. m + 2 of an end a (m = floor a) 1 - G_q(lo) or G_q(hi),
// with the cumulative weights G_q(a) = K(a - (m - 2 + q)). On node sums the integral is
//   S(range) - sum_q G_q(lo) S(lo layer q) + sum_q G_q(hi) S(hi layer q),
// S(range) the sum over the nodes in (m_lo - 2, m_hi - 2], S(layer) a single node: nine integer
// sums per axis with weights `u`. The derivatives of G_q with respect to the end are the kernel
// values phi(a - i).
struct DirectionField::Axis {
  /// Prefix-table entries for P(m - 2 .. m + 2) at lo, then at hi (clamped).
  std::array<int, 10> index{};
  std::array<double, 9> u{};     ///< weights of: range, 4 lo layers, 4 hi layers
  std::array<double, 9> d_lo{};  ///< d u / d lo
  std::array<double, 9> d_hi{};  ///< d u / d hi

  Axis(double lo, double hi, int nodes) {
    u[0] = 1.0;
    end(lo, nodes, 0, -1.0, d_lo);
    end(hi, nodes, 1, 1.0, d_hi);
  }

 private:
  // `slot` 0 is lo (weights -G), 1 is hi (weights +G).
  void end(double a, int nodes, int slot, double sign, std::array<double, 9>& derivative) {
    // f vanishes below -2 and above nodes + 1, so F is constant beyond: clamping keeps the
    // values exact and the conversion to int safe.
    a = std::clamp(a, -3.0, nodes + 2.0);
    const double m = std::floor(a);
    const double t = a - m;
    const std::array<double, 4> cumulative = {1.0 - tail(1.0 + t), 1.0 - tail(t), tail(1.0 - t),
                                              tail(2.0 - t)};
    const std::array<double, 4> kernel = {phi(1.0 + t), phi(t), phi(1.0 - t), phi(2.0 - t)};
    for (int q = 0; q < 4; ++q) {
      u[1 + 4 * slot + q] = sign * cumulative[q];
      derivative[1 + 4 * slot + q] = sign * kernel[q];
    }
    for (int q = 0; q < 5; ++q) {
      index[5 * slot + q] = std::clamp(static_cast<int>(m) - 2 + q, -1, nodes - 1) + 1;
    }
  }
};

DirectionField::DirectionField(const Grid& grid, const std::vector<NodeLabel>& labels,
                               int forbidden_value)
    : grid_(grid), forbidden_value_(forbidden_value), side_(grid.nodes() + 1) {
  assert(labels.size() == grid.node_count());
  assert(forbidden_value >= 1 && forbidden_value <= 1000000);
  const int n = grid.nodes();
  const auto side = static_cast<std::size_t>(side_);
  prefix_.assign(side * side * side, 0);
  const auto at = [&](int i, int j, int k) -> std::int64_t& {
    return prefix_[(static_cast<std::size_t>(k) * side + static_cast<std::size_t>(j)) * side +
                   static_cast<std::size_t>(i)];
  };
  tbb::parallel_for(0, n, [&](int k) {
    for (int j = 0; j < n; ++j) {
      std::int64_t run = 0;
      for (int i = 0; i < n; ++i) {
        const NodeLabel label = labels[grid.node_index(i, j, k)];
        run += label == NodeLabel::forbidden ? forbidden_value : static_cast<int>(label);
        at(i + 1, j + 1, k + 1) = run;
      }
    }
    for (int j = 1; j < n; ++j) {
      for (int i = 1; i <= n; ++i) at(i, j + 1, k + 1) += at(i, j, k + 1);
    }
  });
  for (int k = 1; k < n; ++k) {
    tbb::parallel_for(1, n + 1, [&](int j) {
      for (int i = 1; i <= n; ++i) at(i, j, k + 1) += at(i, j, k);
    });
  }
}

std::int64_t DirectionField::prefix(int i, int j, int k) const {
  const auto stored = [&](int l) {
    return static_cast<std::size_t>(std::clamp(l, -1, grid_.nodes() - 1) + 1);
  };
  const auto side = static_cast<std::size_t>(side_);
  return prefix_[(stored(k) * side + stored(j)) * side + stored(i)];
}

double DirectionField::node_value(int i, int j, int k) const {
  const int n = grid_.nodes();
  if (i < 0 || j < 0 || k < 0 || i >= n || j >= n || k >= n) return 0.0;
  std::int64_t value = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
    const std::int64_t p = prefix(i - 1 + a, j - 1 + b, k - 1 + c);
    value += (a + b + c) % 2 == 1 ? p : -p;
  }
  return static_cast<double>(value);
}

double DirectionField::value_at(const Vec3& g) const {
  std::array<std::array<double, 4>, 3> weight{};
  std::array<int, 3> first{};
  for (int axis = 0; axis < 3; ++axis) {
    const double x = std::clamp(g[axis], -3.0, grid_.nodes() + 2.0);  // 0 beyond anyway
    const double m = std::floor(x);
    const double t = x - m;
    first[axis] = static_cast<int>(m) - 1;
    weight[axis] = {phi(1.0 + t), phi(t), phi(1.0 - t), phi(2.0 - t)};
  }
  double value = 0.0;
  for (int c = 0; c < 4; ++c) {
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < 4; ++a) {
        value += weight[0][a] * weight[1][b] * weight[2][c] *
                 node_value(first[0] + a, first[1] + b, first[2] + c);
      }
    }
  }
  return value;
}

double DirectionField::energy(const Vec3& lo, const Vec3& hi) const {
  return integrate(lo, hi, nullptr);
}

double DirectionField::energy(const Vec3& lo, const Vec3& hi, Gradient& gradient) const {
  return integrate(lo, hi, &gradient);
}

// E = sum over r, s, t of u_x[r] u_y[s] u_z[t] M[r][s][t], where M holds the 9 x 9 x 9
// integer node sums over (range or layer) x (range or layer) x (range or layer). M comes from
// the 10 x 10 x 10 block of prefix entries by differencing along each axis, exactly in
// integers. Every entry of M is a sum over part of the box's hull, so the only rounding is in
// the final weighted sum: E is accurate relative to the node values near the box, however
// large the grid and wherever the box lies in it.
double DirectionField::integrate(const Vec3& lo, const Vec3& hi, Gradient* gradient) const {
  const int n = grid_.nodes();
  const Axis x(lo.x(), hi.x(), n), y(lo.y(), hi.y(), n), z(lo.z(), hi.z(), n);
  const auto side = static_cast<std::size_t>(side_);
  // Stage 1, along x: entries [c][b][r] for the 10 z and 10 y entries and the 9 x sums.
  std::array<std::int64_t, 10 * 10 * 9> along_x;
  for (int c = 0; c < 10; ++c) {
    for (int b = 0; b < 10; ++b) {
      const std::int64_t* row =
          &prefix_[(static_cast<std::size_t>(z.index[c]) * side + y.index[b]) * side];
      std::array<std::int64_t, 10> p;
      for (int a = 0; a < 10; ++a) p[a] = row[x.index[a]];
      difference_rows(p.data(), &along_x[(c * 10 + b) * 9], 1);
    }
  }
  // Stage 2, along y: [c][s][r]; stage 3, along z: [t][s][r] = M.
  std::array<std::int64_t, 10 * 9 * 9> along_y;
  for (int c = 0; c < 10; ++c) difference_rows(&along_x[c * 90], &along_y[c * 81], 9);
  std::array<std::int64_t, 9 * 9 * 9> sums;
  difference_rows(along_y.data(), sums.data(), 81);

  // Contract z, then y, then x, each as a small matrix product: per axis the weights and, for
  // the gradient, their derivatives with respect to lo and hi.
  using Weights = Eigen::Matrix<double, 9, 3>;
  const auto weights = [](const Axis& axis) {
    Weights w;
    for (int q = 0; q < 9; ++q) w.row(q) << axis.u[q], axis.d_lo[q], axis.d_hi[q];
    return w;
  };
  Eigen::Matrix<double, 81, 9> by_z;  // row (s, r), column t
  for (int t = 0; t < 9; ++t) {
    for (int sr = 0; sr < 81; ++sr) by_z(sr, t) = static_cast<double>(sums[t * 81 + sr]);
  }
  // Columns: contracted with the z weights, with d/d lo_z, with d/d hi_z.
  const Eigen::Matrix<double, 81, 3> cz = by_z.lazyProduct(weights(z));
  const Weights wy = weights(y);
  const Weights wx = weights(x);
  // Rows r of the (s, r) block are contiguous in cz's columns: view each as 9 x 9 (r, s).
  const auto block = [&](int column) {
    return Eigen::Map<const Eigen::Matrix<double, 9, 9>>(cz.col(column).data());
  };
  const Eigen::Matrix<double, 9, 3> cy = block(0).lazyProduct(wy);  // E, d/dlo_y, d/dhi_y per r
  const double energy = wx.col(0).dot(cy.col(0));
  if (gradient != nullptr) {
    (*gradient)[0] = wx.col(1).dot(cy.col(0));
    (*gradient)[3] = wx.col(2).dot(cy.col(0));
    (*gradient)[1] = wx.col(0).dot(cy.col(1));
    (*gradient)[4] = wx.col(0).dot(cy.col(2));
    (*gradient)[2] = wx.col(0).dot(block(1) * wy.col(0));
    (*gradient)[5] = wx.col(0).dot(block(2) * wy.col(0));
  }
  return energy;
}

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

// Exact: does the closed triangle meet the closed box? Degenerate triangles are segments or
// points, which CGAL's triangle test does not take.
bool meets_closed_box(const std::array<Epick::Point_3, 3>& t, const Epick::Iso_cuboid_3& box) {
  if (!CGAL::collinear(t[0], t[1], t[2])) {
    return CGAL::do_intersect(Epick::Triangle_3(t[0], t[1], t[2]), box);
  }
  Epick::Segment_3 longest(t[0], t[1]);
  for (const Epick::Segment_3& s : {Epick::Segment_3(t[1], t[2]), Epick::Segment_3(t[0], t[2])}) {
    if (s.squared_length() > longest.squared_length()) longest = s;
  }
  if (longest.is_degenerate()) return !box.has_on_unbounded_side(t[0]);
  return CGAL::do_intersect(longest, box);
}

// Per cell, bit d: it holds a triangle allowed for direction d; bit 6 + d: a forbidden one.
std::vector<std::uint16_t> cell_contents(const Mesh& mesh, const Grid& grid,
                                         double overhang_degrees) {
  const int n = grid.cells();
  const auto cell_index = [n](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)) * n +
           static_cast<std::size_t>(i);
  };
  std::vector<std::uint16_t> contents(static_cast<std::size_t>(n) * n * n, 0);
  tbb::parallel_for(0, static_cast<int>(mesh.faces.size()), [&](int f) {
    std::uint16_t bits = 0;
    for (Direction d : all_directions) {
      const bool against = faces_against(mesh, f, d, overhang_degrees);
      bits |= static_cast<std::uint16_t>(1u << (static_cast<int>(d) + (against ? 6 : 0)));
    }
    std::array<Epick::Point_3, 3> corners;
    for (int v = 0; v < 3; ++v) {
      const Vec3& p = mesh.vertices[mesh.faces[f][v]];
      corners[v] = Epick::Point_3(p.x(), p.y(), p.z());
    }
    // Candidate cells from the bounding box, one cell of slack against rounding; the exact
    // test decides.
    const Box bounds = face_box(mesh, f);
    const std::array<int, 3> first = grid.cell_of(bounds.lo);
    const std::array<int, 3> last = grid.cell_of(bounds.hi);
    for (int k = std::max(first[2] - 1, 0); k <= std::min(last[2] + 1, n - 1); ++k) {
      for (int j = std::max(first[1] - 1, 0); j <= std::min(last[1] + 1, n - 1); ++j) {
        for (int i = std::max(first[0] - 1, 0); i <= std::min(last[0] + 1, n - 1); ++i) {
          const Box cell = grid.cell_box(i, j, k);
          const Epick::Iso_cuboid_3 box(cell.lo.x(), cell.lo.y(), cell.lo.z(), cell.hi.x(),
                                        cell.hi.y(), cell.hi.z());
          if (meets_closed_box(corners, box)) {
            std::atomic_ref<std::uint16_t>(contents[cell_index(i, j, k)]).fetch_or(bits);
          }
        }
      }
    }
  });
  return contents;
}

// Per node, bit d: an incident cell holds only triangles allowed for d; bit 6 + d: an
// incident cell holds a triangle forbidden for d.
std::vector<std::uint16_t> node_contents(const Grid& grid,
                                         const std::vector<std::uint16_t>& cells) {
  const int n = grid.cells();
  std::vector<std::uint16_t> nodes(grid.node_count(), 0);
  tbb::parallel_for(0, n + 1, [&](int k) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        std::uint16_t bits = 0;
        for (int c = std::max(k - 1, 0); c <= std::min(k, n - 1); ++c) {
          for (int b = std::max(j - 1, 0); b <= std::min(j, n - 1); ++b) {
            for (int a = std::max(i - 1, 0); a <= std::min(i, n - 1); ++a) {
              const std::uint16_t cell =
                  cells[(static_cast<std::size_t>(c) * n + static_cast<std::size_t>(b)) * n +
                        static_cast<std::size_t>(a)];
              const std::uint16_t forbidden = cell >> 6;
              const std::uint16_t allowed_only = cell & 0x3f & ~forbidden;
              bits |= static_cast<std::uint16_t>(allowed_only | (forbidden << 6));
            }
          }
        }
        nodes[grid.node_index(i, j, k)] = bits;
      }
    }
  });
  return nodes;
}

}  // namespace

std::array<DirectionField, 6> build_direction_fields(const Mesh& mesh, const Grid& grid,
                                                     double overhang_degrees, int forbidden_value,
                                                     const std::vector<char>& deep_nodes) {
  assert(deep_nodes.empty() || deep_nodes.size() == grid.node_count());
  const std::vector<std::uint16_t> nodes =
      node_contents(grid, cell_contents(mesh, grid, overhang_degrees));
  std::array<DirectionField, 6> fields;
  for (Direction d : all_directions) {
    const int bit = static_cast<int>(d);
    std::vector<NodeLabel> labels(nodes.size());
    tbb::parallel_for(std::size_t{0}, nodes.size(), [&](std::size_t v) {
      const bool deep = !deep_nodes.empty() && deep_nodes[v];
      const bool allowed = (nodes[v] >> bit) & 1u;
      const bool forbidden = (nodes[v] >> (bit + 6)) & 1u;
      if (allowed && !deep) {
        labels[v] = NodeLabel::allowed;
      } else if (forbidden || deep) {
        labels[v] = NodeLabel::forbidden;
      } else {
        labels[v] = NodeLabel::empty;
      }
    });
    fields[bit] = DirectionField(grid, labels, forbidden_value);
  }
  return fields;
}

}  // namespace hfb
