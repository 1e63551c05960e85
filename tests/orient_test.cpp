#include "hfb/orient/orient.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "hfb/core/error.hpp"
#include "hfb/orient/nelder_mead.hpp"
#include "hfb/orient/normal_set.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/orient/search.hpp"

#include "support/meshes.hpp"

namespace hfb {
namespace {

constexpr double pi = std::numbers::pi;

// The surface of the box [lo, hi] with an n x n grid of quads on each side, outward faces.
Mesh box_surface(const Vec3& lo, const Vec3& hi, int n = 1) {
  Mesh mesh;
  for (int k = 0; k < 3; ++k) {
    for (const int sign : {1, -1}) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const int base = static_cast<int>(mesh.vertices.size());
      for (int u = 0; u <= n; ++u) {
        for (int v = 0; v <= n; ++v) {
          Vec3 p;
          p[k] = sign > 0 ? hi[k] : lo[k];
          p[i] = lo[i] + (hi[i] - lo[i]) * u / n;
          p[j] = lo[j] + (hi[j] - lo[j]) * v / n;
          mesh.vertices.push_back(p);
        }
      }
      const auto at = [&](int u, int v) { return base + u * (n + 1) + v; };
      for (int u = 0; u < n; ++u) {
        for (int v = 0; v < n; ++v) {
          // e_i x e_j = e_k: counter-clockwise in (i, j) faces +k.
          if (sign > 0) {
            mesh.faces.push_back({at(u, v), at(u + 1, v), at(u + 1, v + 1)});
            mesh.faces.push_back({at(u, v), at(u + 1, v + 1), at(u, v + 1)});
          } else {
            mesh.faces.push_back({at(u, v), at(u + 1, v + 1), at(u + 1, v)});
            mesh.faces.push_back({at(u, v), at(u, v + 1), at(u + 1, v + 1)});
          }
        }
      }
    }
  }
  return mesh;
}

// Latitude-longitude sphere: normals in every direction.
Mesh uv_sphere(int rings, int segments) {
  Mesh mesh;
  mesh.vertices.emplace_back(0, 0, -1);
  for (int i = 1; i < rings; ++i) {
    const double polar = pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double azimuth = 2.0 * pi * j / segments;
      mesh.vertices.emplace_back(std::sin(polar) * std::cos(azimuth),
                                 std::sin(polar) * std::sin(azimuth), -std::cos(polar));
    }
  }
  mesh.vertices.emplace_back(0, 0, 1);
  const int top = static_cast<int>(mesh.vertices.size()) - 1;
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    mesh.faces.push_back({0, ring(1, j + 1), ring(1, j)});
    mesh.faces.push_back({top, ring(rings - 1, j), ring(rings - 1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      mesh.faces.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      mesh.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  return mesh;
}

bool is_cube_rotation(const Eigen::Matrix3d& m, double tolerance) {
  for (const Eigen::Matrix3d& g : cube_rotations()) {
    if ((m - g).cwiseAbs().maxCoeff() <= tolerance) return true;
  }
  return false;
}

// Smallest rotation angle among the 24 equivalents, for comparison with the returned one.
double smallest_equivalent_angle(const Eigen::Matrix3d& rotation) {
  double smallest = pi;
  for (const Eigen::Matrix3d& g : cube_rotations()) {
    smallest = std::min(smallest, rotation_angle(g * rotation));
  }
  return smallest;
}

TEST(CubeRotations, AreTheTwentyFourProperSignedPermutations) {
  const auto& group = cube_rotations();
  EXPECT_EQ(group[0], Eigen::Matrix3d::Identity());
  for (std::size_t a = 0; a < group.size(); ++a) {
    EXPECT_EQ(group[a].determinant(), 1.0);
    EXPECT_EQ((group[a].array() != 0.0).count(), 3);
    for (std::size_t b = 0; b < group.size(); ++b) {
      if (a != b) {
        EXPECT_NE(group[a], group[b]);
      }
      EXPECT_TRUE(is_cube_rotation(group[a] * group[b], 0.0));  // closed under products
    }
  }
}

TEST(AlignmentObjective, IsExactlyOneForAnAxisAlignedBoxInAllCubeRotations) {
  const Mesh box = box_surface(Vec3(-1, 0, 2), Vec3(3, 0.5, 7), 20);
  for (const Eigen::Matrix3d& g : cube_rotations()) EXPECT_EQ(alignment_objective(box, g), 1.0);
}

TEST(AlignmentObjective, IsInvariantUnderCubeRotations) {
  const Mesh sphere = uv_sphere(20, 30);
  const Eigen::Matrix3d r = parse_rotation("17,-41,73");
  const double reference = alignment_objective(sphere, r);
  EXPECT_GT(reference, 1.3);  // a sphere is far from aligned in any orientation
  EXPECT_LT(reference, 1.6);
  for (const Eigen::Matrix3d& g : cube_rotations()) {
    EXPECT_NEAR(alignment_objective(sphere, g * r), reference, 1e-14);
  }
}

TEST(AlignmentObjective, BoxRotatedAboutAnAxisMatchesTheClosedForm) {
  // Four of six equal sides turned by 30 degrees: |cos| + |sin| each.
  const Mesh cube = box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 3);
  const double expected = (2.0 + 4.0 * (std::cos(pi / 6) + std::sin(pi / 6))) / 6.0;
  EXPECT_NEAR(alignment_objective(cube, parse_rotation("0,0,30")), expected, 1e-14);
}

TEST(AlignmentObjective, RejectsAMeshWithoutArea) {
  Mesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.faces = {{0, 1, 2}};
  EXPECT_THROW(alignment_objective(flat, Eigen::Matrix3d::Identity()), InputError);
  EXPECT_THROW(orient(Mesh{}), InputError);
}

TEST(BinnedNormals, AreExactWhereNoRotatedCoordinatePlaneCrossesACell) {
  // Normals within a few degrees of (1, 1, 1): no coordinate changes sign, so binning loses
  // nothing, however coarse.
  Mesh cap = uv_sphere(60, 60);
  std::vector<Triangle> near_diagonal;
  const Vec3 diagonal = Vec3(1, 1, 1).normalized();
  for (int f = 0; f < static_cast<int>(cap.faces.size()); ++f) {
    if (face_normal(cap, f).dot(diagonal) > std::cos(0.2)) near_diagonal.push_back(cap.faces[f]);
  }
  cap.faces = near_diagonal;
  ASSERT_GT(cap.faces.size(), 50u);
  const NormalSet exact = face_normals(cap);
  for (const int bins : {1, 4, 32}) {
    const NormalSet binned = binned_normals(exact, bins);
    EXPECT_LT(binned.size(), exact.size());
    for (const char* angles : {"0,0,0", "5,-3,2", "-8,4,10"}) {
      const Eigen::Matrix3d r = parse_rotation(angles);
      EXPECT_NEAR(alignment_objective(binned, r), alignment_objective(exact, r), 1e-13);
    }
  }
}

TEST(Search, ObjectivesBelongToTheirSampleRotations) {
  const NormalSet normals = binned_normals(face_normals(uv_sphere(16, 24)), 8);
  const SearchGrid grid{40, 7};
  const std::vector<double> objectives = search_objectives(normals, grid);
  ASSERT_EQ(objectives.size(), 280u);
  for (int i = 0; i < 280; ++i) {
    const Eigen::Matrix3d r = sample_rotation(grid, i);
    EXPECT_LT(rotation_deviation(r), 1e-14);
    EXPECT_NEAR(objectives[i], alignment_objective(normals, r), 1e-13);
  }
  for (int i = 0; i < 40; ++i) {
    const Vec3 d = fibonacci_direction(i, 40);
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    EXPECT_GT(d.z(), 0.0);
  }
}

TEST(NelderMead, FindsSmoothAndKinkedMinima) {
  const Eigen::Vector3d target(0.3, -0.2, 0.1);
  const auto smooth = [&](const Eigen::Vector3d& p) { return (p - target).squaredNorm(); };
  const auto kinked = [&](const Eigen::Vector3d& p) { return (p - target).lpNorm<1>(); };
  for (const auto& f : {std::function<double(const Eigen::Vector3d&)>(smooth),
                        std::function<double(const Eigen::Vector3d&)>(kinked)}) {
    const NelderMeadResult m = nelder_mead(f, Eigen::Vector3d::Zero(), 0.1, 1e-9, 5000);
    EXPECT_LT((m.point - target).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(m.evaluations, 5000);
  }
}

TEST(Orient, ReturnsTheIdentityExactlyForAnAxisAlignedModel) {
  const Mesh box = box_surface(Vec3(0.1, -2, 3), Vec3(1.7, 4, 3.3), 4);
  const OrientationResult result = orient(box);
  EXPECT_EQ(result.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(result.objective_before, 1.0);
  EXPECT_EQ(result.objective_after, 1.0);
  ASSERT_EQ(result.candidates.size(), 1u);  // a box has one orientation
  EXPECT_EQ(apply_rotation(box, result.rotation).vertices, box.vertices);
}

TEST(Orient, RealignsRotatedBoxes) {
  const Mesh box = box_surface(Vec3(0, 0, 0), Vec3(1, 2, 3), 2);
  for (const char* angles : {"0,0,5", "30,20,10", "45,0,0", "-70,33,151", "12.5,80,-3", "1,1,1"}) {
    SCOPED_TRACE(angles);
    const Eigen::Matrix3d known = parse_rotation(angles);
    const OrientationResult result = orient(apply_rotation(box, known));
    EXPECT_GT(result.objective_before, 1.0 + 1e-3);
    EXPECT_NEAR(result.objective_after, 1.0, 1e-12);
    EXPECT_TRUE(is_cube_rotation(result.rotation * known, 1e-12));
    EXPECT_LT(rotation_deviation(result.rotation), 1e-14);
    EXPECT_NEAR(rotation_angle(result.rotation), smallest_equivalent_angle(result.rotation), 1e-12);
  }
}

TEST(Orient, WeighsNormalsByArea) {
  // A big axis-aligned box and a tiny box turned 30 degrees about z with far more faces.
  const Mesh big = box_surface(Vec3(0, 0, 0), Vec3(10, 10, 10), 1);
  const Eigen::Matrix3d turn = parse_rotation("0,0,30");
  const Mesh tiny = apply_rotation(box_surface(Vec3(20, 0, 0), Vec3(21, 1, 1), 20), turn);
  const Mesh model = test::combined(big, tiny);
  // Counting faces instead of area would prefer aligning the tiny box.
  const auto face_count_objective = [&](const Eigen::Matrix3d& r) {
    double sum = 0.0;
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      sum += (r * face_normal(model, f)).lpNorm<1>();
    }
    return sum / static_cast<double>(model.faces.size());
  };
  ASSERT_LT(face_count_objective(turn.transpose()),
            face_count_objective(Eigen::Matrix3d::Identity()));
  const OrientationResult result = orient(model);
  EXPECT_EQ(result.rotation, Eigen::Matrix3d::Identity());
  EXPECT_LT(result.objective_after, alignment_objective(model, turn.transpose()));
}

TEST(Orient, ReturnsDistinctRankedCandidates) {
  // Two boxes 45 degrees apart about z, the first with twice the area: two minima.
  const Mesh first = box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  const Mesh second = apply_rotation(
      box_surface(Vec3(3, 0, 0), Vec3(3 + std::sqrt(0.5), std::sqrt(0.5), std::sqrt(0.5)), 2),
      parse_rotation("0,0,45"));
  const Eigen::Matrix3d tilt = parse_rotation("10,20,-35");
  OrientOptions options;
  options.candidate_count = 3;
  const OrientationResult result =
      orient(apply_rotation(test::combined(first, second), tilt), options);
  ASSERT_GE(result.candidates.size(), 2u);
  ASSERT_LE(result.candidates.size(), 3u);
  EXPECT_EQ(result.candidates[0].rotation, result.rotation);
  EXPECT_EQ(result.candidates[0].objective, result.objective_after);
  EXPECT_TRUE(is_cube_rotation(result.candidates[0].rotation * tilt, 1e-9));
  EXPECT_TRUE(
      is_cube_rotation(result.candidates[1].rotation * tilt * parse_rotation("0,0,45"), 1e-9));
  const double separation = options.min_separation_degrees * pi / 180.0;
  for (std::size_t a = 0; a < result.candidates.size(); ++a) {
    const Orientation& c = result.candidates[a];
    EXPECT_LT(rotation_deviation(c.rotation), 1e-14);
    EXPECT_DOUBLE_EQ(
        c.objective,
        alignment_objective(apply_rotation(test::combined(first, second), tilt), c.rotation));
    EXPECT_NEAR(rotation_angle(c.rotation), smallest_equivalent_angle(c.rotation), 1e-12);
    if (a > 0) {
      EXPECT_LE(result.candidates[a - 1].objective, c.objective);
    }
    for (std::size_t b = 0; b < a; ++b) {
      EXPECT_GE(angle_modulo_cube(c.rotation, result.candidates[b].rotation), separation);
    }
  }
}

TEST(Orient, IsDeterministicForAnyThreadCount) {
  const Mesh sphere = apply_rotation(uv_sphere(40, 50), parse_rotation("11,22,33"));
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return orient(sphere);
  };
  const OrientationResult one = run(1);
  for (const int threads : {1, 2, 4}) {
    const OrientationResult other = run(threads);
    EXPECT_EQ(other.rotation, one.rotation);
    EXPECT_EQ(other.objective_after, one.objective_after);
    ASSERT_EQ(other.candidates.size(), one.candidates.size());
    for (std::size_t i = 0; i < one.candidates.size(); ++i) {
      EXPECT_EQ(other.candidates[i].rotation, one.candidates[i].rotation);
    }
  }
  EXPECT_LE(one.objective_after, one.objective_before);
}

TEST(Orient, RejectsOptionsOutOfRange) {
  const Mesh box = box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
  OrientOptions options;
  options.direction_samples = 0;
  EXPECT_THROW(orient(box, options), UsageError);
  options = {};
  options.candidate_count = options.refinement_starts + 2;
  EXPECT_THROW(orient(box, options), UsageError);
  options = {};
  options.tolerance_degrees = 0.0;
  try {
    orient(box, options);
    ADD_FAILURE() << "accepted a zero tolerance";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "orientation option tolerance_degrees = 0 is outside its range (0, 1]");
  }
}

TEST(ParseRotation, ReadsAnglesAboutXThenYThenZ) {
  Eigen::Matrix3d quarter_z;
  quarter_z << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_EQ(parse_rotation("0,0,90"), quarter_z);  // exact for multiples of 90 degrees
  EXPECT_EQ(parse_rotation("0, 0, -270"), quarter_z);
  EXPECT_EQ(parse_rotation("+0,0,+90"), quarter_z);
  EXPECT_EQ(parse_rotation("0,0,0"), Eigen::Matrix3d::Identity());
  // About x first: x stays, then the quarter turn about z takes it to y.
  EXPECT_EQ(parse_rotation("90,0,90") * Vec3::UnitX(), Vec3::UnitY());
  const auto about = [](double degrees, const Vec3& axis) {
    return Eigen::AngleAxisd(degrees * pi / 180.0, axis).toRotationMatrix();
  };
  const Eigen::Matrix3d expected =
      about(10, Vec3::UnitZ()) * about(20, Vec3::UnitY()) * about(30, Vec3::UnitX());
  EXPECT_LT((parse_rotation("30,20,10") - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ParseRotation, ReadsRowMajorMatrices) {
  EXPECT_EQ(parse_rotation("1,0,0,0,1,0,0,0,1"), Eigen::Matrix3d::Identity());
  Eigen::Matrix3d quarter_x;
  quarter_x << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_EQ(parse_rotation("1,0,0, 0,0,-1, 0,1,0"), quarter_x);
  // Seven significant digits pass and are made an exact rotation.
  const Eigen::Matrix3d rounded = parse_rotation("0.8660254,-0.5,0,0.5,0.8660254,0,0,0,1");
  EXPECT_LT(rotation_deviation(rounded), 1e-15);
  EXPECT_LT((rounded - parse_rotation("0,0,30")).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(ParseRotation, RejectsWhatIsNoRotation) {
  const auto message = [](const std::string& text) {
    try {
      parse_rotation(text);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("1,x,3").find("'x' is not a finite number"), std::string::npos);
  EXPECT_NE(message("nan,0,0").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("1,2,").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("+-1,0,0").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("1,2").find("got 2 numbers"), std::string::npos);
  EXPECT_NE(message("1,2,3,4").find("got 4 numbers"), std::string::npos);
  EXPECT_NE(message("-1,0,0,0,1,0,0,0,1").find("reflection"), std::string::npos);
  EXPECT_NE(message("2,0,0,0,2,0,0,0,2").find("not a rotation"), std::string::npos);
  EXPECT_NE(message("1,0,0,0,1,0,0,0,1.00001").find("not a rotation"), std::string::npos);
}

TEST(ApplyRotation, MapsPointsAndIsUndoneByTheInverse) {
  const Mesh sphere = uv_sphere(8, 10);
  const Eigen::Matrix3d r = parse_rotation("-20,35,170");
  const Mesh turned = apply_rotation(sphere, r);
  EXPECT_EQ(turned.faces, sphere.faces);
  EXPECT_LT((turned.vertices[3] - r * sphere.vertices[3]).norm(), 1e-15);
  const Mesh back = apply_inverse_rotation(turned, r);
  for (std::size_t i = 0; i < sphere.vertices.size(); ++i) {
    EXPECT_LT((back.vertices[i] - sphere.vertices[i]).norm(), 1e-15);
  }
  // Signed permutations move coordinates without rounding.
  for (const Eigen::Matrix3d& g : cube_rotations()) {
    EXPECT_EQ(apply_inverse_rotation(apply_rotation(sphere, g), g).vertices, sphere.vertices);
  }
}

TEST(ClosestToIdentity, PicksTheSmallestEquivalentRotation) {
  const Eigen::Matrix3d small = parse_rotation("3,-4,5");
  for (const Eigen::Matrix3d& g : cube_rotations()) {
    EXPECT_LT((closest_to_identity(g * small) - small).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(angle_modulo_cube(g * small, small), 0.0, 1e-7);
  }
  EXPECT_NEAR(angle_modulo_cube(parse_rotation("0,0,30"), Eigen::Matrix3d::Identity()), pi / 6,
              1e-15);
}

}  // namespace
}  // namespace hfb
