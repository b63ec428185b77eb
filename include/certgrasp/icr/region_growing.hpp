#pragma once
/// @file
/// Region growing of Algorithm 1 (paper step 4b-4d): breadth-first search from the starting
/// contact over the object's neighbour graph, keeping the points that pass the inclusion rule.

#include <cstddef>
#include <vector>

#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/point_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/icr/search_zones.hpp"
#include "certgrasp/run_control.hpp"

namespace certgrasp {

/// Counters of one region's growth (the workspace side; the object is only read).
struct GrowthStats {
  std::size_t points_tested = 0;
  std::size_t points_skipped = 0;  ///< zero-normal (degenerate) points never join
  ZoneTestCounters zone_tests;     ///< exact mode: zone tests and those the double filters left to rationals
  std::size_t points_exact = 0;    ///< exact mode: points the interval filter left to the exact path
};

/// Whether point `index` passes contact i's rule.
template <class T>
bool point_in_zone(const GraspObject& object, const ContactModel& model, const SearchZones<T>& zones,
                   int contact, int index);

/// ICR_i grown from `start` (a point index). The start is kept without testing when
/// `keep_start` (docs/design.md section 4: no position uncertainty), otherwise it must pass the rule
/// and the region is empty when it does not. Returns point indices in BFS order, start first.
/// `control` is polled per tested point (stage "region <contact + 1>", done = points tested);
/// throws Cancelled when its token asks, InputError for a start out of range. `stats`, if given,
/// receives this growth's counters (overwritten, also when the start fails).
template <class T>
std::vector<int> grow_region(const GraspObject& object, const ContactModel& model,
                             const SearchZones<T>& zones, int contact, int start, bool keep_start,
                             GrowthStats* stats = nullptr, const RunControl& control = {});

}  // namespace certgrasp
