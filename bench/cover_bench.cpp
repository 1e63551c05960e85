// Minimal covering on random, spatially coherent instances of realistic size: points on a
// lumpy closed surface (the triangles), random boxes seeded at points (the candidate blocks).
// Prints one table row per instance and configuration: reduction time and sizes, greedy size,
// the local search's size, CBC's size, status, lower bound, gap and times.
//
// Usage: cover_bench [--seconds S] [--seeds N] [--elements E] [--sets B] [--log L] [--compare]
//   --log sets CBC's log level (default 0).
//        [--model FILE.obj]... [--no-pruning]
//   --compare also runs, for each instance: CBC from the greedy cover (no local search), without
//   tie-break (the fewest sets only), the same with CbcModel::branchAndBound alone, and without
//   the reductions (the raw program).
//   --model grows the candidate boxes of a model (default growth options, no height limit, as
//   oriented in the file) and covers those instead of the random instances; --no-pruning
//   grows them without the pruning heuristic (every face seeds, up to three directions).
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/core/geometry.hpp"
#include "hfb/core/random.hpp"
#include "hfb/cover/cover.hpp"
#include "hfb/cover/set_cover.hpp"

namespace {

using hfb::Vec3;

struct Surface {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

// A sphere whose radius varies with a few random harmonics; normals by finite differences.
Surface lumpy_sphere(int count, hfb::SplitMix64& rng) {
  std::vector<std::array<double, 4>> waves(6);  // frequency in theta, in phi, phase, amplitude
  for (auto& w : waves) {
    w = {1.0 + static_cast<double>(rng.below(4)), 1.0 + static_cast<double>(rng.below(4)),
         2 * std::numbers::pi * rng.uniform(), 0.04 + 0.08 * rng.uniform()};
  }
  const auto at = [&](double theta, double phi) {
    double r = 1.0;
    for (const auto& w : waves) r += w[3] * std::sin(w[0] * theta + w[2]) * std::cos(w[1] * phi);
    return Vec3(r * std::sin(phi) * std::cos(theta), r * std::sin(phi) * std::sin(theta),
                r * std::cos(phi));
  };
  Surface surface;
  for (int i = 0; i < count; ++i) {
    const double theta = 2 * std::numbers::pi * rng.uniform();
    const double phi = std::acos(1 - 2 * rng.uniform());
    const double h = 1e-5;
    const Vec3 p = at(theta, phi);
    Vec3 n = (at(theta + h, phi) - p).cross(at(theta, phi + h) - p).normalized();
    if (n.dot(p) < 0) n = -n;
    surface.points.push_back(p);
    surface.normals.push_back(n);
  }
  return surface;
}

// The axis direction nearest to n, as a signed unit vector.
Vec3 nearest_axis(const Vec3& n) {
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
  }
  Vec3 d = Vec3::Zero();
  d[axis] = n[axis] > 0 ? 1.0 : -1.0;
  return d;
}

// Boxes seeded at uncovered points until every point is covered, then at random points, two
// per seed (the second a perturbed copy, as two growth orders give). With `by_normal` a box
// covers only the points in it that face its direction, as a height-field block does.
hfb::SetCoverProblem box_instance(const Surface& surface, int target_sets, bool by_normal,
                                  hfb::SplitMix64& rng) {
  const int n = static_cast<int>(surface.points.size());
  hfb::SetCoverProblem problem;
  problem.element_count = n;
  std::vector<char> covered(n, 0);
  int uncovered = n;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  hfb::shuffle(order, rng);
  std::size_t next = 0;
  while (uncovered > 0 || static_cast<int>(problem.sets.size()) < target_sets) {
    int seed = static_cast<int>(rng.below(n));
    if (uncovered > 0) {
      while (covered[order[next]]) ++next;
      seed = order[next];
    }
    const Vec3 direction = nearest_axis(surface.normals[seed]);
    Vec3 below, above;
    for (int k = 0; k < 3; ++k) {
      below[k] = 0.05 + 0.45 * rng.uniform();
      above[k] = 0.05 + 0.45 * rng.uniform();
    }
    for (int copy = 0; copy < 2; ++copy) {
      hfb::Box box{surface.points[seed] - below, surface.points[seed] + above};
      if (copy == 1) {
        for (int k = 0; k < 3; ++k) {
          box.lo[k] -= 0.1 * (rng.uniform() - 0.5) * below[k];
          box.hi[k] += 0.1 * (rng.uniform() - 0.5) * above[k];
        }
      }
      std::vector<int> set;
      for (int i = 0; i < n; ++i) {
        if (!box.contains(surface.points[i])) continue;
        if (by_normal && surface.normals[i].dot(direction) <= 0.0 && i != seed) continue;
        set.push_back(i);
        uncovered -= covered[i] ? 0 : 1;
        covered[i] = 1;
      }
      problem.sets.push_back(std::move(set));
    }
  }
  for (const std::vector<int>& set : problem.sets) {
    problem.preference.push_back(static_cast<double>(set.size()) / n);
  }
  return problem;
}

// Vertices and faces of an OBJ file (polygons fanned), until the mesh stage reads files.
std::optional<hfb::Mesh> read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  hfb::Mesh mesh;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    if (tag == "v") {
      hfb::Vec3 p;
      fields >> p.x() >> p.y() >> p.z();
      mesh.vertices.push_back(p);
    } else if (tag == "f") {
      std::vector<int> corners;
      for (std::string corner; fields >> corner;) {
        const int index = std::stoi(corner.substr(0, corner.find('/')));
        corners.push_back(index > 0 ? index - 1 : static_cast<int>(mesh.vertices.size()) + index);
      }
      for (std::size_t k = 2; k < corners.size(); ++k) {
        mesh.faces.push_back({corners[0], corners[k - 1], corners[k]});
      }
    }
  }
  return mesh;
}

