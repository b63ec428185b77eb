#pragma once
/// @file
/// The primitive wrenches of one point of an object (docs/design.md sections 1-2; paper eq. 2):
/// the generator of contact_primitives placed at the point, in the object's torque frame. Both
/// consumers take them from here: the ICR region growing (one point at a time) and the grasp
/// synthesis (through its per-point cache, src/contact/point_wrench_cache.hpp, since a climb
/// evaluates the same points many times).

#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// The wrenches of the object's point `index` under `model` (primitives x 6), exactly the ones
/// primitive_wrenches gives a grasp holding that point. Throws InputError for an index out of
/// range and GeometryError for a point with a zero normal.
template <class T>
std::vector<Wrench<T>> point_wrenches(const GraspObject& object, const ContactModel& model, int index);

}  // namespace certgrasp
