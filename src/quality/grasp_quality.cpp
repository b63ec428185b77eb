#include "certgrasp/quality/grasp_quality.hpp"

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"

namespace certgrasp {

Certifies certifies(ClosureStatus status, Linearisation lin, Arithmetic mode) {
  if (!is_certified(mode)) return Certifies::nothing;
  const bool interior = status == ClosureStatus::interior;
  // P6.1: CH(W_inner) lies in the true grasp wrench space; P6.2: the true one lies in
  // CH(W_outer + origin), whose interior misses the origin unless CH(W_outer) holds it inside.
  if (lin == Linearisation::inner) return interior ? Certifies::force_closure : Certifies::nothing;
  return interior ? Certifies::nothing : Certifies::not_force_closure;
}

Certifies certifies(ClosureStatus status, const ContactModel& model, Arithmetic mode) {
  // P2.4: frictionless primitives have exactly the directions of the true normals, so either
  // linearisation decides force closure both ways.
  if (model.type() == ContactType::frictionless) return certifies_wrench_set(status, mode);
  return certifies(status, model.linearisation(), mode);
}

Certifies certifies_wrench_set(ClosureStatus status, Arithmetic mode) {
  if (!is_certified(mode)) return Certifies::nothing;
  return status == ClosureStatus::interior ? Certifies::force_closure : Certifies::not_force_closure;
}

ClosureStatus QualitySide::status() const {
  return exact_wrenches.size() > 0 ? exact.status : floating.status;
}

double QualitySide::quality() const { return exact_wrenches.size() > 0 ? exact.quality : floating.quality; }

namespace {

/// The contacts of a grasp on an object, in the number type a side needs.
struct ObjectContacts {
  const GraspObject& object;
  const std::vector<int>& indices;
  template <class T>
  std::vector<Contact<T>> contacts() const { return object.contacts<T>(indices); }
  template <class T>
  TorqueFrame<T> frame() const { return object.torque_frame<T>(); }
};

/// Contacts given as exact points and normals; float mode rounds them.
struct GivenContacts {
  const std::vector<Contact<Exact>>& exact;
  const TorqueFrame<Exact>& exact_frame;
  template <class T>
  std::vector<Contact<T>> contacts() const {
    if constexpr (is_exact_v<T>) {
      return exact;
    } else {
      std::vector<Contact<T>> out;
      for (const auto& c : exact) out.push_back({vec3_from_exact<T>(c.point), vec3_from_exact<T>(c.normal)});
      return out;
    }
  }
  template <class T>
  TorqueFrame<T> frame() const {
    return {vec3_from_exact<T>(exact_frame.center), from_exact<T>(exact_frame.rho)};
  }
};

template <class Source>
QualitySide evaluate_side(const Source& grasp, const ContactModel& model, Arithmetic mode, FilterStats& stats,
                          const RunControl& control) {
  QualitySide side{model, {}, {}, {}, {}, {}};
  if (is_certified(mode)) {
    side.exact_wrenches =
        primitive_wrenches(grasp.template contacts<Exact>(), model, grasp.template frame<Exact>(), &side.generator);
    side.exact = certified_closure(side.exact_wrenches, mode, &stats, control);
  } else {
    side.float_wrenches =
        primitive_wrenches(grasp.template contacts<Float>(), model, grasp.template frame<Float>());
    side.floating = evaluate_closure(convex_hull(side.float_wrenches.wrenches, control));
  }
  return side;
}

template <class Source>
GraspQuality quality_of(const Source& grasp, std::size_t grasp_size, const GraspQualitySettings& s,
                        const RunControl& control) {
  s.uncertainty.validate();
  if (sgn(s.uncertainty.dp) != 0)
    throw InputError("position-uncertainty", to_string(s.uncertainty.dp),
                     "a single grasp's quality takes friction and normal uncertainty only");
  if (s.uncertainty.friction_changes() && s.linearisation != QualityLinearisation::inner)
    throw InputError("linearisation", to_string(s.linearisation),
                     "friction and normal uncertainty are certified with the inner linearisation only");
  GraspQuality out;
  out.arithmetic = s.arithmetic;
  out.linearisation = s.linearisation;
  const bool want_inner = s.linearisation != QualityLinearisation::outer;
  const bool want_outer = s.linearisation != QualityLinearisation::inner;
  if (want_inner) {
    const std::optional<ContactModel> m = minimal_model(s.model.with_linearisation(Linearisation::inner), s.uncertainty);
    if (!m && s.model.type() == ContactType::frictionless)
      throw GeometryError("a frictionless contact whose normal is uncertain by " +
                          to_string(s.uncertainty.theta_degrees) +
                          " degrees has no force common to all its possible normals: a single grasp's quality "
                          "is not certified (icr certifies frictionless regions for every normal in the cone)");
    if (!m)
      throw GeometryError("the normal uncertainty of " + to_string(s.uncertainty.theta_degrees) +
                          " degrees leaves no friction (theta >= atan(mu / kappa)): nothing is certified");
    out.inner = evaluate_side(grasp, *m, s.arithmetic, out.filter, control);
  }
  if (want_outer)
    out.outer = evaluate_side(grasp, s.model.with_linearisation(Linearisation::outer), s.arithmetic, out.filter,
                              control);

  // Whichever side decides (both cannot: that would contradict Q_inner <= Q_outer).
  const Certifies by_inner = out.inner ? certifies(out.inner->status(), out.inner->model, s.arithmetic) : Certifies::nothing;
  const Certifies by_outer = out.outer ? certifies(out.outer->status(), out.outer->model, s.arithmetic) : Certifies::nothing;
  CERTGRASP_ASSERT(!(by_inner == Certifies::force_closure && by_outer == Certifies::not_force_closure) &&
                       !(by_inner == Certifies::not_force_closure && by_outer == Certifies::force_closure),
                   "the two linearisations certify opposite answers: Q_inner <= Q_outer violated");
  out.certifies = by_inner != Certifies::nothing ? by_inner : by_outer;
  out.note = s.model.too_few_contacts(grasp_size);

  if (s.linearisation == QualityLinearisation::sandwich) {
    if (is_certified(s.arithmetic)) {
      out.quality_lower_squared = out.inner->exact.quality_squared;
      out.quality_upper_squared = out.outer->exact.quality_squared;
      CERTGRASP_ASSERT(*out.quality_lower_squared <= *out.quality_upper_squared,
                       "sandwich: Q_inner > Q_outer");
    }
    out.quality_lower = out.inner->quality();
    out.quality_upper = out.outer->quality();
  }
  return out;
}

}  // namespace

GraspQuality grasp_quality(const GraspObject& object, const std::vector<int>& contacts,
                           const GraspQualitySettings& settings, const RunControl& control) {
  return quality_of(ObjectContacts{object, contacts}, contacts.size(), settings, control);
}

GraspQuality contact_quality(const std::vector<Contact<Exact>>& contacts, const TorqueFrame<Exact>& frame,
                             const GraspQualitySettings& settings, const RunControl& control) {
  if (contacts.empty()) throw InputError("contacts", "", "a grasp needs at least one contact");
  for (std::size_t i = 0; i < contacts.size(); ++i)
    if (is_zero(contacts[i].normal))
      throw InputError("normals", std::to_string(i), "contact " + std::to_string(i) + " has a zero normal");
  if (sgn(frame.rho) <= 0) throw InputError("rho", to_string(frame.rho), "must be > 0");
  return quality_of(GivenContacts{contacts, frame}, contacts.size(), settings, control);
}

ClosureStatus WrenchSetQuality::status() const { return is_certified(arithmetic) ? exact.status : floating.status; }

double WrenchSetQuality::quality() const { return is_certified(arithmetic) ? exact.quality : floating.quality; }

WrenchSetQuality wrench_set_quality(const WrenchSet<Exact>& w, Arithmetic mode, const RunControl& control) {
  WrenchSetQuality out;
  out.arithmetic = mode;
  out.wrenches = w.size();
  if (is_certified(mode))
    out.exact = certified_closure(w, mode, &out.filter, control);
  else
    out.floating = evaluate_closure(convex_hull(convert_wrenches<Float>(w).wrenches, control));
  out.certifies = certifies_wrench_set(out.status(), mode);
  return out;
}

}  // namespace certgrasp
