#include "hfb/restore/restore.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace hfb {
namespace {

using DirectionMask = std::uint8_t;  // bit k: all_directions[k]

// The largest t in [0, 1] such that the box spanned by s and s + t step stays in region i
// (box i minus the interiors of the earlier boxes) and at least `margin` away from the planes
// it would cross, for s in that region.
double reach_in_region(const Vec3& s, const Vec3& step, const std::vector<ResolvedBox>& order,
                       int i, double margin) {
  double t = 1.0;
  const Box& own = order[i].box;
  for (int a = 0; a < 3; ++a) {
    if (step[a] > 0.0) t = std::min(t, (own.hi[a] - margin - s[a]) / step[a]);
    if (step[a] < 0.0) t = std::min(t, (own.lo[a] + margin - s[a]) / step[a]);
  }
  // The growing box first comes within the margin of an earlier box when its interval has
  // reached the box's interval, widened by the margin, on every axis.
  for (int j = 0; j < i; ++j) {
    const Vec3 lo = order[j].box.lo.array() - margin, hi = order[j].box.hi.array() + margin;
    double enters = 0.0;
    for (int a = 0; a < 3 && enters <= t; ++a) {
      if (s[a] > lo[a] && s[a] < hi[a]) continue;
      if (step[a] > 0.0 && s[a] <= lo[a] && s[a] + step[a] > lo[a]) {
        enters = std::max(enters, (lo[a] - s[a]) / step[a]);
      } else if (step[a] < 0.0 && s[a] >= hi[a] && s[a] + step[a] < hi[a]) {
        enters = std::max(enters, (hi[a] - s[a]) / step[a]);
      } else {
        enters = 2.0;  // never on this axis
      }
    }
    t = std::min(t, enters);
  }
  return std::max(t, 0.0);
}

// Whether region i may share interior points with the box: box i does, and no single earlier
// box covers the common part (a conservative answer is safe: it adds constraints).
bool region_may_meet(const Box& b, const std::vector<ResolvedBox>& order, int i) {
  if (!order[i].box.overlaps_interior(b)) return false;
  const Box common = order[i].box.intersection(b);
  for (int j = 0; j < i; ++j) {
    if (order[j].box.contains(common.lo) && order[j].box.contains(common.hi)) return false;
  }
  return true;
}

Box segment_box(const Vec3& a, const Vec3& b) {
  return {a.cwiseMin(b), a.cwiseMax(b)};
}

// Everything the constraints need, fixed before the optimisation.
struct Problem {
  const Mesh& detailed;
  const Mesh& smoothed;
  std::vector<std::vector<int>> neighbours;
  std::vector<std::vector<int>> faces_of_vertex;
  std::vector<Vec3> delta;            // the input's differential coordinates
  std::vector<int> vertex_region;     // -1: none (frozen)
  std::vector<Box> allowed;           // per vertex: where it may move (contains the smoothed point)
  std::vector<char> frozen;           // kept on the smoothed surface
  std::vector<DirectionMask> facing;  // per face: directions it must face
  std::vector<char> unchecked;        // faces of frozen vertices only: never change
  double min_facing = 0.0;
};

bool face_ok(const Problem& pb, const std::vector<Vec3>& p, int f) {
  const Triangle& t = pb.detailed.faces[f];
  const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
  const double length = n.norm();
  if (!(length > 0.0)) return false;
  for (int k = 0; k < 6; ++k) {
    if ((pb.facing[f] & (1u << k)) == 0) continue;
    const Direction d = all_directions[k];
    if (!(sign_of(d) * n[axis_of(d)] > pb.min_facing * length)) return false;
  }
  return true;
}

bool faces_ok_around(const Problem& pb, const std::vector<Vec3>& p, int v) {
  return std::all_of(pb.faces_of_vertex[v].begin(), pb.faces_of_vertex[v].end(),
                     [&](int f) { return pb.unchecked[f] || face_ok(pb, p, f); });
}

// The first region whose box holds the smoothed vertex, and the largest box from the smoothed
// towards the input position (scaled by the vertex's limit) that stays inside that region.
// Vertices that move keep a margin from the region planes: a vertex a rounding error off a
// clipping plane becomes a sliver in the exact clip and a degenerate face once rounded, and
// one exactly in it makes degenerate configurations for the clipper.
void assign_regions(Problem& pb, const std::vector<ResolvedBox>& order,
                    const std::vector<double>& limits, double margin) {
  const int n = static_cast<int>(pb.smoothed.vertices.size());
  pb.vertex_region.assign(n, -1);
  pb.allowed.resize(n);
  for (int v = 0; v < n; ++v) {
    const Vec3& s = pb.smoothed.vertices[v];
    pb.allowed[v] = Box{s, s};
    for (int i = 0; i < static_cast<int>(order.size()); ++i) {
      if (order[i].box.contains(s)) {
        pb.vertex_region[v] = i;
        break;
      }
    }
    const int r = pb.vertex_region[v];
    if (r < 0) continue;
    const Vec3 step = (limits.empty() ? 1.0 : limits[v]) * (pb.detailed.vertices[v] - s);
    pb.allowed[v] = segment_box(s, s + reach_in_region(s, step, order, r, margin) * step);
  }
}

// Each face must face the directions of the regions its vertices' allowed boxes may reach.
// Faces that already fail on the smoothed surface keep their vertices there.
void assign_facing(Problem& pb, const std::vector<ResolvedBox>& order) {
  const int faces = static_cast<int>(pb.detailed.faces.size());
  pb.facing.assign(faces, 0);
  pb.frozen.assign(pb.smoothed.vertices.size(), 0);
  for (std::size_t v = 0; v < pb.vertex_region.size(); ++v) pb.frozen[v] = pb.vertex_region[v] < 0;
  for (int f = 0; f < faces; ++f) {
    Box reach;
    for (int v : pb.detailed.faces[f]) reach.extend(pb.allowed[v]);
    for (int i = 0; i < static_cast<int>(order.size()); ++i) {
      if (!region_may_meet(reach, order, i)) continue;
      const auto k = std::find(all_directions.begin(), all_directions.end(), order[i].direction) -
                     all_directions.begin();
      pb.facing[f] |= static_cast<DirectionMask>(1u << k);
    }
    if (!face_ok(pb, pb.smoothed.vertices, f)) {
      for (int v : pb.detailed.faces[f]) pb.frozen[v] = 1;
    }
  }
  pb.unchecked.assign(faces, 0);
  for (int f = 0; f < faces; ++f) {
    const Triangle& t = pb.detailed.faces[f];
    pb.unchecked[f] = pb.frozen[t[0]] && pb.frozen[t[1]] && pb.frozen[t[2]];
  }
  for (std::size_t v = 0; v < pb.frozen.size(); ++v) {
    if (pb.frozen[v]) pb.allowed[v] = Box{pb.smoothed.vertices[v], pb.smoothed.vertices[v]};
  }
}

// The largest factor in [0, 1] for the displacements (from the smoothed surface) of the
// chosen corners of face f that lets it pass, by bisection; -1 when even 0 fails.
double largest_passing_factor(const Problem& pb, std::vector<Vec3>& p, int f,
                              const std::array<bool, 3>& chosen) {
  const Triangle& t = pb.detailed.faces[f];
  const std::array<Vec3, 3> full = {p[t[0]], p[t[1]], p[t[2]]};
  const auto place = [&](double factor) {
    for (int k = 0; k < 3; ++k) {
      const Vec3& s = pb.smoothed.vertices[t[k]];
      p[t[k]] = chosen[k] ? Vec3(s + factor * (full[k] - s)) : full[k];
    }
  };
  place(0.0);
  double lo = -1.0;
  if (face_ok(pb, p, f)) {
    double hi = 1.0;
    lo = 0.0;
    for (int k = 0; k < 30; ++k) {
      const double mid = 0.5 * (lo + hi);
      place(mid);
      (face_ok(pb, p, f) ? lo : hi) = mid;
    }
  }
  place(1.0);
  return lo;
}

// Makes the failing face f pass by pulling the fewest corners back towards the smoothed
// surface: the one corner that can stay closest to the input, else all three by a common
// factor (which passes at 0: the face is then the smoothed one).
void pull_back(const Problem& pb, std::vector<Vec3>& p, int f) {
  const Triangle& t = pb.detailed.faces[f];
  int best = -1;
  double best_factor = -1.0;
  for (int k = 0; k < 3; ++k) {
    std::array<bool, 3> chosen = {false, false, false};
    chosen[k] = true;
    const double factor = largest_passing_factor(pb, p, f, chosen);
    if (factor > best_factor) {
      best = k;
      best_factor = factor;
    }
  }
  std::array<bool, 3> chosen = {true, true, true};
  if (best_factor >= 0.0) {
    chosen = {false, false, false};
    chosen[best] = true;
  } else {
    best_factor = std::max(largest_passing_factor(pb, p, f, chosen), 0.0);
  }
  for (int k = 0; k < 3; ++k) {
    const Vec3& s = pb.smoothed.vertices[t[k]];
    if (chosen[k]) p[t[k]] = s + best_factor * (p[t[k]] - s);
  }
}

// Pulls the vertices of failing faces back towards the smoothed surface until every face
// passes. The smoothed surface
// passes, so this ends; the worklist order makes it deterministic.
void enforce_faces(const Problem& pb, std::vector<Vec3>& p, std::deque<int> work) {
  const std::vector<Vec3>& s = pb.smoothed.vertices;
  std::vector<char> queued(pb.detailed.faces.size(), 0);
  std::vector<int> fixes(pb.detailed.faces.size(), 0);
  for (int f : work) queued[f] = 1;
  while (!work.empty()) {
    const int f = work.front();
    work.pop_front();
    queued[f] = 0;
    if (pb.unchecked[f] || face_ok(pb, p, f)) continue;
    const Triangle& t = pb.detailed.faces[f];
    if (++fixes[f] < 20) {
      pull_back(pb, p, f);
    } else {
      for (int v : t) p[v] = s[v];
    }
    for (int v : t) {
      for (int g : pb.faces_of_vertex[v]) {
        if (!queued[g]) {
          queued[g] = 1;
          work.push_back(g);
        }
      }
    }
  }
}

std::deque<int> all_faces(const Problem& pb) {
  std::deque<int> work;
  for (int f = 0; f < static_cast<int>(pb.detailed.faces.size()); ++f) work.push_back(f);
  return work;
}

// The minimiser over v_i alone of ||L v - delta||^2 + w ||v - v_input||^2.
Vec3 local_optimum(const Problem& pb, const std::vector<Vec3>& p, int i, double weight) {
  const auto mean_of = [&](int v) {
    Vec3 m = Vec3::Zero();
    for (int j : pb.neighbours[v]) m += p[j];
    return Vec3(m / static_cast<double>(pb.neighbours[v].size()));
  };
  Vec3 rhs = mean_of(i) + pb.delta[i] + weight * pb.detailed.vertices[i];
  double diagonal = 1.0 + weight;
  for (int j : pb.neighbours[i]) {
    const double inv = 1.0 / static_cast<double>(pb.neighbours[j].size());
    // Row j of L v - delta without v_i's term: p_j - mean_j + inv p_i - delta_j.
    const Vec3 rest = p[j] - mean_of(j) + inv * p[i] - pb.delta[j];
    rhs += inv * rest;
    diagonal += inv * inv;
  }
  return rhs / diagonal;
}

Vec3 clamp(const Vec3& x, const Box& b) {
  return x.cwiseMax(b.lo).cwiseMin(b.hi);
}

// Constrained Gauss-Seidel on the vertices that are not restored yet: each moves to its local
// optimum, clamped to its allowed box and pulled back (bisection) until its faces pass. The
// restored ones stay where they are (at the input), since moving them would trade their
// exactness for a lower energy elsewhere.
void relax(const Problem& pb, const RestoreOptions& options, double tolerance,
           std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> vertices;
  for (int v = 0; v < n; ++v) {
    if (!pb.frozen[v] && !pb.neighbours[v].empty() &&
        (p[v] - pb.detailed.vertices[v]).norm() > tolerance)
      vertices.push_back(v);
  }
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    for (int v : vertices) {
      const Vec3 current = p[v];
      const Vec3 target = clamp(local_optimum(pb, p, v, options.anchor_weight), pb.allowed[v]);
      p[v] = target;
      if (faces_ok_around(pb, p, v)) continue;
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 12; ++k) {
        const double mid = 0.5 * (lo + hi);
        p[v] = current + mid * (target - current);
        (faces_ok_around(pb, p, v) ? lo : hi) = mid;
      }
      p[v] = current + lo * (target - current);
    }
  }
}

