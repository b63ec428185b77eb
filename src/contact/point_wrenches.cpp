#include "certgrasp/contact/point_wrenches.hpp"

#include "certgrasp/errors.hpp"
#include "contact/point_wrench_cache.hpp"

namespace certgrasp {

namespace {

// The one text of a point's wrenches; `mu_scale` (if given) receives the generator's scale.
template <class T>
std::vector<Wrench<T>> wrenches_at(const GraspObject& object, const ContactModel& model,
                                   const TorqueFrame<T>& frame, int index, Exact* mu_scale) {
  const Contact<T> c = object.contact<T>(index);
  const ContactPrimitives<T> prims = contact_primitives<T>(c.normal, model);
  WrenchSet<T> set;
  append_contact_wrenches(c, prims, frame, 0, set);
  if (mu_scale) *mu_scale = prims.mu_scale;
  return std::move(set.wrenches);
}

}  // namespace

template <class T>
std::vector<Wrench<T>> point_wrenches(const GraspObject& object, const ContactModel& model, int index) {
  return wrenches_at(object, model, object.torque_frame<T>(), index, nullptr);
}

namespace internal {

template <class T>
PointWrenchCache<T>::PointWrenchCache(const GraspObject& object, const ContactModel& model)
    : object_(object), model_(model), frame_(object.torque_frame<T>()), entries_(object.num_points()) {}

template <class T>
const typename PointWrenchCache<T>::Entry& PointWrenchCache<T>::entry(int index) {
  CERTGRASP_ASSERT(index >= 0 && static_cast<std::size_t>(index) < entries_.size(),
                   "point index out of range in the wrench cache");
  auto& slot = entries_[static_cast<std::size_t>(index)];
  if (!slot) {
    Entry e;
    e.wrenches = wrenches_at(object_, model_, frame_, index, &e.mu_scale);
    slot = std::move(e);
  }
  return *slot;
}

template <class T>
const std::vector<Wrench<T>>& PointWrenchCache<T>::wrenches(int index) {
  return entry(index).wrenches;
}

template <class T>
const Exact& PointWrenchCache<T>::mu_scale(int index) {
  return entry(index).mu_scale;
}

template class PointWrenchCache<Exact>;
template class PointWrenchCache<Float>;

}  // namespace internal

template std::vector<Wrench<Exact>> point_wrenches<Exact>(const GraspObject&, const ContactModel&, int);
template std::vector<Wrench<Float>> point_wrenches<Float>(const GraspObject&, const ContactModel&, int);

}  // namespace certgrasp
