#include "hfb/export/fabrication_pose.hpp"

#include "hfb/export/chamber_fit.hpp"

namespace hfb {
namespace {

// A quarter turn about Z: (x, y) -> (-y, x).
Eigen::Matrix3d quarter_turn() {
  Eigen::Matrix3d q;
  q << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return q;
}

// The block's bounding box with the turn applied, in millimetres.
Box turned_box(const Mesh& block, const Eigen::Matrix3d& turn, double scale) {
  Box box;
  for (const Triangle& f : block.faces) {
    for (int v : f) box.extend(scale * (turn * block.vertices[v]));
  }
  return box;
}

// Lay the footprint's longer side along X, unless only the other way round fits the chamber.
bool turn_on_tray(const Vec3& stock_mm, const std::optional<Vec3>& chamber_mm,
                  double tolerance_mm) {
  if (chamber_mm) {
    const ChamberFit fit = check_chamber_fit(stock_mm, *chamber_mm, tolerance_mm);
    if (fit.fits_as_laid != fit.fits_turned) return fit.fits_turned;
  }
  return stock_mm.y() > stock_mm.x();
}

}  // namespace

// Cyclic axes (axis + 1, axis + 2, axis) keep the determinant +1; a negative direction flips
// Z and Y together.
Eigen::Matrix3d upright_turn(Direction direction) {
  const int axis = axis_of(direction);
  const double sign = sign_of(direction);
  Eigen::Matrix3d turn = Eigen::Matrix3d::Zero();
  turn(0, (axis + 1) % 3) = 1.0;
  turn(1, (axis + 2) % 3) = sign;
  turn(2, axis) = sign;
  return turn;
}

FabricationPose fabrication_pose(const Mesh& block, Direction direction,
                                 const Eigen::Matrix3d& rotation, Unit unit,
                                 const std::optional<Vec3>& chamber_mm,
                                 double chamber_tolerance_mm) {
  FabricationPose pose;
  pose.scale = millimetres_per_unit(unit);
  pose.turn = upright_turn(direction);
  Box box = turned_box(block, pose.turn, pose.scale);
  if (turn_on_tray(box.extent(), chamber_mm, chamber_tolerance_mm)) {
    pose.turn = quarter_turn() * pose.turn;
    box = turned_box(block, pose.turn, pose.scale);
  }
  pose.offset_mm = -box.lo;
  pose.stock_mm = box.extent();
  const Eigen::Matrix3d back = rotation.transpose() * pose.turn.transpose();
  pose.to_assembly_mm.topLeftCorner<3, 3>() = back;
  pose.to_assembly_mm.topRightCorner<3, 1>() = -back * pose.offset_mm;
  return pose;
}

Mesh apply_pose(const Mesh& block, const FabricationPose& pose) {
  Mesh laid = block;
  // Turning and scaling first, then subtracting the box's corner: the lowest coordinates are
  // then exactly 0 (x - x = 0), whatever the rounding of the scale.
  for (Vec3& v : laid.vertices) v = pose.scale * (pose.turn * v) + pose.offset_mm;
  return laid;
}

}  // namespace hfb
