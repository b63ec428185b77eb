#pragma once
// Facet-for-facet comparison of two hulls, shared by the hull, closure and run-control tests, and
// the oracle's status in the library's terms.

#include <gtest/gtest.h>

#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/quality/closure.hpp"
#include "oracle/brute_force_hull.hpp"

namespace certgrasp::test_support {

/// The same facets in the same order: normals, offsets and incidences equal.
template <class T>
void expect_same_facets(const ConvexHull<T>& got, const ConvexHull<T>& ref) {
  ASSERT_EQ(got.facets.size(), ref.facets.size());
  for (std::size_t k = 0; k < ref.facets.size(); ++k) {
    EXPECT_EQ(got.facets[k].normal, ref.facets[k].normal) << "facet " << k;
    EXPECT_EQ(got.facets[k].offset, ref.facets[k].offset) << "facet " << k;
    EXPECT_EQ(got.facets[k].on_facet, ref.facets[k].on_facet) << "facet " << k;
  }
}

/// The library's status for the brute-force oracle's (tests/oracle/brute_force_hull.hpp).
inline ClosureStatus from_oracle(oracle::Status s) {
  switch (s) {
    case oracle::Status::interior: return ClosureStatus::interior;
    case oracle::Status::boundary: return ClosureStatus::boundary;
    case oracle::Status::outside: return ClosureStatus::outside;
    case oracle::Status::degenerate: return ClosureStatus::degenerate;
  }
  return ClosureStatus::degenerate;
}

}  // namespace certgrasp::test_support
