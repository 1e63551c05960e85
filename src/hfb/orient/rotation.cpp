#include "hfb/orient/rotation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

std::array<Eigen::Matrix3d, 24> make_cube_rotations() {
  std::array<Eigen::Matrix3d, 24> rotations;
  std::size_t count = 0;
  std::array<int, 3> permutation = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row) g(row, permutation[row]) = (signs >> row) & 1 ? -1.0 : 1.0;
      if (g.determinant() > 0.0) rotations[count++] = g;
    }
  } while (std::next_permutation(permutation.begin(), permutation.end()));
  return rotations;
}

/// Index of the cube rotation g maximising trace(q g^T), i.e. minimising the angle of q g^T.
std::size_t nearest_cube_rotation(const Eigen::Matrix3d& q) {
  const auto& group = cube_rotations();
  std::size_t best = 0;
  double best_trace = -4.0;
  for (std::size_t i = 0; i < group.size(); ++i) {
    const double trace = (q.array() * group[i].array()).sum();
    if (trace > best_trace) {
      best_trace = trace;
      best = i;
    }
  }
  return best;
}

Mesh transform_vertices(const Mesh& mesh, const Eigen::Matrix3d& matrix) {
  Mesh result = mesh;
  if (matrix == Eigen::Matrix3d::Identity()) return result;
  for (Vec3& p : result.vertices) p = matrix * p;
  return result;
}

/// cos and sin of an angle in degrees, exact for multiples of 90 degrees.
std::pair<double, double> cos_sin_degrees(double degrees) {
  double reduced = std::fmod(degrees, 360.0);
  if (reduced < 0.0) reduced += 360.0;
  if (reduced == 0.0) return {1.0, 0.0};
  if (reduced == 90.0) return {0.0, 1.0};
  if (reduced == 180.0) return {-1.0, 0.0};
  if (reduced == 270.0) return {0.0, -1.0};
  const double radians = degrees * std::numbers::pi / 180.0;
  return {std::cos(radians), std::sin(radians)};
}

/// Rotation about coordinate axis `axis` by `degrees`, right-handed.
Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  const auto [c, s] = cos_sin_degrees(degrees);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(i, i) = c;
  r(i, j) = -s;
  r(j, i) = s;
  r(j, j) = c;
  return r;
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

[[noreturn]] void throw_not_a_number(const std::string& text, const std::string& item) {
  throw UsageError("--rotation '" + text + "': '" + item +
                   "' is not a finite number; give \"rx,ry,rz\" in degrees or 9 "
                   "comma-separated matrix entries, row by row");
}

/// A finite number, optionally with a leading '+', and nothing else.
double parse_number(const std::string& text, const std::string& item) {
  const char* first = item.data() + (item.size() > 1 && item[0] == '+' && item[1] != '-' ? 1 : 0);
  const char* last = item.data() + item.size();
  double value = 0.0;
  const auto [end, error] = std::from_chars(first, last, value);
  if (item.empty() || error != std::errc() || end != last || !std::isfinite(value)) {
    throw_not_a_number(text, item);
  }
  return value;
}

std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> numbers;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    numbers.push_back(parse_number(text, trimmed(text.substr(start, comma - start))));
    if (comma == std::string::npos) return numbers;
    start = comma + 1;
  }
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& matrix) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(matrix, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Eigen::Matrix3d checked_matrix(const std::vector<double>& entries, const std::string& text) {
  Eigen::Matrix3d matrix;
  for (int k = 0; k < 9; ++k) matrix(k / 3, k % 3) = entries[k];
  constexpr double tolerance = 1e-6;
  if (matrix.determinant() < 0.0) {
    throw UsageError("--rotation '" + text +
                     "': the matrix has a negative determinant (a reflection, which would turn "
                     "the model inside out); give a rotation, determinant +1");
  }
  const double deviation = rotation_deviation(matrix);
  if (deviation > tolerance) {
    std::ostringstream message;
    message << "--rotation '" << text << "': the matrix is not a rotation: R R^T or det R "
            << "deviates from the identity by " << std::setprecision(3) << deviation
            << " (tolerance 1e-6); give orthonormal rows with at least 7 significant digits, "
            << "or three angles \"rx,ry,rz\" in degrees";
    throw UsageError(message.str());
  }
  return deviation > 1e-12 ? nearest_rotation(matrix) : matrix;
}

}  // namespace

const std::array<Eigen::Matrix3d, 24>& cube_rotations() {
  static const std::array<Eigen::Matrix3d, 24> rotations = make_cube_rotations();
  return rotations;
}

double rotation_angle(const Eigen::Matrix3d& rotation) {
  // Through the quaternion: accurate for small angles, unlike acos of the trace.
  const Eigen::Quaterniond q(rotation);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

double angle_modulo_cube(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2) {
  const Eigen::Matrix3d q = r1 * r2.transpose();
  return rotation_angle(q * cube_rotations()[nearest_cube_rotation(q)].transpose());
}

Eigen::Matrix3d closest_to_identity(const Eigen::Matrix3d& rotation) {
  // trace(g R) = sum(g^T .* R), so the nearest g^T to R gives the smallest angle of g R.
  return cube_rotations()[nearest_cube_rotation(rotation)].transpose() * rotation;
}

Mesh apply_rotation(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  return transform_vertices(mesh, rotation);
}

Mesh apply_inverse_rotation(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  return transform_vertices(mesh, rotation.transpose());
}

double rotation_deviation(const Eigen::Matrix3d& matrix) {
  const double orthogonality =
      (matrix * matrix.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return std::max(orthogonality, std::abs(matrix.determinant() - 1.0));
}

Eigen::Matrix3d parse_rotation(const std::string& text) {
  const std::vector<double> numbers = parse_numbers(text);
  if (numbers.size() == 3) {
    return axis_rotation(2, numbers[2]) * axis_rotation(1, numbers[1]) *
           axis_rotation(0, numbers[0]);
  }
  if (numbers.size() == 9) return checked_matrix(numbers, text);
  throw UsageError("--rotation '" + text + "': got " + std::to_string(numbers.size()) +
                   " numbers; give 3 angles in degrees \"rx,ry,rz\" (about x, then y, then z) "
                   "or the 9 entries of a rotation matrix, row by row");
}

}  // namespace hfb
