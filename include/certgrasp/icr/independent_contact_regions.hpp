#pragma once
/// @file
/// Independent contact regions, Algorithm 1 end to end (paper section II-C, III, IV; docs/design.md
/// section 4): nominal regions, and under uncertainty certified minimal regions and (normal
/// uncertainty) optimistic maximal regions.

#include <optional>
#include <string>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/icr/region_growing.hpp"
#include "certgrasp/icr/search_zones.hpp"
#include "certgrasp/contact/uncertainty.hpp"

namespace certgrasp {

/// What to compute: immutable input of the ICR computation.
struct IcrSettings {
  ContactModel model;
  std::vector<int> contacts;        ///< starting grasp, point indices of the object
  std::optional<Exact> alpha;       ///< Q_r = alpha Q_s, 0 < alpha <= 1 (exactly one of alpha, qr)
  std::optional<Exact> qr;          ///< absolute Q_r > 0
  InclusionRule rule = InclusionRule::primitive;
  Uncertainty uncertainty;
  /// Exact results (T = Exact): the hull engine, Arithmetic::filtered (default) or ::exact; the
  /// regions are the same. Ignored for T = Float.
  Arithmetic arithmetic = Arithmetic::filtered;
  /// Threads growing the n regions side by side: 0 = the hardware's, 1 = serial. Same result.
  int threads = 0;
  /// Instead of alpha or qr: a required task wrench set T (docs/design.md section 4.3); regions
  /// then certify T ⊆ CH(W') for every grasp from them.
  std::optional<TaskWrenchSpace> task;
};

/// One family of regions (nominal, minimal or maximal) with everything needed to re-check it.
template <class T>
struct RegionSet {
  std::string kind;                 ///< "nominal", "minimal" or "maximal"
  /// Proven (docs/design.md section 6): inner linearisation, a certified arithmetic mode (T = Exact),
  /// and the minimal regions, or the nominal ones without uncertainty.
  bool certified = false;
  std::string not_certified_reason; ///< why not, empty when certified
  Exact mu;                         ///< friction coefficient used
  /// Normal uncertainty: the force scale s of the minimal primitives (1 otherwise), and whether
  /// the torsion primitives of a soft model were left out (docs/design.md section 7).
  Exact force_scale = 1;
  bool torsion_dropped = false;
  Exact dp = 0;                     ///< position uncertainty used in the zone tests
  ClosureResult<T> start;           ///< the starting grasp under this mu
  std::vector<std::vector<int>> regions;  ///< n lists of point indices, grasp order, start first
  std::vector<std::string> empty_reasons; ///< per contact, empty unless the region is empty
  std::optional<SearchZones<T>> zones;    ///< absent when the start grasp fails under this mu
  std::vector<GrowthStats> stats;
  double seconds_hull = 0;     ///< wrenches, hull and closure of the start grasp
  double seconds_zones = 0;    ///< search zones F(i) and their thresholds
  double seconds_growing = 0;  ///< region growing (the n breadth-first searches)
  bool empty() const;
};

template <class T>
struct IcrResult {
  ClosureResult<T> start;           ///< the starting grasp, nominal
  FilterStats filter;               ///< filtered mode: the hulls' and the closures' filter counts
  Exact qs_squared, qr_squared;     ///< exact in exact mode; rationals of the doubles in float
  double qs = 0, qr = 0;
  std::optional<Exact> mu_min, mu_max;
  RegionSet<T> nominal;
  std::optional<RegionSet<T>> minimal;  ///< with any uncertainty
  std::optional<RegionSet<T>> maximal;  ///< with normal uncertainty (not certified)
  /// The regions meant to be certified: minimal under uncertainty, nominal otherwise. Whether
  /// they are (inner linearisation, certified arithmetic) is their `certified` field.
  const RegionSet<T>& certified() const { return minimal ? *minimal : nominal; }
};

/// Runs Algorithm 1. Throws InputError for bad settings (not exactly one of alpha, qr and task;
/// alpha outside (0, 1], Q_r <= 0, Q_r > Q_s, a task set not inside the start hull, kappa < 1, theta < 0, dp < 0, threads < 0) and GeometryError when the starting
/// grasp is not force closure (the message gives its status and rank), and Cancelled when the
/// token of `control` asks (run_control.hpp: the hulls, the zones and the growth of every region
/// poll it; the regions report their progress as stages "nominal region 1", "minimal region 2", ...).
template <class T>
IcrResult<T> independent_contact_regions(const GraspObject& object, const IcrSettings& settings,
                                         const RunControl& control = {});

}  // namespace certgrasp