struct Configuration {
  const char* name;
  hfb::CoverOptions options;
};

void print_header() {
  std::printf("%-19s %-4s %-15s %6s %5s %8s %8s %11s %6s %6s %5s %4s %5s %-13s %6s %6s %6s %7s\n",
              "instance", "seed", "configuration", "elems", "sets", "nnz", "reduce_s", "reduced",
              "forced", "greedy", "start", "cbc", "lower", "status", "gap%", "cbc_s", "tie_s",
              "total_s");
}

void print_row(const char* instance, int seed, const char* configuration,
               const hfb::CoverResult& r) {
  const hfb::ReductionStats& s = r.reduction;
  const std::string reduced = std::to_string(s.rows) + "x" + std::to_string(s.columns);
  std::printf(
      "%-19s %-4d %-15s %6d %5d %8lld %8.3f %11s %6d %6d %5d %4zu %5d %-13s %6.1f %6.2f %6.2f "
      "%7.2f\n",
      instance, seed, configuration, s.elements, s.sets, s.nonzeros, s.seconds, reduced.c_str(),
      s.forced_columns, r.greedy_size, r.start_size, r.chosen.size(), r.lower_bound,
      hfb::to_string(r.status).c_str(), 100 * r.gap, r.solver_seconds, r.tie_break_seconds,
      r.total_seconds);
  std::fflush(stdout);
}

}  // namespace

void run_configurations(const char* instance, int seed, const hfb::SetCoverProblem& problem,
                        const std::vector<Configuration>& configurations) {
  for (const Configuration& c : configurations) {
    print_row(instance, seed, c.name, hfb::choose_cover(problem, c.options));
  }
}

// The real thing: candidates grown on a model (as stored, no height limit, default options).
bool run_model(const std::string& path, bool pruning,
               const std::vector<Configuration>& configurations) {
  const std::optional<hfb::Mesh> mesh = read_obj(path);
  if (!mesh) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  hfb::Candidates candidates;
  try {
    hfb::GrowOptions grow;
    grow.pruning = pruning;
    candidates = hfb::grow_candidates(*mesh, grow);
  } catch (const hfb::Error& error) {
    std::fprintf(stderr, "%s: growth failed: %s\n", path.c_str(), error.what());
    return true;
  }
  std::fprintf(stderr, "%s: %zu faces, %zu candidate boxes grown in %.1f s\n", path.c_str(),
               candidates.mesh.faces.size(), candidates.boxes.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const std::string name = path.substr(path.find_last_of('/') + 1);
  run_configurations(name.c_str(), 0, hfb::covering_problem(candidates), configurations);
  return true;
}

struct Arguments {
  double seconds = 60.0;
  int seeds = 3, elements = 40000, sets = 2000, log_level = 0;
  bool compare = false;
  bool pruning = true;
  std::vector<std::string> models;
};

std::optional<Arguments> parse_arguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string name = argv[i];
    if (name == "--compare" || name == "--no-pruning") {
      (name == "--compare" ? a.compare : a.pruning) = name == "--compare";
      continue;
    }
    if (i + 1 >= argc) return std::nullopt;
    const char* value = argv[++i];
    if (name == "--seconds") {
      a.seconds = std::atof(value);
    } else if (name == "--seeds") {
      a.seeds = std::atoi(value);
    } else if (name == "--elements") {
      a.elements = std::atoi(value);
    } else if (name == "--sets") {
      a.sets = std::atoi(value);
    } else if (name == "--log") {
      a.log_level = std::atoi(value);
    } else if (name == "--model") {
      a.models.emplace_back(value);
    } else {
      return std::nullopt;
    }
  }
  return a;
}

int main(int argc, char** argv) {
  const std::optional<Arguments> arguments = parse_arguments(argc, argv);
  if (!arguments) {
    std::fprintf(stderr,
                 "usage: %s [--seconds S] [--seeds N] [--elements E] [--sets B] [--log L] "
                 "[--compare] [--model FILE.obj]... [--no-pruning]\n",
                 argv[0]);
    return 2;
  }
  const Arguments& a = *arguments;
  hfb::CoverOptions standard;
  standard.time_limit_seconds = a.seconds;
  standard.solver_log_level = a.log_level;
  std::vector<Configuration> configurations = {{"standard", standard}};
  if (a.compare) {
    hfb::CoverOptions count_only = standard, bare = standard, raw = standard, greedy = standard;
    count_only.tie_break = false;
    bare.tie_break = false;
    bare.driver = hfb::CbcDriver::branch_and_bound;
    raw.reduce = false;
    greedy.local_search_work = 0;
    configurations.push_back({"no_local_search", greedy});
    configurations.push_back({"no_tie_break", count_only});
    configurations.push_back({"branch_bound", bare});
    configurations.push_back({"no_reduction", raw});
  }
  print_header();
  if (!a.models.empty()) {
    for (const std::string& path : a.models) {
      if (!run_model(path, a.pruning, configurations)) return 1;
    }
    return 0;
  }
  for (int seed = 1; seed <= a.seeds; ++seed) {
    for (const bool by_normal : {false, true}) {
      hfb::SplitMix64 rng(static_cast<std::uint64_t>(seed));
      const Surface surface = lumpy_sphere(a.elements, rng);
      run_configurations(by_normal ? "normal" : "region", seed,
                         box_instance(surface, a.sets, by_normal, rng), configurations);
    }
  }
  return 0;
}
