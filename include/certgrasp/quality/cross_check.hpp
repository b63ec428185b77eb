#pragma once
/// @file
/// Runs the exact and the float path on the same wrenches and reports where they disagree:
/// the float path sees the wrenches rounded to double, as every double-precision tool does.

#include <string>
#include <vector>

#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/quality/closure.hpp"

namespace certgrasp {

struct CrossCheck {
  ClosureResult<Exact> exact;
  ClosureResult<Float> floating;
  bool float_failed = false;          ///< the float engine threw (message in float_error)
  std::string float_error;
  std::vector<std::string> disagreements;  ///< empty when both agree
  bool agree() const { return disagreements.empty(); }
};

/// Exact vs float on `wrenches`. Qualities disagree when |Q_float - Q_exact| > relative_tolerance
/// * max(Q_exact, 1e-300); statuses, ranks and facet counts are compared as they are. Throws
/// InputError when relative_tolerance is negative or not finite.
CrossCheck cross_check(const std::vector<Wrench<Exact>>& wrenches, double relative_tolerance = 1e-9);

/// Exact vs float on the certified primitive wrenches (eq. 2) of the grasp `contacts` (point
/// indices of `object`) under `model`. Throws InputError for an index out of range or a bad
/// relative_tolerance and GeometryError for a contact with a zero normal.
CrossCheck cross_check(const GraspObject& object, const std::vector<int>& contacts, const ContactModel& model,
                       double relative_tolerance = 1e-9);

}  // namespace certgrasp
