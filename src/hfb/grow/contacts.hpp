// Points and edges where the surface touches an axis-aligned plane from one side with empty
// space between its faces: the lowest point of a cavity or of a bowl, the bottom edge of a
// groove. The solid on that side of such a plane touches itself there, so a block bounded by
// the plane would have a pinched vertex or edge, which is no 2-manifold (docs/grow.md,
// "Touching points"). Candidate boxes are moved a hair off these planes.
#pragma once

#include <array>
#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/grow/obstacles.hpp"
#include "hfb/grow/size_limits.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// A vertex (a == b) or an edge of the surface lying in the plane {p : p[axis] = a[axis]},
/// every other point of its faces strictly on the `side` of it (+1: greater coordinates), and
/// those faces turned towards each other: outside the solid is between them.
struct ConcaveContact {
  Vec3 a, b;
  int axis = 0;
  int side = 1;
};

/// The concave contacts of a closed, outward, manifold mesh, per axis sorted by coordinate.
class ConcaveContacts {
 public:
  ConcaveContacts() = default;
  explicit ConcaveContacts(const Mesh& mesh);

  [[nodiscard]] std::size_t size() const;
  /// Whether a contact lies in the face of `box` on `axis` at `box_side` (+1: hi, -1: lo),
  /// within the face's closed rectangle, and opens towards the box's inside: the solid in the
  /// box would touch itself there.
  [[nodiscard]] bool pinches(const Box& box, int axis, int box_side) const;
  /// Whether a contact lies in that face and opens away from the box: a box on the far side
  /// bounded by the same plane would be pinched.
  [[nodiscard]] bool pinches_beyond(const Box& box, int axis, int box_side) const;

 private:
  [[nodiscard]] bool touches(const Box& box, int axis, int box_side, int opening) const;

  std::array<std::vector<ConcaveContact>, 3> by_axis_;  ///< sorted by the plane's coordinate
};

/// How far a box face is moved off a contact's plane: a fraction of the solid's bounding-box
/// diagonal (a ten-thousandth of a millimetre on a metre-sized part). Far above the
/// validator's plane tolerance (1e-9) and far below its coverage tolerance (1e-6).
constexpr double contact_clearance = 1e-7;

/// `box` (valid for `d`) with every face that lies in the plane of a contact opening into the
/// box moved outwards by `clearance` (model units), if the box stays valid (checked exactly
/// against `obstacles` and `limits`); a face that cannot move stays. Growing, it still covers
/// what it covered.
Box clear_pinches(const Box& box, Direction d, const ConcaveContacts& contacts,
                  const ObstacleSet& obstacles, const SizeLimits& limits, double clearance);

/// clear_pinches, then every face in the plane of a contact opening away from the box moved
/// inwards by `clearance`, so that no box bounded by that plane is pinched either. Shrinking may
/// uncover faces: the caller keeps the result only if the box covers what it covered.
Box clear_contacts(const Box& box, Direction d, const ConcaveContacts& contacts,
                   const ObstacleSet& obstacles, const SizeLimits& limits, double clearance);

}  // namespace hfb
