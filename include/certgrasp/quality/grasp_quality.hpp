#pragma once
/// @file
/// What a quality result proves about the TRUE (non-linearised) contact model, and the quality of
/// one grasp on an object by the inner, the outer or both linearisations (docs/design.md section 6).
///
/// Q_inner <= Q_true <= Q_outer, Q_true the Ferrari-Canny quality of the ideal contact sets
/// truncated at f.n <= 1 (proofs P6.1, P6.2). Inner force closure proves true force closure; outer
/// not-force-closure proves its absence; nothing else is proven. The sandwich computes both.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/enum_names.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/uncertainty.hpp"
#include "certgrasp/grasp_object.hpp"

namespace certgrasp {

/// The claim a result proves about the true grasp.
enum class Certifies {
  force_closure,      ///< inner linearisation, origin interior, certified arithmetic
  not_force_closure,  ///< outer linearisation, origin not interior, certified arithmetic
  nothing             ///< anything else (and every float result)
};
/// Names "force_closure", "not_force_closure" and "nothing" (to_string(Certifies)).
template <>
struct EnumNames<Certifies> {
  static constexpr std::string_view field = "certifies";
  static constexpr std::array<EnumName<Certifies>, 3> names{{
      {Certifies::force_closure, "force_closure"},
      {Certifies::not_force_closure, "not_force_closure"},
      {Certifies::nothing, "nothing"}}};
};

/// What the status of CH(W) of primitives of linearisation `lin`, decided in `mode`, proves.
Certifies certifies(ClosureStatus status, Linearisation lin, Arithmetic mode);
/// The same for the primitives of `model`: frictionless primitives point exactly along the true
/// normals, so their status certifies both answers in a certified mode (docs/design.md P2.4).
Certifies certifies(ClosureStatus status, const ContactModel& model, Arithmetic mode);
/// What the status of CH(W) of a given wrench set proves about that set itself (a wrench file
/// is its own contact model): both answers in a certified mode, nothing in float.
Certifies certifies_wrench_set(ClosureStatus status, Arithmetic mode);

/// Which linearisation(s) a quality computation uses.
enum class QualityLinearisation { inner, outer, sandwich };
/// Names "inner", "outer" and "sandwich" (to_string(QualityLinearisation)).
template <>
struct EnumNames<QualityLinearisation> {
  static constexpr std::string_view field = "linearisation";
  static constexpr std::array<EnumName<QualityLinearisation>, 3> names{{
      {QualityLinearisation::inner, "inner"},
      {QualityLinearisation::outer, "outer"},
      {QualityLinearisation::sandwich, "sandwich"}}};
};
/// Parses "inner", "outer" or "sandwich"; throws InputError otherwise.
inline QualityLinearisation parse_quality_linearisation(std::string_view text) {
  return parse_enum<QualityLinearisation>(text);
}

/// Immutable input of grasp_quality.
struct GraspQualitySettings {
  /// The contact model; its own linearisation is replaced by `linearisation`.
  ContactModel model;
  QualityLinearisation linearisation = QualityLinearisation::inner;
  /// Friction (kappa) and normal-direction (theta) uncertainty: the inner side then uses the
  /// certified minimal model (minimal_model, docs/design.md section 7). dp must be 0. Only with
  /// linearisation inner.
  Uncertainty uncertainty;
  Arithmetic arithmetic = Arithmetic::filtered;
};

/// One linearisation of the grasp: the model used, its primitive wrenches W (primitives x 6, in
/// the exact or the float member by the arithmetic) and the closure of CH(W).
struct QualitySide {
  ContactModel model;
  GeneratorReport generator;     ///< certified modes: the generator's mu scale per contact
  WrenchSet<Exact> exact_wrenches;
  WrenchSet<Float> float_wrenches;
  ClosureResult<Exact> exact;    ///< certified modes
  ClosureResult<Float> floating; ///< float mode
  ClosureStatus status() const;
  double quality() const;
};

struct GraspQuality {
  Arithmetic arithmetic = Arithmetic::filtered;
  QualityLinearisation linearisation = QualityLinearisation::inner;
  Certifies certifies = Certifies::nothing;
  std::optional<QualitySide> inner, outer;
  /// Sandwich: Q_inner <= Q_true <= Q_outer (0 for a side that is not force closure); the exact
  /// squares in certified modes, the doubles correctly rounded (float mode: double estimates).
  std::optional<Exact> quality_lower_squared, quality_upper_squared;
  double quality_lower = 0, quality_upper = 0;
  FilterStats filter;
  /// Why the grasp cannot be force closure whatever its geometry (fewer frictionless contacts
  /// than 7); empty otherwise.
  std::string note;
};

/// The quality of the grasp `contacts` (point indices) on `object` (docs/design.md sections 3, 6, 7).
/// Throws InputError for bad indices, outer or sandwich with uncertainty, or dp > 0,
/// GeometryError when no friction is left under the uncertainty, and Cancelled when the token of
/// `control` asks (run_control.hpp; the hulls poll it, the stages report progress).
GraspQuality grasp_quality(const GraspObject& object, const std::vector<int>& contacts,
                           const GraspQualitySettings& settings, const RunControl& control = {});

/// The quality of a grasp given as contact points and inward normals (any positive length; mesh
/// units), without an object: the Dex-Net convention. Torques are taken about frame.center and
/// scaled by frame.rho (paper eq. 2); everything else as grasp_quality. Throws InputError for no
/// contact, a zero normal (naming the contact) or rho <= 0.
GraspQuality contact_quality(const std::vector<Contact<Exact>>& contacts, const TorqueFrame<Exact>& frame,
                             const GraspQualitySettings& settings, const RunControl& control = {});

/// The quality of a given wrench set (a wrench file is its own contact model, docs/design.md
/// section 3): the closure of CH(W) in the exact member (certified modes) or, in float mode, of
/// the wrenches rounded to double, and what it proves (certifies_wrench_set).
struct WrenchSetQuality {
  Arithmetic arithmetic = Arithmetic::filtered;
  std::size_t wrenches = 0;
  ClosureResult<Exact> exact;     ///< certified modes
  ClosureResult<Float> floating;  ///< float mode
  Certifies certifies = Certifies::nothing;
  FilterStats filter;             ///< filtered mode: the hull's and the closure's counts
  ClosureStatus status() const;
  double quality() const;
};

/// Status and quality of CH(W) for the wrenches `w` decided in `mode`. Throws HullError when the
/// float engine fails and Cancelled when the token of `control` asks.
WrenchSetQuality wrench_set_quality(const WrenchSet<Exact>& w, Arithmetic mode, const RunControl& control = {});

}  // namespace certgrasp
