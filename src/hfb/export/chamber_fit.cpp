#include "hfb/export/chamber_fit.hpp"

#include <cstdio>
#include <vector>

namespace hfb {
namespace {

std::string millimetres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f mm", value);
  return text;
}

// "length 300.000 mm exceeds the chamber's X 250.000 mm", for a stock extent against a limit.
std::string exceeds(const char* extent, double value, const char* limit, double bound) {
  return std::string(extent) + " " + millimetres(value) + " exceeds the chamber's " + limit + " " +
         millimetres(bound);
}

}  // namespace

ChamberFit check_chamber_fit(const Vec3& stock_mm, const Vec3& chamber_mm, double tolerance_mm) {
  const auto within = [&](double value, double bound) { return value <= bound + tolerance_mm; };
  const Vec3& s = stock_mm;
  const Vec3& c = chamber_mm;
  const bool height_fits = within(s.z(), c.z());
  const bool laid_fits = within(s.x(), c.x()) && within(s.y(), c.y());
  const bool turned_fits = within(s.x(), c.y()) && within(s.y(), c.x());
  ChamberFit fit;
  fit.fits_as_laid = height_fits && laid_fits;
  fit.fits_turned = height_fits && turned_fits;
  std::vector<std::string> reasons;
  if (!height_fits) reasons.push_back(exceeds("height", s.z(), "Z", c.z()));
  if (!laid_fits && !turned_fits) {
    // One broken limit for each way round: the footprint's length is its X as laid, its Y turned.
    const std::string as_laid = !within(s.x(), c.x()) ? exceeds("length", s.x(), "X", c.x())
                                                      : exceeds("width", s.y(), "Y", c.y());
    const std::string turned = !within(s.y(), c.x()) ? exceeds("width", s.y(), "X", c.x())
                                                     : exceeds("length", s.x(), "Y", c.y());
    reasons.push_back("footprint " + millimetres(s.x()) + " x " + millimetres(s.y()) +
                      " fits the tray neither way round (" + as_laid + " as laid; " + turned +
                      " turned)");
  }
  for (const std::string& reason : reasons) {
    fit.reason += (fit.reason.empty() ? "" : ", and ") + reason;
  }
  return fit;
}

}  // namespace hfb
