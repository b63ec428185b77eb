#include "contact/interval_wrenches.hpp"

namespace certgrasp::internal {

IntervalWrenches::IntervalWrenches(const GraspObject& object, const ContactModel& model)
    : object_(object), model_(model), terms_(generator_terms<IntervalRoots>(model)) {
  const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
  for (int i = 0; i < 3; ++i) center_[i] = enclose(frame.center[i]);
  inv_rho_ = enclose(Exact(1) / frame.rho);
}

bool IntervalWrenches::append(int index, std::vector<Wrench<Interval>>& out) const {
  const Contact<Interval> c = object_.contact<Interval>(index);
  const auto prims = generate_primitives<IntervalRoots>(c.normal, model_, terms_);
  if (!prims) return false;
  const Vec3<Interval> r = c.point - center_;
  for (std::size_t j = 0; j < prims->forces.size(); ++j)
    out.push_back(contact_wrench(r, prims->forces[j], prims->torsion[j], c.normal, inv_rho_));
  return true;
}

}  // namespace certgrasp::internal
