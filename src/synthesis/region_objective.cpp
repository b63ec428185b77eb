#include "synthesis/region_objective.hpp"

#include <algorithm>
#include <chrono>
#include <tuple>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"

namespace certgrasp::internal {

namespace {

std::size_t objective_value(const SynthesizedGrasp& g, SynthesisObjective o) {
  return o == SynthesisObjective::icr_min ? g.region_min : g.region_total;
}

}  // namespace

SynthesisResult synthesize_for_regions(const GraspObject& object, const SynthesisSettings& settings,
                                       const SynthesisProgress& progress, const RunControl& control) {
  const RegionObjective& o = settings.objective;
  if (!is_certified(settings.arithmetic))
    throw InputError("objective", to_string(o.objective),
                     "ranks grasps by their certified regions: use a certified arithmetic (filtered or exact)");
  if (o.candidates < 1) throw InputError("candidates", std::to_string(o.candidates), "must be >= 1");
  if (o.alpha.has_value() == o.qr.has_value())
    throw InputError("objective", to_string(o.objective),
                     "give exactly one of alpha (Q_r = alpha Q_s of each candidate) or an absolute Q_r");
  if (o.alpha && (sgn(*o.alpha) <= 0 || *o.alpha > 1)) throw InputError("alpha", to_string(*o.alpha), "must be in (0, 1]");
  if (o.qr && sgn(*o.qr) <= 0) throw InputError("qr", to_string(*o.qr), "must be > 0");
  o.uncertainty.validate();

  // The quality search, asked for at least K certified grasps: its first kept grasp is the one
  // the quality objective returns with best = 1, so the winner's regions are never smaller.
  SynthesisSettings search = settings;
  search.objective = {};
  search.best = std::max(settings.best, o.candidates);
  SynthesisResult r = synthesize(object, search, progress, control);

  const auto t0 = std::chrono::steady_clock::now();
  for (SynthesizedGrasp& g : r.grasps) {
    control.check();
    IcrSettings icr{.model = settings.model, .contacts = g.contacts, .alpha = o.alpha, .qr = o.qr, .rule = o.rule};
    icr.uncertainty = o.uncertainty;
    icr.arithmetic = settings.arithmetic;
    g.region_sizes.assign(g.contacts.size(), 0);
    if (o.qr && *o.qr * *o.qr > g.exact.quality_squared) {
      g.region_note = "Q_s = " + format_double(g.exact.quality) + " < Q_r: no regions";
    } else {
      const IcrResult<Exact> regions = independent_contact_regions<Exact>(object, icr, control);
      const RegionSet<Exact>& certified = regions.certified();
      for (std::size_t i = 0; i < certified.regions.size(); ++i) g.region_sizes[i] = certified.regions[i].size();
      if (certified.empty())
        for (const auto& why : certified.empty_reasons)
          if (!why.empty()) {
            g.region_note = why;
            break;
          }
    }
    // A region set with an empty region certifies no grasp: it counts as size 0.
    const bool any_empty = std::find(g.region_sizes.begin(), g.region_sizes.end(), 0u) != g.region_sizes.end();
    g.region_total = 0;
    for (std::size_t n : g.region_sizes) g.region_total += n;
    if (any_empty) g.region_total = 0;
    g.region_min = g.region_sizes.empty() ? 0 : *std::min_element(g.region_sizes.begin(), g.region_sizes.end());
  }
  r.candidates_ranked = r.grasps.size();
  r.seconds_regions = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::stable_sort(r.grasps.begin(), r.grasps.end(), [&](const SynthesizedGrasp& a, const SynthesizedGrasp& b) {
    const std::size_t va = objective_value(a, o.objective), vb = objective_value(b, o.objective);
    if (va != vb) return va > vb;
    if (a.exact.quality_squared != b.exact.quality_squared) return a.exact.quality_squared > b.exact.quality_squared;
    return a.contacts < b.contacts;
  });
  if (static_cast<int>(r.grasps.size()) > settings.best) r.grasps.resize(static_cast<std::size_t>(settings.best));
  r.seconds += r.seconds_regions;
  return r;
}

}  // namespace certgrasp::internal
