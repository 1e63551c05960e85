// A block laid for milling (paper Fig. 4e): turned so that its milling direction is +Z, its
// base on z = 0 and the corner of its stock (bounding box) at the origin, in millimetres, so
// that x, y, z >= 0. The turn is a signed permutation of the milling frame's axes (the block
// stays axis-aligned); which of the four quarter turns about Z is chosen: the one that fits the
// chamber as laid when there is a chamber and only one fits, otherwise the one that puts the
// longer side of the footprint along X.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "hfb/core/geometry.hpp"
#include "hfb/core/units.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// The turn that maps `direction` to +Z: a signed permutation matrix with determinant +1
/// (rows: the turned frame's X, Y, Z as milling-frame axes).
Eigen::Matrix3d upright_turn(Direction direction);

struct FabricationPose {
  /// Milling frame -> fabrication axes, p_fab = scale * turn * p_milling + offset_mm; a signed
  /// permutation matrix with determinant +1 that maps the milling direction to +Z.
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  double scale = 1.0;             ///< millimetres per model unit
  Vec3 offset_mm = Vec3::Zero();  ///< puts the stock's corner at the origin
  Vec3 stock_mm = Vec3::Zero();   ///< (X, Y, Z) of the stock: the block's bounding box
  /// Fabrication pose (mm) -> the block's place in the assembly: the input frame scaled to
  /// millimetres, p_assembly_mm = millimetres_per_unit * p_input = to_assembly_mm * (p_fab, 1).
  /// Rigid: rotation (rotation^T * turn^T) and translation.
  Eigen::Matrix4d to_assembly_mm = Eigen::Matrix4d::Identity();
};

/// The pose of `block` (in the milling frame, model units), milled along `direction`.
/// `rotation` is the model's input -> milling frame rotation (Decomposition::rotation);
/// `chamber_mm` the machine's work volume (X, Y, Z), if any, with `chamber_tolerance_mm`
/// as in check_chamber_fit.
FabricationPose fabrication_pose(const Mesh& block, Direction direction,
                                 const Eigen::Matrix3d& rotation, Unit unit,
                                 const std::optional<Vec3>& chamber_mm = std::nullopt,
                                 double chamber_tolerance_mm = 0.0);

/// `block` (milling frame, model units) in its fabrication pose, millimetres. Vertices on the
/// base plane get z = 0 exactly and the stock's lowest x and y are exactly 0.
Mesh apply_pose(const Mesh& block, const FabricationPose& pose);

/// A block as the assembly files (3MF, glTF) hold it: milled in its pose, placed by a transform.
struct LaidBlock {
  std::string name;                        ///< "block-07"
  Direction direction = Direction::pos_z;  ///< milling direction, milling frame
  Mesh mesh_mm;                            ///< apply_pose of the block
  Eigen::Matrix4d to_assembly_mm = Eigen::Matrix4d::Identity();  ///< FabricationPose's
};

}  // namespace hfb
