#include "certgrasp/contact/contact_model.hpp"

#include <cmath>
#include <numbers>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

void require_positive(const Exact& x, const char* field) {
  if (sgn(x) <= 0) throw InputError(field, to_string(x), "must be > 0");
}

// Limits that keep the primitive count sane; larger linearisations are refused, not truncated.
constexpr int kMaxEdges = 4096;
constexpr int kMaxLatitudes = 512;

// A rational point exactly on the unit circle near angle theta, from s = tan(theta / 2) rounded
// to a double; angles that are multiples of pi/2 are hit exactly. Points keep angular order
// because tan is increasing on (-pi/2, pi/2).
std::array<Exact, 2> circle_point(long num, long den) {
  // angle = 2 pi num / den, reduced to (-pi, pi].
  long r = ((num % den) + den) % den;
  if (2 * r > den) r -= den;  // now angle = 2 pi r / den in (-pi, pi]
  if (4 * r == den) return {Exact(0), Exact(1)};
  if (4 * r == -den) return {Exact(0), Exact(-1)};
  if (2 * r == den) return {Exact(-1), Exact(0)};
  if (r == 0) return {Exact(1), Exact(0)};
  const double theta = 2.0 * std::numbers::pi * static_cast<double>(r) / static_cast<double>(den);
  const Exact s = exact_from_double(std::tan(theta / 2));
  const Exact s2 = s * s;
  return {Exact((1 - s2) / (1 + s2)), Exact(2 * s / (1 + s2))};
}

// Squared distance from the origin to the line through 2D points p, q.
Exact line_distance_squared(const std::array<Exact, 2>& p, const std::array<Exact, 2>& q) {
  Exact c = p[0] * q[1] - p[1] * q[0];
  Exact dx = q[0] - p[0], dy = q[1] - p[1];
  return c * c / (dx * dx + dy * dy);
}

}  // namespace

ContactModel ContactModel::hard(const Exact& mu, int edges, Linearisation lin) {
  require_positive(mu, "mu");
  if (edges < 3 || edges > kMaxEdges)
    throw InputError("edges", std::to_string(edges), "must be between 3 and 4096");
  ContactModel m;
  m.type_ = ContactType::hard;
  m.lin_ = lin;
  m.mu_ = mu;
  m.mu_t_ = 0;
  m.edges_ = edges;
  m.build();
  return m;
}

ContactModel ContactModel::sfl(const Exact& mu, const Exact& mu_l, int edges, Linearisation lin) {
  require_positive(mu, "mu");
  require_positive(mu_l, "mu_torsion");
  if (edges < 3 || edges > kMaxEdges)
    throw InputError("edges", std::to_string(edges), "must be between 3 and 4096");
  ContactModel m;
  m.type_ = ContactType::sfl;
  m.lin_ = lin;
  m.mu_ = mu;
  m.mu_t_ = mu_l;
  m.edges_ = edges;
  m.build();
  return m;
}

ContactModel ContactModel::sfe(const Exact& mu, const Exact& mu_e, int J, int K, Linearisation lin) {
  require_positive(mu, "mu");
  require_positive(mu_e, "mu_torsion");
  if (J < 3 || J > kMaxEdges) throw InputError("J", std::to_string(J), "must be between 3 and 4096");
  if (K < 1 || K > kMaxLatitudes) throw InputError("K", std::to_string(K), "must be between 1 and 512");
  ContactModel m;
  m.type_ = ContactType::sfe;
  m.lin_ = lin;
  m.mu_ = mu;
  m.mu_t_ = mu_e;
  m.edges_ = J;
  m.latitudes_ = K;
  m.build();
  return m;
}

std::string ContactModel::too_few_contacts(std::size_t contacts) const {
  const auto need = static_cast<std::size_t>(min_contacts_for_closure());
  if (contacts >= need) return "";
  return "frictionless contacts need at least " + std::to_string(need) +
         " for force closure (a positive span of R^6), the grasp has " + std::to_string(contacts);
}

ContactModel ContactModel::frictionless(Linearisation lin) {
  ContactModel m;
  m.type_ = ContactType::frictionless;
  m.lin_ = lin;
  m.mu_ = 0;
  m.mu_t_ = 0;
  m.build();
  return m;
}

ContactModel ContactModel::with_mu(const Exact& mu) const {
  require_positive(mu, "mu");
  if (type_ == ContactType::frictionless)
    throw InputError("mu", to_string(mu), "the frictionless model has no friction coefficient");
  ContactModel m = *this;
  m.mu_ = mu;
  return m;
}

ContactModel ContactModel::with_linearisation(Linearisation lin) const {
  if (lin == Linearisation::outer && force_scale_ != 1)
    throw InputError("linearisation", to_string(lin), "a force-scaled (minimal) model has no outer linearisation");
  ContactModel m = *this;
  m.lin_ = lin;
  m.build();
  return m;
}