std::vector<std::pair<int, int>> intersecting_faces(const Mesh& faces, const std::vector<Vec3>& p) {
  Mesh mesh{p, faces.faces};
  const auto sm = cgal::to_surface_mesh<cgal::InexactMesh>(mesh);
  std::vector<std::pair<cgal::InexactMesh::Face_index, cgal::InexactMesh::Face_index>> found;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(found));
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(found.size());
  for (const auto& [a, b] : found) {
    pairs.emplace_back(static_cast<int>(a.idx()), static_cast<int>(b.idx()));
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Pulls the vertices of intersecting faces halfway back to the smoothed surface (all the way
// in the last round) until nothing intersects; the smoothed surface does not self-intersect.
void separate(const Problem& pb, const RestoreOptions& options, std::vector<Vec3>& p,
              RestoreStats& stats) {
  const std::vector<Vec3>& s = pb.smoothed.vertices;
  for (int round = 0;; ++round) {
    const auto pairs = intersecting_faces(pb.detailed, p);
    if (pairs.empty()) return;
    stats.intersecting_pairs += static_cast<int>(pairs.size());
    const double keep = round + 1 < options.intersection_rounds ? 0.5 : 0.0;
    std::deque<int> work;
    for (const auto& [a, b] : pairs) {
      for (int f : {a, b}) {
        for (int v : pb.detailed.faces[f]) {
          p[v] = s[v] + keep * (p[v] - s[v]);
          for (int g : pb.faces_of_vertex[v]) work.push_back(g);
        }
      }
    }
    std::sort(work.begin(), work.end());
    work.erase(std::unique(work.begin(), work.end()), work.end());
    enforce_faces(pb, p, work);
    if (round > options.intersection_rounds + 1000) {
      throw SolverError(
          "restore: the surface still self-intersects after putting the vertices "
          "of intersecting faces back on the smoothed surface");
    }
  }
}

double laplacian_energy(const Problem& pb, const std::vector<Vec3>& p) {
  double energy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (pb.neighbours[i].empty()) continue;
    Vec3 mean = Vec3::Zero();
    for (int j : pb.neighbours[i]) mean += p[j];
    mean /= static_cast<double>(pb.neighbours[i].size());
    energy += (p[i] - mean - pb.delta[i]).squaredNorm();
  }
  return energy;
}

}  // namespace

