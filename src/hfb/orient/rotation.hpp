// Rotations for the orientation stage (paper 4.1): the 24 rotations of the cube, which leave
// the alignment objective unchanged, distances between orientations modulo them, applying a
// rotation to a mesh, and reading a rotation given by hand (--rotation).
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// The 24 signed permutation matrices with determinant +1 (the cube's rotation group); the
/// identity comes first.
const std::array<Eigen::Matrix3d, 24>& cube_rotations();

/// Rotation angle of a rotation matrix, radians in [0, pi].
double rotation_angle(const Eigen::Matrix3d& rotation);

/// Smallest angle (radians) between r1 and any rotation g r2, g a cube rotation: 0 when the
/// two orientations are the same. At most about 62.8 degrees.
double angle_modulo_cube(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2);

/// Among the 24 rotations g r, the one with the smallest rotation angle (the first such in
/// cube_rotations() order on ties): the same orientation without needless turning over.
Eigen::Matrix3d closest_to_identity(const Eigen::Matrix3d& rotation);

/// Vertices mapped by p' = R p; faces unchanged. Bit-exact for signed permutation matrices.
Mesh apply_rotation(const Mesh& mesh, const Eigen::Matrix3d& rotation);
/// Vertices mapped by p = R^T p', undoing apply_rotation (up to rounding unless R is a signed
/// permutation).
Mesh apply_inverse_rotation(const Mesh& mesh, const Eigen::Matrix3d& rotation);

/// Largest deviation (absolute, per entry) of a matrix to be a rotation: max |R R^T - I| and
/// |det R - 1|.
double rotation_deviation(const Eigen::Matrix3d& matrix);

/// Reads a rotation given on the command line:
///  - "rx,ry,rz": angles in degrees, applied about x, then y, then z (R = Rz Ry Rx); exact for
///    multiples of 90 degrees;
///  - nine comma-separated numbers: the row-major matrix, which must be a rotation within
///    1e-6 (rotation_deviation); it is then projected to the nearest exact rotation unless it
///    already is one to 1e-12, so that R^T is its inverse.
/// Throws UsageError saying what is wrong.
Eigen::Matrix3d parse_rotation(const std::string& text);

}  // namespace hfb
