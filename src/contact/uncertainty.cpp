#include "certgrasp/contact/uncertainty.hpp"

#include "certgrasp/errors.hpp"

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

// pi_lo < pi < pi_hi: the first 31 significant digits of pi, truncated and rounded up.
const Exact& pi_lo() {
  static const Exact v = parse_rational("3.141592653589793238462643383279");
  return v;
}
const Exact& pi_hi() {
  static const Exact v = parse_rational("3.141592653589793238462643383280");
  return v;
}

// For 0 <= x < 3 the terms x^k / k! of the sin and cos series decrease in magnitude from the
// 30th on, so the remainder after a partial sum has the sign of the first omitted term: a sum
// ending with a positive term is an upper bound, one ending with a negative term a lower bound.
Exact sin_bound(const Exact& x, bool upper) {
  Exact term = x, sum = x;
  const Exact x2 = x * x;
  // terms k = 3, 5, 7, ...: signs -, +, -, ...; stop after 30 terms on the wanted side.
  for (int k = 3, n = 1; n <= 31; k += 2, ++n) {
    term = -term * x2 / ((k - 1) * k);
    sum += term;
    if (n >= 30 && ((sgn(term) > 0) == upper)) break;
  }
  return sum;
}
Exact cos_bound(const Exact& x, bool upper) {
  Exact term = 1, sum = 1;
  const Exact x2 = x * x;
  for (int k = 2, n = 1; n <= 31; k += 2, ++n) {
    term = -term * x2 / ((k - 1) * k);
    sum += term;
    if (n >= 30 && ((sgn(term) > 0) == upper)) break;
  }
  return sum;
}

Exact tan_bound(const Exact& theta_degrees, bool upper) {
  if (sgn(theta_degrees) < 0 || theta_degrees >= 90)
    throw InputError("angle", to_string(theta_degrees), "must be in [0, 90) degrees");
  if (sgn(theta_degrees) == 0) return 0;
  // tan is increasing on [0, pi/2): bound the angle first, then sin above/below, cos below/above.
  const Exact x = theta_degrees * (upper ? pi_hi() : pi_lo()) / 180;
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
    const Exact x_lo = theta_degrees * pi_lo() / 180, x_hi = theta_degrees * pi_hi() / 180;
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

std::optional<ContactModel> minimal_model(const ContactModel& nominal, const Uncertainty& u) {
  u.validate();
  if (!u.friction_changes()) return nominal;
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