ContactModel ContactModel::with_force_scale(const Exact& s) const {
  if (sgn(s) <= 0 || s > 1) throw InputError("force_scale", to_string(s), "must be in (0, 1]");
  if (lin_ != Linearisation::inner)
    throw InputError("linearisation", to_string(lin_), "a force scale applies to the inner linearisation only");
  ContactModel m = *this;
  m.force_scale_ = s;
  return m;
}

ContactModel ContactModel::force_only() const {
  if (type_ == ContactType::hard || type_ == ContactType::frictionless) return *this;
  ContactModel m = *this;
  m.type_ = ContactType::hard;
  m.mu_t_ = 0;
  m.latitudes_ = 0;
  m.torsion_dropped_ = true;
  m.build();
  return m;
}

void ContactModel::build() {
  outer_scale_ = 1;
  if (type_ == ContactType::frictionless) {
    // One sphere point; with mu = 0 its force is n, whatever its tangential coordinates.
    sphere_points_ = {{Exact(1), Exact(0), Exact(0)}};
    return;
  }
  std::vector<std::array<Exact, 2>> ring;
  for (int j = 0; j < edges_; ++j) ring.push_back(circle_point(j, edges_));

  sphere_points_.clear();
  if (type_ != ContactType::sfe) {
    for (const auto& p : ring) sphere_points_.push_back({p[0], p[1], Exact(0)});
    if (type_ == ContactType::sfl) {
      sphere_points_.push_back({Exact(0), Exact(0), Exact(1)});
      sphere_points_.push_back({Exact(0), Exact(0), Exact(-1)});
    }
  } else {
    // Latitudes phi_k = pi k / (2K), k = -(K-1)..K-1, then the two poles (eq. 6).
    for (int k = -(latitudes_ - 1); k <= latitudes_ - 1; ++k) {
      auto cs = circle_point(k, 4 * latitudes_);
      for (const auto& p : ring) sphere_points_.push_back({cs[0] * p[0], cs[0] * p[1], cs[1]});
    }
    sphere_points_.push_back({Exact(0), Exact(0), Exact(1)});
    sphere_points_.push_back({Exact(0), Exact(0), Exact(-1)});
  }
  for (const auto& p : sphere_points_)
    CERTGRASP_ASSERT(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] == 1, "sphere point off the sphere");

  if (lin_ == Linearisation::inner) return;

  // Outer: the ring polygon contains the disc of radius d0 (proven edge by edge, with every
  // edge turning counter-clockwise), then Lambda is chosen so that the scaled model contains
  // the ideal cross-section (docs/design.md section 2; see primitive_wrenches.cpp for the per-contact
  // half of the argument).
  Exact d0sq = -1;
  for (int j = 0; j < edges_; ++j) {
    const auto& p = ring[j];
    const auto& q = ring[(j + 1) % edges_];
    CERTGRASP_ASSERT(sgn(p[0] * q[1] - p[1] * q[0]) > 0, "ring polygon not counter-clockwise");
    Exact d = line_distance_squared(p, q);
    if (d0sq < 0 || d < d0sq) d0sq = d;
  }
  const Exact d0 = sqrt_down(d0sq);
  Exact rho_sq;
  if (type_ != ContactType::sfe) {
    rho_sq = d0 * d0;  // HF, SFL: the disc |X| <= 1 must fit in the ring, and Lambda >= 1 holds
  } else {
    // Meridian section (r, z): poles (0, -1), rings (d0 cos phi_k, sin phi_k), pole (0, 1).
    std::vector<std::array<Exact, 2>> meridian;
    meridian.push_back({Exact(0), Exact(-1)});
    for (int k = -(latitudes_ - 1); k <= latitudes_ - 1; ++k) {
      auto cs = circle_point(k, 4 * latitudes_);
      meridian.push_back({Exact(d0 * cs[0]), cs[1]});
    }
    meridian.push_back({Exact(0), Exact(1)});
    rho_sq = -1;
    for (std::size_t i = 0; i + 1 < meridian.size(); ++i) {
      const auto& p = meridian[i];
      const auto& q = meridian[i + 1];
      CERTGRASP_ASSERT(sgn(p[0] * q[1] - p[1] * q[0]) > 0, "meridian not counter-clockwise");
      Exact d = line_distance_squared(p, q);
      if (rho_sq < 0 || d < rho_sq) rho_sq = d;
    }
  }
  outer_scale_ = inv_sqrt_up(rho_sq);
  CERTGRASP_ASSERT(outer_scale_ * outer_scale_ * rho_sq >= 1 && outer_scale_ >= 1,
                   "outer scale does not cover the ideal set");
}

}  // namespace certgrasp
