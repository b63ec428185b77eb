#pragma once
/// @file
/// The JSON form of every result type (the documents `certgrasp quality --json`, `certgrasp icr`
/// and `certgrasp grasp --json` write; their fields are described in README.md). Exact rationals
/// are strings ("p/q"), doubles are numbers. Each `*_json` document part starts where the
/// caller's own invocation data (paths, options as typed) ends, so that a caller builds one
/// document by Json::update in order; keys keep their insertion order (ordered_json).

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "certgrasp/filter_stats.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/quality/cross_check.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

namespace certgrasp::report {

using Json = nlohmann::ordered_json;

/// An exact rational as its string "p/q" (or "p").
Json exact_json(const Exact& q);
/// Three exact rationals as strings.
Json vec3_json(const Vec3<Exact>& v);

/// The counts of the filtered mode (docs/design.md section 5) and the reason of a hull rebuild.
Json filter_json(const FilterStats& s);

/// status, force_closure, rank, quality, quality_squared (exact only), facets (docs/design.md section 3).
template <class T>
Json closure_json(const ClosureResult<T>& r);

/// The force_closure field: what is proven about the true grasp (docs/design.md section 6), or, in
/// float mode, the same rule applied to the double answer: true for an interior inner hull,
/// false for a non-interior outer hull; for a wrench set (no linearisation) interior or not.
Json force_closure_json(ClosureStatus status, std::optional<Linearisation> lin);

/// One linearisation of a grasp: its closure, force_closure by `lin`, the number of wrenches and
/// (certified modes) the generator's effective friction.
Json quality_side_json(const QualitySide& side, Linearisation lin);

/// The quality of one grasp on `object` (grasp_quality with uncertainty `u`): reference point,
/// rho, linearisation, certifies, uncertainty, the side(s) and the sandwich bracket, primitives
/// per contact and (filtered) the filter counts.
Json grasp_quality_json(const GraspObject& object, const GraspQuality& g, const Uncertainty& u);
/// The remarks on a grasp quality under uncertainty (what the minimal model means), in words.
std::vector<std::string> grasp_quality_notes(const GraspQuality& g, const Uncertainty& u);

/// The quality of a given wrench set: wrenches, closure, filter counts, certifies, force_closure.
Json wrench_set_quality_json(const WrenchSetQuality& q);

/// agree, exact, float (absent when the float engine failed), disagreements.
Json cross_check_json(const CrossCheck& c);

/// The zones of every contact of an ICR computation with every hyperplane (eq. of docs/design.md
/// section 4), so that each membership decision can be re-checked.
template <class T>
Json search_zones_json(const SearchZones<T>& z);

/// One family of regions (nominal, minimal or maximal) without its zones.
template <class T>
Json region_set_json(const RegionSet<T>& rs);

/// The settings of an ICR computation that are not the contact model: rule, alpha or qr, the
/// uncertainty and the arithmetic.
Json icr_settings_json(const IcrSettings& s);

/// The starting grasp found by synthesis for an ICR computation: seed, restarts, evaluations,
/// whether it is a verified local optimum, seconds.
Json starting_grasp_json(const SynthesisResult& found, const SynthesisSettings& s);

/// Wall times of an ICR computation measured by the caller (setup includes the object).
struct IcrTimes {
  double setup_seconds = 0;
  double total_seconds = 0;
};

/// The body of RESULT.json (Algorithm 1): object size, reference point, start, Q_s, Q_r, mu
/// range, the certified regions, every region family, zones, timings, filter counts and notes.
/// Throws nothing beyond std::bad_alloc.
template <class T>
Json icr_result_json(const GraspObject& object, const IcrSettings& s, const IcrResult<T>& r, const IcrTimes& times);

/// The settings of a synthesis that are not the contact model (fingers ... initial).
Json synthesis_settings_json(const SynthesisSettings& s);

/// One synthesized grasp: its exact certificate in certified arithmetic, its float answer
/// (`certified`: false) in float arithmetic; `checked`: the local-optimum check ran.
Json synthesized_grasp_json(const SynthesizedGrasp& g, Arithmetic arithmetic, bool checked);

/// The result of synthesize on `object`: object size, reference point, primitives per contact,
/// the grasps and the search counters.
Json synthesis_result_json(const GraspObject& object, const SynthesisSettings& s, const SynthesisResult& r);

/// The sizes of region lists.
std::vector<std::size_t> region_sizes(const std::vector<std::vector<int>>& regions);

}  // namespace certgrasp::report