void check_options(const RestoreOptions& o) {
  const auto fail = [](const std::string& what) { throw UsageError("restore: " + what); };
  if (!(o.anchor_weight >= 1e-6 && o.anchor_weight <= 1.0))
    fail("anchor_weight = " + std::to_string(o.anchor_weight) + " is outside [1e-6, 1]");
  if (!(o.min_facing >= 1e-9 && o.min_facing <= 0.5))
    fail("min_facing = " + std::to_string(o.min_facing) + " is outside [1e-9, 0.5]");
  if (o.sweeps < 0 || o.sweeps > 100000)
    fail("sweeps = " + std::to_string(o.sweeps) + " is outside [0, 100000]");
  if (o.intersection_rounds < 1 || o.intersection_rounds > 100)
    fail("intersection_rounds = " + std::to_string(o.intersection_rounds) + " is outside [1, 100]");
  if (!(o.plane_margin >= 1e-12 && o.plane_margin <= 1e-3))
    fail("plane_margin = " + std::to_string(o.plane_margin) + " is outside [1e-12, 1e-3]");
  if (!(o.restored_tolerance >= 0.0 && o.restored_tolerance <= 1e-2))
    fail("restored_tolerance = " + std::to_string(o.restored_tolerance) + " is outside [0, 1e-2]");
}

