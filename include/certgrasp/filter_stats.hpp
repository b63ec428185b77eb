#pragma once
/// @file
/// What the `filtered` arithmetic mode did (docs/design.md section 5): how many sign decisions the
/// double filter proved, how many fell back to exact rationals, and whether a whole convex hull
/// fell back to the exact engine because the double hull could not be certified.

#include <cstddef>
#include <string>

namespace certgrasp {

struct FilterStats {
  std::size_t filtered = 0;        ///< decisions proved in double (error bound below |value|)
  std::size_t exact_fallbacks = 0;  ///< decisions the filter left to exact rationals
  std::size_t hulls = 0;           ///< hulls computed by the filtered engine
  std::size_t hull_fallbacks = 0;  ///< of those, rebuilt by the exact engine
  std::size_t exact_planes = 0;    ///< facet hyperplanes made in integers
  std::size_t interval_facets = 0;  ///< facets certified from interval enclosures alone
  std::string hull_fallback_reason;  ///< why the last fallback happened, empty if none

  FilterStats& operator+=(const FilterStats& o) {
    filtered += o.filtered;
    exact_fallbacks += o.exact_fallbacks;
    hulls += o.hulls;
    hull_fallbacks += o.hull_fallbacks;
    exact_planes += o.exact_planes;
    interval_facets += o.interval_facets;
    if (!o.hull_fallback_reason.empty()) hull_fallback_reason = o.hull_fallback_reason;
    return *this;
  }
};

}  // namespace certgrasp
