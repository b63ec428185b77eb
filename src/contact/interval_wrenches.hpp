#pragma once
// Enclosures of a point's exact primitive wrenches without rationals: the contact enclosed from
// the mesh's doubles (GraspObject::contact<Interval>), the generator of contact/generator.hpp on
// intervals (IntervalRoots) and the wrench map (docs/design.md sections 1, 2 and 5, P5.6). Every
// interval contains the value the exact path computes in rationals; a choice the intervals
// cannot certify gives no answer, and the caller decides exactly. The filters of region growing
// and of the batch quality start from these.

#include <vector>

#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/grasp_object.hpp"
#include "contact/generator.hpp"

namespace certgrasp::internal {

class IntervalWrenches {
public:
  /// Encloses the model's constants and the torque frame; must run outside
  /// CGAL::Protect_FPU_rounding. The object and the model must outlive this.
  IntervalWrenches(const GraspObject& object, const ContactModel& model);

  /// Appends enclosures of the exact primitive wrenches of point `index` to `out`; false (and
  /// `out` unchanged) when the generator cannot certify a choice. Must run under
  /// CGAL::Protect_FPU_rounding<true>.
  bool append(int index, std::vector<Wrench<Interval>>& out) const;

private:
  const GraspObject& object_;
  const ContactModel& model_;
  GeneratorTerms<Interval> terms_;
  Vec3<Interval> center_;
  Interval inv_rho_;
};

}  // namespace certgrasp::internal
