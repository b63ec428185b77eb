#include "certgrasp/contact/uncertainty.hpp"

#include "certgrasp/errors.hpp"
#include "numeric/mpfr.hpp"

namespace certgrasp {

void Uncertainty::validate() const {
  if (kappa < 1) throw InputError("kappa", to_string(kappa), "must be >= 1 (mu_min = mu / kappa)");
  if (sgn(theta_degrees) < 0)
    throw InputError("normal-uncertainty", to_string(theta_degrees), "must be >= 0 degrees");
  if (theta_degrees >= 90)
    throw InputError("normal-uncertainty", to_string(theta_degrees), "must be below 90 degrees");
  if (sgn(dp) < 0) throw InputError("position-uncertainty", to_string(dp), "must be >= 0");
}

namespace {

// Bounds of sin, cos and tan of an angle in degrees from MPFR (numeric/mpfr.hpp): the angle
// theta pi / 180 and each function rounded in the direction that keeps the bound (docs/design.md
// section 7, P7.1), at kBits bits; the results are exact dyadic rationals.
constexpr mpfr_prec_t kBits = 128;

/// theta pi / 180 rounded down (up): a lower (upper) bound of the angle in radians, theta >= 0.
void radians(internal::MpfrNumber& x, const Exact& theta_degrees, bool upper) {
  const mpfr_rnd_t dir = upper ? MPFR_RNDU : MPFR_RNDD;
  mpfr_const_pi(x.get(), dir);
  mpfr_mul_q(x.get(), x.get(), theta_degrees.get_mpq_t(), dir);
  mpfr_div_ui(x.get(), x.get(), 180, dir);
}

/// sin or cos of x rounded up or down, exactly as a rational.
Exact sin_bound(const internal::MpfrNumber& x, bool upper) {
  internal::MpfrNumber r(kBits);
  mpfr_sin(r.get(), x.get(), upper ? MPFR_RNDU : MPFR_RNDD);
  return r.exact();
}
Exact cos_bound(const internal::MpfrNumber& x, bool upper) {
  internal::MpfrNumber r(kBits);
  mpfr_cos(r.get(), x.get(), upper ? MPFR_RNDU : MPFR_RNDD);
  return r.exact();
}

Exact tan_bound(const Exact& theta_degrees, bool upper) {
  if (sgn(theta_degrees) < 0 || theta_degrees >= 90)
    throw InputError("angle", to_string(theta_degrees), "must be in [0, 90) degrees");
  if (sgn(theta_degrees) == 0) return 0;
  // tan is increasing on [0, pi/2): bound the angle first, then sin above/below, cos below/above.
  internal::MpfrNumber x(kBits);
  radians(x, theta_degrees, upper);
  const Exact s = sin_bound(x, upper);
  const Exact c = cos_bound(x, !upper);
  if (sgn(c) <= 0) throw InputError("angle", to_string(theta_degrees), "too close to 90 degrees");
  return s / c;
}

}  // namespace

Exact tan_degrees_upper(const Exact& theta_degrees) { return tan_bound(theta_degrees, true); }
Exact tan_degrees_lower(const Exact& theta_degrees) { return tan_bound(theta_degrees, false); }

std::optional<Exact> certified_mu_min(const Exact& mu, const Uncertainty& u) {
  const Exact base = mu / u.kappa;  // eq. 3
  if (sgn(u.theta_degrees) == 0) return base;
  // tan(a - theta) = (tan a - tan theta) / (1 + tan a tan theta), decreasing in tan theta.
  const Exact t = tan_degrees_upper(u.theta_degrees);
  const Exact m = (base - t) / (1 + base * t);
  if (sgn(m) <= 0) return std::nullopt;
  // Rounded down to a double: small rationals keep the exact hulls fast, and it stays a bound.
  const Exact r(round_down(m));
  if (sgn(r) <= 0) return std::nullopt;
  return r;
}

Exact normal_cone_force_scale(const Exact& mu_min, const Exact& theta_degrees) {
  if (sgn(mu_min) <= 0) throw InputError("mu_min", to_string(mu_min), "must be > 0");
  if (sgn(theta_degrees) == 0) return 1;
  if (sgn(theta_degrees) < 0 || theta_degrees >= 90)
    throw InputError("normal-uncertainty", to_string(theta_degrees), "must be in [0, 90) degrees");
  // beta > theta is proven by mu_min > an upper bound of tan(theta); then
  // cos(beta) / cos(beta - theta) = 1 / (cos theta + mu_min sin theta), and an upper bound U of
  // the denominator (sin increasing, cos decreasing on [0, pi/2]) gives s = 1/U rounded down.
  if (mu_min > tan_degrees_upper(theta_degrees)) {
    internal::MpfrNumber x_lo(kBits), x_hi(kBits);
    radians(x_lo, theta_degrees, false);
    radians(x_hi, theta_degrees, true);
    const Exact U = cos_bound(x_lo, true) + mu_min * sin_bound(x_hi, true);
    const Exact s(round_down(Exact(1) / U));
    CERTGRASP_ASSERT(sgn(s) > 0 && s * U <= 1, "normal-cone scale above its bound");
    return s > 1 ? Exact(1) : s;
  }
  // Otherwise the bound is cos(beta) = 1 / sqrt(1 + mu_min^2).
  const Exact s = inv_sqrt_down(1 + mu_min * mu_min);
  CERTGRASP_ASSERT(sgn(s) > 0 && s * s * (1 + mu_min * mu_min) <= 1, "normal-cone scale above cos(beta)");
  return s;
}

NormalConeBounds normal_cone_bounds(const Exact& theta_degrees) {
  if (sgn(theta_degrees) < 0 || theta_degrees >= 90)
    throw InputError("normal-uncertainty", to_string(theta_degrees), "must be in [0, 90) degrees");
  if (sgn(theta_degrees) == 0) return {Exact(1), Exact(0)};
  // x_hi >= theta in radians: cos decreases on [0, pi] and sin increases on [0, pi/2], and
  // cos(x_hi) > 0 proves x_hi < pi/2.
  internal::MpfrNumber x_hi(kBits);
  radians(x_hi, theta_degrees, true);
  NormalConeBounds b{cos_bound(x_hi, false), sin_bound(x_hi, true)};
  if (sgn(b.cos_lower) <= 0) throw InputError("normal-uncertainty", to_string(theta_degrees), "too close to 90 degrees");
  return b;
}

std::optional<ContactModel> minimal_model(const ContactModel& nominal, const Uncertainty& u) {
  u.validate();
  if (!u.friction_changes()) return nominal;
  if (nominal.type() == ContactType::frictionless) {
    if (sgn(u.theta_degrees) > 0) return std::nullopt;
    return nominal;
  }
  if (nominal.linearisation() != Linearisation::inner)
    throw InputError("linearisation", to_string(nominal.linearisation()),
                     "friction and normal uncertainty are certified with the inner linearisation only");
  const std::optional<Exact> mu_min = certified_mu_min(nominal.mu(), u);
  if (!mu_min) return std::nullopt;
  ContactModel m = nominal.with_mu(*mu_min);
  if (sgn(u.theta_degrees) == 0) return m;
  return m.force_only().with_force_scale(normal_cone_force_scale(*mu_min, u.theta_degrees));
}

std::optional<Exact> mu_max_upper(const Exact& mu, const Uncertainty& u) {
  if (sgn(u.theta_degrees) == 0) return mu;
  // tan(a + theta) = (tan a + tan theta) / (1 - tan a tan theta), increasing in tan theta.
  const Exact t = tan_degrees_upper(u.theta_degrees);
  const Exact den = 1 - mu * t;
  if (sgn(den) <= 0) return std::nullopt;
  return Exact(round_up((mu + t) / den));
}

}  // namespace certgrasp
