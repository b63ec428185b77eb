#pragma once
/// @file
/// Contact models and their linearisations (docs/design.md section 2, paper eqs. 1, 4-7).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/enum_names.hpp"

namespace certgrasp {

/// The contact type (paper section 2).
enum class ContactType {
  hard,  ///< hard finger, linearised Coulomb cone with m edges (eq. 1)
  sfl,   ///< soft finger, linear model (eq. 4), eq. 7 primitives: m edges + 2 torsion wrenches
  sfe,   ///< soft finger, elliptic model (eq. 5 in docs/design.md's form), eq. 6 primitives
  frictionless  ///< point contact without friction: one primitive, the unit normal force
};
/// How the ideal (non-linear) contact set is replaced by finitely many primitives (docs/design.md
/// section 6: Q_inner <= Q_true <= Q_outer).
enum class Linearisation {
  inner,  ///< every primitive inside the ideal contact set (certified force closure)
  outer   ///< the primitives' hull contains the ideal set truncated at f.n <= 1
};

/// Names "hard", "sfl", "sfe" and "frictionless" (to_string(ContactType)).
template <>
struct EnumNames<ContactType> {
  static constexpr std::string_view field = "model";
  static constexpr std::array<EnumName<ContactType>, 4> names{{{ContactType::hard, "hard"},
                                                               {ContactType::sfl, "sfl"},
                                                               {ContactType::sfe, "sfe"},
                                                               {ContactType::frictionless, "frictionless"}}};
};
/// Names "inner" and "outer" (to_string(Linearisation)).
template <>
struct EnumNames<Linearisation> {
  static constexpr std::string_view field = "linearisation";
  static constexpr std::array<EnumName<Linearisation>, 2> names{{
      {Linearisation::inner, "inner"}, {Linearisation::outer, "outer"}}};
};
/// Parses "hard", "sfl", "sfe" or "frictionless"; throws InputError otherwise.
inline ContactType parse_contact_type(std::string_view text) { return parse_enum<ContactType>(text); }
/// Parses "inner" or "outer"; throws InputError otherwise.
inline Linearisation parse_linearisation(std::string_view text) { return parse_enum<Linearisation>(text); }

/// Validated settings of one contact model; immutable once built. The coefficients are exact and
/// dimensionless (mu: tangential over normal force; mu_l, mu_e: torsion over normal force, in the
/// length unit of rho). The factories throw InputError for values outside the stated ranges.
class ContactModel {
public:
  /// Hard finger (eq. 1): friction mu > 0, m >= 3 cone edges f_j = n + mu (cos(2 pi j/m) t1 +
  /// sin(2 pi j/m) t2).
  static ContactModel hard(const Exact& mu, int edges, Linearisation lin = Linearisation::inner);
  /// SFL (eqs. 4 and 7): friction mu > 0, torsional coefficient mu_l > 0, m >= 3 edges; m + 2
  /// primitives (the cone edges and (n, +-mu_l n)).
  static ContactModel sfl(const Exact& mu, const Exact& mu_l, int edges,
                          Linearisation lin = Linearisation::inner);
  /// SFE (eqs. 5-6): ||f_t||^2/mu^2 + tau_n^2/mu_e^2 <= f_n^2 sampled with mu > 0, mu_e > 0,
  /// J >= 3 points per latitude, K >= 1 latitudes per hemisphere: (2K - 1) J + 2 primitives.
  static ContactModel sfe(const Exact& mu, const Exact& mu_e, int J, int K,
                          Linearisation lin = Linearisation::inner);
  /// Frictionless point contact: one primitive, the normal force n (mu = 0, no cone to
  /// linearise). Inner and outer differ only in the directed rounding of |n| (docs/design.md
  /// section 2.3); both have the direction of the exact normal.
  static ContactModel frictionless(Linearisation lin = Linearisation::inner);
  /// Force closure with this model needs at least this many contacts: 7 for frictionless (a
  /// positive span of R^6), 2 otherwise.
  int min_contacts_for_closure() const { return type_ == ContactType::frictionless ? 7 : 2; }
  /// Why `contacts` contacts of this model cannot be force closure (P2.5), or "" when they may be.
  std::string too_few_contacts(std::size_t contacts) const;

  ContactType type() const { return type_; }
  Linearisation linearisation() const { return lin_; }
  const Exact& mu() const { return mu_; }
  const Exact& mu_torsion() const { return mu_t_; }  ///< mu_l or mu_e; 0 for hard and frictionless
  int edges() const { return edges_; }                ///< m (hard, SFL) or J (SFE); 0 frictionless
  int latitudes() const { return latitudes_; }        ///< K (SFE), 0 otherwise
  int primitives_per_contact() const { return static_cast<int>(sphere_points_.size()); }

  /// Same model with another friction coefficient (used for mu_min / mu_max under uncertainty).
  ContactModel with_mu(const Exact& mu) const;
  /// Same model with the other linearisation (the two halves of a sandwich).
  ContactModel with_linearisation(Linearisation lin) const;
  /// Inner model whose every primitive (force and torsion) is multiplied by the rational scale
  /// 0 < s <= 1: the truncation f.n' <= 1 for tilted normals under normal uncertainty (docs/design.md
  /// section 7). Throws InputError for s outside (0, 1] or an outer model.
  ContactModel with_force_scale(const Exact& s) const;
  /// The force primitives only: a soft model (SFL, SFE) becomes the hard cone of its m (or J)
  /// equator edges with the same mu, a subset of the soft set about ANY normal (zero torsion);
  /// torsion_dropped() then records it. A hard or frictionless model is returned unchanged.
  ContactModel force_only() const;

  /// The model's primitives in normalised local coordinates (a, b, c) with a^2 + b^2 + c^2 = 1
  /// exactly: force n + mu (a t1 + b t2), torsion mu_t c about n. Rational points on the circle
  /// ((1 - s^2)/(1 + s^2), 2 s/(1 + s^2)) and products of them for the sphere.
  const std::vector<std::array<Exact, 3>>& sphere_points() const { return sphere_points_; }

  /// Outer linearisation only: the rational growth factor Lambda (>= 1) applied to the
  /// tangential and torsional parts so that the hull contains the ideal set; proven exactly.
  const Exact& outer_scale() const { return outer_scale_; }
  /// The scale s of with_force_scale (1 unless set).
  const Exact& force_scale() const { return force_scale_; }
  /// True when built by force_only() from a soft model.
  bool torsion_dropped() const { return torsion_dropped_; }

private:
  ContactModel() = default;
  void build();
  ContactType type_ = ContactType::hard;
  Linearisation lin_ = Linearisation::inner;
  Exact mu_, mu_t_;
  int edges_ = 0, latitudes_ = 0;
  std::vector<std::array<Exact, 3>> sphere_points_;
  Exact outer_scale_ = 1;
  Exact force_scale_ = 1;
  bool torsion_dropped_ = false;
};

}  // namespace certgrasp