RestoreResult restore_details(const Mesh& detailed, const Mesh& smoothed,
                              const std::vector<ResolvedBox>& order, const RestoreOptions& options,
                              const std::vector<double>& vertex_limits) {
  check_options(options);
  if (!same_connectivity(detailed, smoothed)) {
    throw InputError("restore: the smoothed mesh (" + std::to_string(smoothed.vertices.size()) +
                     " vertices, " + std::to_string(smoothed.faces.size()) +
                     " faces) does not have the connectivity of the input (" +
                     std::to_string(detailed.vertices.size()) + " vertices, " +
                     std::to_string(detailed.faces.size()) + " faces)");
  }
  Problem pb{detailed, smoothed, vertex_neighbours(detailed), {}, {}, {}, {}, {},
             {},       {},       options.min_facing};
  pb.faces_of_vertex.resize(detailed.vertices.size());
  for (int f = 0; f < static_cast<int>(detailed.faces.size()); ++f) {
    for (int v : detailed.faces[f]) pb.faces_of_vertex[v].push_back(f);
  }
  pb.delta = differential_coordinates(detailed, pb.neighbours);
  assign_regions(pb, order, vertex_limits, options.plane_margin * bounding_box_diagonal(detailed));
  assign_facing(pb, order);

  RestoreResult result;
  std::vector<Vec3> p(detailed.vertices.size());
  for (std::size_t v = 0; v < p.size(); ++v) p[v] = clamp(detailed.vertices[v], pb.allowed[v]);
  const double tolerance = options.restored_tolerance * bounding_box_diagonal(detailed);
  enforce_faces(pb, p, all_faces(pb));
  relax(pb, options, tolerance, p);
  separate(pb, options, p, result.stats);

  result.stats.vertices = static_cast<int>(p.size());
  for (std::size_t v = 0; v < p.size(); ++v) {
    result.stats.frozen_vertices += pb.frozen[v];
    result.stats.not_fully_restored += (p[v] - detailed.vertices[v]).norm() > tolerance;
  }
  result.stats.energy_smoothed = laplacian_energy(pb, smoothed.vertices);
  result.stats.energy_restored = laplacian_energy(pb, p);
  result.surface = Mesh{std::move(p), detailed.faces};
  result.vertex_region = std::move(pb.vertex_region);
  return result;
}

}  // namespace hfb
