#include "certgrasp/contact/primitive_wrenches.hpp"

#include <cmath>
#include <cstdlib>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

// k = 1 / max_i |N_i|, exact: k N has largest |component| exactly 1, so |k N|^2 lies in [1, 3]
// and the double roundings below stay in range for any mesh scale. k scales exactly with the
// mesh (N -> s^2 N gives k N unchanged), so the primitives of a scaled mesh are those of the
// unscaled one for every scale s, not only powers of two. The direction is unchanged.
Exact unit_max_factor(const Vec3<Exact>& n) {
  Exact m = abs(n[0]);
  for (int i = 1; i < 3; ++i)
    if (abs(n[i]) > m) m = abs(n[i]);
  return Exact(1) / m;
}

inline Exact magnitude(const Exact& x) { return abs(x); }
inline double magnitude(double x) { return std::fabs(x); }

template <class T>
int smallest_axis(const Vec3<T>& n) {
  int a = 0;
  for (int i = 1; i < 3; ++i)
    if (magnitude(n[i]) < magnitude(n[a])) a = i;
  return a;
}

}  // namespace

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
  }
  return false;
}

template <>
ContactPrimitives<Exact> contact_primitives<Exact>(const Vec3<Exact>& normal,
                                                   const ContactModel& model) {
  if (sgn(squared_norm(normal)) == 0) throw GeometryError("contact normal is zero (degenerate face)");
  const Exact k = unit_max_factor(normal);
  const Vec3<Exact> N = k * normal;
  const Exact s = squared_norm(N);
  const bool inner = model.linearisation() == Linearisation::inner;

  // n = q N: q <= 1/|N| (inner: f.n_hat <= 1) or q >= 1/|N| (outer: height h >= 1).
  const Exact q = inner ? inv_sqrt_down(s) : inv_sqrt_up(s);
  const Exact h2 = q * q * s;  // h^2, h = n . n_hat
  const Vec3<Exact> n = q * N;

  Vec3<Exact> axis{0, 0, 0};
  axis[smallest_axis(N)] = 1;
  const Vec3<Exact> T1 = cross(N, axis);
  const Vec3<Exact> T2 = cross(N, T1);
  const Exact t1s = squared_norm(T1), t2s = squared_norm(T2);
  // inner: |u_i| <= 1; outer: |u_i| >= h.
  const Exact q1 = inner ? inv_sqrt_down(t1s) : sqrt_up(h2 / t1s);
  const Exact q2 = inner ? inv_sqrt_down(t2s) : sqrt_up(h2 / t2s);
  const Vec3<Exact> u1 = q1 * T1, u2 = q2 * T2;
  CERTGRASP_ASSERT(dot(u1, N) == 0 && dot(u2, N) == 0 && dot(u1, u2) == 0, "frame not orthogonal");

  // inner: lambda^2 <= h^2 gives every model's inequality (design.md section 2);
  // outer: the model's proven growth factor Lambda.
  const Exact scale = inner ? sqrt_down(h2) : model.outer_scale();
  if (inner) {
    CERTGRASP_ASSERT(h2 <= 1 && q1 * q1 * t1s <= 1 && q2 * q2 * t2s <= 1 && scale * scale <= h2,
                     "inner frame bounds");
  } else {
    CERTGRASP_ASSERT(h2 >= 1 && q1 * q1 * t1s >= h2 && q2 * q2 * t2s >= h2 && scale >= 1,
                     "outer frame bounds");
  }

  ContactPrimitives<Exact> out;
  const Exact tangential = model.mu() * scale;
  const Exact torsional = model.mu_torsion() * scale * q;
  // Normal uncertainty: every primitive shrunk by the model's force scale s <= 1, so that
  // f.n' <= 1 for every admissible true normal n' (design.md section 7).
  const Exact& shrink = model.force_scale();
  CERTGRASP_ASSERT(sgn(shrink) > 0 && shrink <= 1 && (inner || shrink == 1), "force scale");
  for (const auto& sp : model.sphere_points()) {
    Vec3<Exact> f = n + tangential * (sp[0] * u1 + sp[1] * u2);
    Exact t = torsional * sp[2];
    if (shrink != 1) {
      f = shrink * f;
      t *= shrink;
    }
    if (inner) {
      CERTGRASP_ASSERT(primitive_inside_ideal_set(N, f, t, model),
                       "inner primitive outside the ideal contact set");
    }
    out.forces.push_back(f);
    out.torsion.push_back(Exact(t * k));  // t N = (t k) normal
  }
  out.mu_scale = scale;
  return out;
}

template <>
ContactPrimitives<Float> contact_primitives<Float>(const Vec3<Float>& N, const ContactModel& model) {
  const double s = squared_norm(N);
  if (!(s > 0)) throw GeometryError("contact normal is zero (degenerate face)");
  const bool inner = model.linearisation() == Linearisation::inner;
  const double q = 1.0 / std::sqrt(s);
  const Vec3<double> n = q * N;
  Vec3<double> axis{0, 0, 0};
  axis[smallest_axis(N)] = 1;
  const Vec3<double> T1 = cross(N, axis);
  const Vec3<double> T2 = cross(N, T1);
  const Vec3<double> u1 = (1.0 / std::sqrt(squared_norm(T1))) * T1;
  const Vec3<double> u2 = (1.0 / std::sqrt(squared_norm(T2))) * T2;
  const double scale = inner ? 1.0 : to_double(model.outer_scale());
  const double tangential = to_double(model.mu()) * scale;
  const double torsional = to_double(model.mu_torsion()) * scale * q;
  const double shrink = to_double(model.force_scale());
  ContactPrimitives<Float> out;
  for (const auto& sp : model.sphere_points()) {
    out.forces.push_back(shrink * (n + tangential * (to_double(sp[0]) * u1 + to_double(sp[1]) * u2)));
    out.torsion.push_back(shrink * torsional * to_double(sp[2]));
  }
  out.mu_scale = exact_from_double(scale);
  return out;
}

template <class T>
void append_contact_wrenches(const Contact<T>& contact, const ContactPrimitives<T>& prims,
                             const TorqueFrame<T>& frame, int contact_index, WrenchSet<T>& out) {
  const Vec3<T> r = contact.point - frame.center;
  const T inv_rho = T(1) / frame.rho;
  for (std::size_t j = 0; j < prims.forces.size(); ++j) {
    const Vec3<T>& f = prims.forces[j];
    Vec3<T> tau = cross(r, f);
    if (sign_of(prims.torsion[j]) != 0) tau = tau + prims.torsion[j] * contact.normal;
    Wrench<T> w;
    for (int i = 0; i < 3; ++i) {
      w[i] = f[i];
      w[3 + i] = tau[i] * inv_rho;
    }
    out.add(w, contact_index);
  }
}

template <class T>
WrenchSet<T> primitive_wrenches(const std::vector<Contact<T>>& contacts, const ContactModel& model,
                                const TorqueFrame<T>& frame, GeneratorReport* report) {
  if (!(frame.rho > 0)) throw InputError("rho", format_double(to_double(frame.rho)), "must be > 0");
  WrenchSet<T> out;
  out.wrenches.reserve(contacts.size() * model.primitives_per_contact());
  if (report) report->mu_scale.clear();
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    ContactPrimitives<T> prims = contact_primitives<T>(contacts[c].normal, model);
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
