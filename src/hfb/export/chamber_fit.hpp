// Whether a block's stock fits the machine's work volume (--chamber X,Y,Z): its height (Z in
// the fabrication pose) at most the chamber's Z, its footprint within X by Y either way round
// on the tray.
#pragma once

#include <string>

#include "hfb/core/geometry.hpp"

namespace hfb {

struct ChamberFit {
  bool fits_as_laid = false;  ///< stock X <= chamber X, stock Y <= chamber Y, stock Z <= chamber Z
  bool fits_turned = false;   ///< the same with the stock turned a quarter turn on the tray
  /// Empty when the stock fits one way or the other; otherwise which extent exceeds which
  /// limit, e.g. "height 120 mm exceeds the chamber's Z 100 mm".
  std::string reason;

  [[nodiscard]] bool fits() const { return fits_as_laid || fits_turned; }
};

/// `stock_mm` and `chamber_mm` are (X, Y, Z) in millimetres; an extent may exceed its limit by
/// `tolerance_mm` (>= 0, absorbs rounding of blocks grown exactly to the chamber's size).
ChamberFit check_chamber_fit(const Vec3& stock_mm, const Vec3& chamber_mm, double tolerance_mm);

}  // namespace hfb
