#include "certgrasp/contact/primitive_wrenches.hpp"

#include <cmath>
#include <cstdlib>
#include <type_traits>
#include <utility>

#include "certgrasp/errors.hpp"
#include "contact/generator.hpp"

namespace certgrasp {

namespace internal {

Interval enclose(const Exact& q) { return Interval(round_down(q), round_up(q)); }

namespace {

inline Exact magnitude(const Exact& x) { return abs(x); }
inline double magnitude(double x) { return std::fabs(x); }

template <class T>
int first_smallest_axis(const Vec3<T>& n) {
  int a = 0;
  for (int i = 1; i < 3; ++i)
    if (magnitude(n[i]) < magnitude(n[a])) a = i;
  return a;
}

}  // namespace

// k = 1 / max_i |N_i|, exact: k N has largest |component| exactly 1, so |k N|^2 lies in [1, 3]
// and the double roundings stay in range for any mesh scale. k scales exactly with the mesh
// (N -> s^2 N gives k N unchanged), so the primitives of a scaled mesh are those of the unscaled
// one for every scale s, not only powers of two. The direction is unchanged.
std::optional<Exact> ExactRoots::range_factor(const Vec3<Exact>& normal) {
  if (sgn(squared_norm(normal)) == 0) throw GeometryError("contact normal is zero (degenerate face)");
  Exact m = abs(normal[0]);
  for (int i = 1; i < 3; ++i)
    if (abs(normal[i]) > m) m = abs(normal[i]);
  return Exact(1) / m;
}

std::optional<int> ExactRoots::smallest_axis(const Vec3<Exact>& N) { return first_smallest_axis(N); }

std::optional<double> FloatRoots::range_factor(const Vec3<double>& normal) {
  if (!(squared_norm(normal) > 0)) throw GeometryError("contact normal is zero (degenerate face)");
  return 1.0;
}

std::optional<int> FloatRoots::smallest_axis(const Vec3<double>& N) { return first_smallest_axis(N); }

std::optional<Interval> IntervalRoots::range_factor(const Vec3<Interval>& normal) {
  Interval m = CGAL::abs(normal[0]);
  for (int i = 1; i < 3; ++i) m = CGAL::max(m, CGAL::abs(normal[i]));
  if (!(m.inf() > 0)) return std::nullopt;
  return 1 / m;
}

std::optional<int> IntervalRoots::smallest_axis(const Vec3<Interval>& N) {
  // The exact choice is the first index of the smallest |N_i|: certified when the candidate is
  // strictly below every earlier index and at most every later one, for the whole intervals.
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (CGAL::abs(N[i]).sup() < CGAL::abs(N[axis]).inf()) axis = i;
  for (int i = 0; i < 3; ++i) {
    if (i == axis) continue;
    const Interval ai = CGAL::abs(N[axis]), bi = CGAL::abs(N[i]);
    const bool ok = i < axis ? ai.sup() < bi.inf() : ai.sup() <= bi.inf();
    if (!ok) return std::nullopt;
  }
  return axis;
}

template <class P>
std::optional<GeneratedPrimitives<typename P::Scalar>> generate_primitives(
    const Vec3<typename P::Scalar>& normal, [[maybe_unused]] const ContactModel& model,
    const GeneratorTerms<typename P::Scalar>& terms) {
  using S = typename P::Scalar;
  const std::optional<S> k = P::range_factor(normal);
  if (!k) return std::nullopt;
  const Vec3<S> N = *k * normal;
  const S s = squared_norm(N);
  const bool inner = terms.inner;

  // n = q N: q <= 1/|N| (inner: f.n_hat <= 1) or q >= 1/|N| (outer: height h >= 1).
  const S q = inner ? P::inv_sqrt_down(s) : P::inv_sqrt_up(s);
  const S h2 = P::height_squared(q, s);  // h^2, h = n . n_hat
  const Vec3<S> n = q * N;

  const std::optional<int> axis = P::smallest_axis(N);
  if (!axis) return std::nullopt;
  Vec3<S> e{S(0), S(0), S(0)};
  e[*axis] = S(1);
  const Vec3<S> T1 = cross(N, e);
  const Vec3<S> T2 = cross(N, T1);
  const S t1s = squared_norm(T1), t2s = squared_norm(T2);
  // inner: |u_i| <= 1; outer: |u_i| >= h, i.e. q_i^2 |T_i|^2 / h^2 >= 1.
  const S q1 = inner ? P::inv_sqrt_down(t1s) : P::inv_sqrt_up(t1s / h2);
  const S q2 = inner ? P::inv_sqrt_down(t2s) : P::inv_sqrt_up(t2s / h2);
  const Vec3<S> u1 = q1 * T1, u2 = q2 * T2;

  // inner: lambda^2 <= h^2 gives every model's inequality (docs/design.md section 2);
  // outer: the model's proven growth factor Lambda.
  const S scale = inner ? P::sqrt_down(h2) : terms.outer_scale;
  // Normal uncertainty: every primitive shrunk by the model's force scale s <= 1, so that
  // f.n' <= 1 for every admissible true normal n' (docs/design.md section 7).
  const S& shrink = terms.shrink;
  if constexpr (P::proves) {
    CERTGRASP_ASSERT(dot(u1, N) == 0 && dot(u2, N) == 0 && dot(u1, u2) == 0, "frame not orthogonal");
    if (inner) {
      CERTGRASP_ASSERT(h2 <= 1 && q1 * q1 * t1s <= 1 && q2 * q2 * t2s <= 1 && scale * scale <= h2,
                       "inner frame bounds");
    } else {
      CERTGRASP_ASSERT(h2 >= 1 && q1 * q1 * t1s >= h2 && q2 * q2 * t2s >= h2 && scale >= 1,
                       "outer frame bounds");
    }
    CERTGRASP_ASSERT(sgn(shrink) > 0 && shrink <= 1 && (inner || shrink == 1), "force scale");
  }

  GeneratedPrimitives<S> out;
  const S tangential = terms.mu * scale;
  const S torsional = terms.mu_t * scale * q;
  out.forces.reserve(terms.sphere.size());
  out.torsion.reserve(terms.sphere.size());
  for (const auto& sp : terms.sphere) {
    const Vec3<S> f = shrink * (n + tangential * (sp[0] * u1 + sp[1] * u2));
    const S t = shrink * torsional * sp[2];
    if constexpr (P::proves) {
      if (inner) {
        CERTGRASP_ASSERT(primitive_inside_ideal_set(N, f, t, model),
                         "inner primitive outside the ideal contact set");
      }
    }
    out.forces.push_back(f);
    out.torsion.push_back(S(t * *k));  // t N = (t k) normal
  }
  out.mu_scale = scale;
  return out;
}

template std::optional<GeneratedPrimitives<Exact>> generate_primitives<ExactRoots>(
    const Vec3<Exact>&, const ContactModel&, const GeneratorTerms<Exact>&);
template std::optional<GeneratedPrimitives<double>> generate_primitives<FloatRoots>(
    const Vec3<double>&, const ContactModel&, const GeneratorTerms<double>&);
template std::optional<GeneratedPrimitives<Interval>> generate_primitives<IntervalRoots>(
    const Vec3<Interval>&, const ContactModel&, const GeneratorTerms<Interval>&);

}  // namespace internal

bool primitive_inside_ideal_set(const Vec3<Exact>& normal, const Vec3<Exact>& force,
                                const Exact& torsion_factor, const ContactModel& model) {
  const Exact s = squared_norm(normal);
  if (sgn(s) == 0) return false;
  const Exact fN = dot(force, normal);
  if (sgn(fN) < 0) return false;
  if (fN * fN > s) return false;  // f.n_hat <= 1
  const Exact X = squared_norm(force) * s - fN * fN;  // |f_t|^2 s^2 ... times s: |f_t|^2 * s
  const Exact& mu = model.mu();
  switch (model.type()) {
    case ContactType::hard:
      return sgn(torsion_factor) == 0 && X <= mu * mu * fN * fN;
    case ContactType::sfl: {
      // |f_t|/mu + |tau_n|/mu_l <= f_n, multiplied by |N|: sqrt(X)/mu <= fN - |t| s / mu_l.
      const Exact R = fN - abs(torsion_factor) * s / model.mu_torsion();
      return sgn(R) >= 0 && X <= mu * mu * R * R;
    }
    case ContactType::sfe: {
      // |f_t|^2/mu^2 + tau_n^2/mu_e^2 <= f_n^2, multiplied by s.
      const Exact& me = model.mu_torsion();
      return X / (mu * mu) + torsion_factor * torsion_factor * s * s / (me * me) <= fN * fN;
    }
    case ContactType::frictionless:
      return sgn(torsion_factor) == 0 && sgn(X) == 0;  // f = f_n n_hat
  }
  return false;
}

namespace {

/// The public shape of the generator's output for T = Exact or Float.
template <class P>
ContactPrimitives<typename P::Scalar> public_primitives(const Vec3<typename P::Scalar>& normal,
                                                        const ContactModel& model,
                                                        const internal::GeneratorTerms<typename P::Scalar>& terms) {
  auto g = internal::generate_primitives<P>(normal, model, terms);
  CERTGRASP_ASSERT(g.has_value(), "exact and float generators always decide");
  ContactPrimitives<typename P::Scalar> out;
  out.forces = std::move(g->forces);
  out.torsion = std::move(g->torsion);
  out.mu_scale = Exact(g->mu_scale);
  return out;
}

template <class T>
using RootsOf = std::conditional_t<is_exact_v<T>, internal::ExactRoots, internal::FloatRoots>;

}  // namespace

template <class T>
ContactPrimitives<T> contact_primitives(const Vec3<T>& normal, const ContactModel& model) {
  return public_primitives<RootsOf<T>>(normal, model, internal::generator_terms<RootsOf<T>>(model));
}

template <class T>
void append_contact_wrenches(const Contact<T>& contact, const ContactPrimitives<T>& prims,
                             const TorqueFrame<T>& frame, int contact_index, WrenchSet<T>& out) {
  const Vec3<T> r = contact.point - frame.center;
  const T inv_rho = T(1) / frame.rho;
  for (std::size_t j = 0; j < prims.forces.size(); ++j)
    out.add(internal::contact_wrench(r, prims.forces[j], prims.torsion[j], contact.normal, inv_rho), contact_index);
}

template <class T>
WrenchSet<T> primitive_wrenches(const std::vector<Contact<T>>& contacts, const ContactModel& model,
                                const TorqueFrame<T>& frame, GeneratorReport* report) {
  if (!(frame.rho > 0)) throw InputError("rho", format_double(to_double(frame.rho)), "must be > 0");
  WrenchSet<T> out;
  out.wrenches.reserve(contacts.size() * model.primitives_per_contact());
  if (report) report->mu_scale.clear();
  const auto terms = internal::generator_terms<RootsOf<T>>(model);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    ContactPrimitives<T> prims = public_primitives<RootsOf<T>>(contacts[c].normal, model, terms);
    append_contact_wrenches(contacts[c], prims, frame, static_cast<int>(c), out);
    if (report) report->mu_scale.push_back(prims.mu_scale);
  }
  out.num_contacts = static_cast<int>(contacts.size());
  if (report && !report->mu_scale.empty()) {
    Exact worst = report->mu_scale[0];
    for (const auto& m : report->mu_scale) {
      if (model.linearisation() == Linearisation::inner ? m < worst : m > worst) worst = m;
    }
    report->mu_effective = model.mu() * worst;
  }
  return out;
}

template ContactPrimitives<Exact> contact_primitives<Exact>(const Vec3<Exact>&, const ContactModel&);
template ContactPrimitives<Float> contact_primitives<Float>(const Vec3<Float>&, const ContactModel&);
template void append_contact_wrenches<Exact>(const Contact<Exact>&, const ContactPrimitives<Exact>&,
                                             const TorqueFrame<Exact>&, int, WrenchSet<Exact>&);
template void append_contact_wrenches<Float>(const Contact<Float>&, const ContactPrimitives<Float>&,
                                             const TorqueFrame<Float>&, int, WrenchSet<Float>&);
template WrenchSet<Exact> primitive_wrenches<Exact>(const std::vector<Contact<Exact>>&,
                                                    const ContactModel&, const TorqueFrame<Exact>&,
                                                    GeneratorReport*);
template WrenchSet<Float> primitive_wrenches<Float>(const std::vector<Contact<Float>>&,
                                                    const ContactModel&, const TorqueFrame<Float>&,
                                                    GeneratorReport*);

}  // namespace certgrasp
