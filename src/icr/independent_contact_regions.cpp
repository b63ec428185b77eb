#include "certgrasp/icr/independent_contact_regions.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "parallel_rows.hpp"

namespace certgrasp {

template <class T>
bool RegionSet<T>::empty() const {
  for (const auto& r : regions)
    if (r.empty()) return true;
  return regions.empty();
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class T>
Exact quality_squared_exact(const ClosureResult<T>& r) {
  if constexpr (is_exact_v<T>) {
    return r.quality_squared;
  } else {
    return exact_from_double(r.quality) * exact_from_double(r.quality);
  }
}

// Hull and closure of the starting grasp under `model`.
template <class T>
std::pair<ConvexHull<T>, WrenchSet<T>> start_hull(const GraspObject& object, const ContactModel& model,
                                                  const std::vector<int>& contacts, Arithmetic mode,
                                                  FilterStats& stats, const RunControl& control) {
  WrenchSet<T> w = primitive_wrenches(object.contacts<T>(contacts), model, object.torque_frame<T>());
  if constexpr (is_exact_v<T>) {
    ConvexHull<T> hull = certified_convex_hull(w.wrenches, mode, &stats, control);
    return {std::move(hull), std::move(w)};
  } else {
    ConvexHull<T> hull = convex_hull(w.wrenches, control);
    return {std::move(hull), std::move(w)};
  }
}

template <class T>
ClosureResult<T> closure_of(const ConvexHull<T>& hull, Arithmetic mode, FilterStats& stats) {
  if constexpr (is_exact_v<T>) {
    return evaluate_closure(hull, mode, &stats);
  } else {
    return evaluate_closure(hull);
  }
}

// Why a start that is not force closure cannot be: the frictionless contact count, if too small.
std::string closure_hint(const ContactModel& model, std::size_t contacts) {
  const std::string why = model.too_few_contacts(contacts);
  return why.empty() ? why : "; " + why;
}

// The cone bounds of the zone test for every normal within theta (P7.5), in T.
template <class T>
NormalCone<T> normal_cone_of(const Exact& theta_degrees) {
  const NormalConeBounds b = normal_cone_bounds(theta_degrees);
  if constexpr (is_exact_v<T>) {
    return {b.cos_lower, b.sin_upper};
  } else {
    const double theta = to_double(theta_degrees) * M_PI / 180;
    return {std::cos(theta), std::sin(theta)};
  }
}

// One family of regions: hull of the start grasp under model (computed unless given), zones,
// growth. theta > 0 (frictionless model only): the zone test for every normal within theta.
template <class T>
RegionSet<T> region_set(const GraspObject& object, const IcrSettings& s, const ContactModel& model,
                        const std::string& kind, const std::string& not_certified_reason,
                        const Exact& qr_squared, const Exact& dp, FilterStats& filter, const RunControl& control,
                        std::optional<std::pair<ConvexHull<T>, WrenchSet<T>>> given = {},
                        const Exact& theta_degrees = Exact(0)) {
  RegionSet<T> rs;
  rs.kind = kind;
  rs.certified = not_certified_reason.empty();
  rs.not_certified_reason = not_certified_reason;
  rs.mu = model.mu();
  rs.force_scale = model.force_scale();
  rs.torsion_dropped = model.torsion_dropped();
  rs.dp = dp;
  const std::size_t n = s.contacts.size();
  rs.regions.assign(n, {});
  rs.empty_reasons.assign(n, "");
  rs.stats.assign(n, {});
  auto t0 = Clock::now();
  auto [hull, w] =
      given ? std::move(*given) : start_hull<T>(object, model, s.contacts, s.arithmetic, filter, control);
  rs.start = closure_of(hull, s.arithmetic, filter);
  rs.seconds_hull = since(t0);
  const std::string under = model.type() == ContactType::frictionless
                                ? std::string("with frictionless contacts")
                                : "with mu = " + format_double(to_double(model.mu()));
  if (!rs.start.force_closure()) {
    for (auto& r : rs.empty_reasons)
      r = under + " the starting grasp is not force closure (" + to_string(rs.start.status) + ", rank " +
          std::to_string(rs.start.rank) + closure_hint(model, s.contacts.size()) + ")";
    return rs;
  }
  if (!s.task && quality_squared_exact(rs.start) < qr_squared) {
    for (auto& r : rs.empty_reasons)
      r = under + " the starting grasp has quality " + format_double(rs.start.quality) + " < Q_r";
    return rs;
  }
  t0 = Clock::now();
  rs.zones = search_zones(hull, w, qr_squared, s.rule, Exact(dp / object.rho()), control);
  rs.zones->use_filters = s.arithmetic == Arithmetic::filtered;
  const bool normal_cone = sgn(theta_degrees) > 0;
  if (normal_cone) {
    CERTGRASP_ASSERT(model.type() == ContactType::frictionless, "the normal-cone zone test is for frictionless contacts");
    CERTGRASP_ASSERT(!s.task, "task wrench spaces are refused with the normal-cone zone test");
    rs.zones->normal_cone = normal_cone_of<T>(theta_degrees);
  }
  if (s.task) {
    use_task_wrench_space(*rs.zones, *s.task);
    const int k = facet_excluding_task(*rs.zones);
    if (k >= 0) {
      for (auto& r : rs.empty_reasons)
        r = under + " the task wrench set is not inside the starting grasp's hull (facet " + std::to_string(k) + ")";
      rs.zones.reset();
      rs.seconds_zones = since(t0);
      return rs;
    }
  }
  rs.seconds_zones = since(t0);
  t0 = Clock::now();
  // The start's own wrench proves nothing when its position or normal is uncertain (P4.4, P7.5).
  const bool keep_start = sgn(dp) == 0 && !normal_cone;
  // The n regions are independent: grown on up to `threads` threads, each writing its own slot.
  // The workers' progress reports, one at a time and named after the family ("nominal region 2").
  std::mutex progress_mutex;
  RunControl worker_control = control;
  if (control.progress)
    worker_control.progress = [&](std::string_view stage, std::size_t done, std::size_t total) {
      const std::lock_guard lock(progress_mutex);
      control.progress(kind + " " + std::string(stage), done, total);
    };
  internal::parallel_rows(n, internal::worker_count(n, s.threads), [&](std::size_t i) {
    rs.regions[i] = grow_region(object, model, *rs.zones, static_cast<int>(i), s.contacts[i], keep_start,
                                &rs.stats[i], worker_control);
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (rs.regions[i].empty())
      rs.empty_reasons[i] =
          normal_cone ? "the starting contact fails the zone test for every normal within theta = " +
                            format_double(to_double(theta_degrees)) + " degrees" +
                            (sgn(dp) > 0 ? " and dp = " + format_double(to_double(dp)) : std::string())
                      : "the starting contact fails the robust zone test under position uncertainty dp = " +
                            format_double(to_double(dp));
  }
  rs.seconds_growing = since(t0);
  return rs;
}

}  // namespace

template <class T>
IcrResult<T> independent_contact_regions(const GraspObject& object, const IcrSettings& s, const RunControl& control) {
  s.uncertainty.validate();
  if (int(s.alpha.has_value()) + int(s.qr.has_value()) + int(s.task.has_value()) != 1)
    throw InputError("quality", "", "give exactly one of alpha (Q_r = alpha Q_s), an absolute Q_r or a task wrench set");
  if (s.task) s.task->validate();
  if (s.alpha && (sgn(*s.alpha) <= 0 || *s.alpha > 1))
    throw InputError("alpha", to_string(*s.alpha), "must be in (0, 1]");
  if (s.qr && sgn(*s.qr) <= 0) throw InputError("qr", to_string(*s.qr), "must be > 0");
  if (s.contacts.size() < 2) throw InputError("contacts", "", "at least two contacts are needed");
  if (s.threads < 0) throw InputError("threads", std::to_string(s.threads), "must be >= 0 (0: all cores)");

  IcrResult<T> out;
  // Nominal start grasp: must be force closure.
  const auto t_hull = Clock::now();
  auto nominal_hull = start_hull<T>(object, s.model, s.contacts, s.arithmetic, out.filter, control);
  out.start = closure_of(nominal_hull.first, s.arithmetic, out.filter);
  const double nominal_hull_seconds = since(t_hull);
  if (!out.start.force_closure())
    throw GeometryError("the starting grasp is not force closure: status " + to_string(out.start.status) +
                        ", affine rank " + std::to_string(out.start.rank) + closure_hint(s.model, s.contacts.size()));
  out.qs_squared = quality_squared_exact(out.start);
  out.qs = out.start.quality;
  if (s.task) {
    out.qr_squared = 0;  // not used: the zones follow h_T (section 4.3)
  } else if (s.alpha) {
    if constexpr (is_exact_v<T>) {
      out.qr_squared = *s.alpha * *s.alpha * out.qs_squared;
    } else {
      const double qr = to_double(*s.alpha) * out.qs;
      out.qr_squared = exact_from_double(qr) * exact_from_double(qr);
    }
  } else {
    out.qr_squared = *s.qr * *s.qr;
    if (out.qr_squared > out.qs_squared)
      throw InputError("qr", to_string(*s.qr),
                       "Q_r exceeds the starting grasp's quality Q_s = " + format_double(out.qs));
  }
  out.qr = sqrt_nearest(out.qr_squared);

  const auto& u = s.uncertainty;
  // What can be proven at all (docs/design.md section 6): inner primitives in a certified mode.
  std::string base_reason;
  if constexpr (!is_exact_v<T>) {
    base_reason = "float arithmetic decides in double: the regions are not certified";
  } else {
    if (s.model.linearisation() != Linearisation::inner)
      base_reason = "the outer linearisation lies outside the true contact sets: its regions are upper estimates, "
                    "not certified";
  }
  const std::string nominal_reason =
      !base_reason.empty() ? base_reason
      : u.any()            ? std::string("nominal regions ignore the declared uncertainty (the minimal ones are certified)")
                           : std::string();
  out.nominal = region_set<T>(object, s, s.model, "nominal", nominal_reason, out.qr_squared, Exact(0),
                              out.filter, control, std::move(nominal_hull));
  out.nominal.seconds_hull += nominal_hull_seconds;
  if (s.task && !out.nominal.zones)
    throw InputError("task-wrenches", "", out.nominal.empty_reasons.front());
  if (!u.any()) return out;

  // Minimal (certified) regions: mu_min together with dp.
  const bool frictionless = s.model.type() == ContactType::frictionless;
  if (u.friction_changes() && !frictionless) {
    out.mu_min = certified_mu_min(s.model.mu(), u);
    if (sgn(u.theta_degrees) > 0) out.mu_max = mu_max_upper(s.model.mu(), u);
  }
  const bool no_friction_left = u.friction_changes() && !frictionless && !out.mu_min;
  const ContactModel fl = ContactModel::frictionless(s.model.linearisation());
  if (no_friction_left && s.contacts.size() < static_cast<std::size_t>(fl.min_contacts_for_closure())) {
    RegionSet<T> rs;
    rs.kind = "minimal";
    rs.certified = base_reason.empty();
    rs.not_certified_reason = base_reason;
    rs.mu = 0;
    rs.dp = u.dp;
    rs.regions.assign(s.contacts.size(), {});
    rs.empty_reasons.assign(s.contacts.size(),
                            "the normal uncertainty theta >= atan(mu / kappa) leaves no friction, and " +
                                fl.too_few_contacts(s.contacts.size()));
    rs.stats.assign(s.contacts.size(), {});
    out.minimal = std::move(rs);
  } else if (sgn(u.theta_degrees) > 0 && (frictionless || no_friction_left)) {
    // No force lies along every admissible normal, but every contact, with or without friction,
    // can push along its true normal: frictionless regions from the frictionless start grasp,
    // with the zone test for every normal within theta (P7.5).
    if (s.task)
      throw InputError("task wrenches", "",
                       "a task wrench space is not supported with the zone test for every normal within theta "
                       "(frictionless contacts, or theta >= atan(mu / kappa)); use --qr or --alpha");
    out.minimal = region_set<T>(object, s, fl, "minimal", base_reason, out.qr_squared, u.dp, out.filter, control,
                                std::nullopt, u.theta_degrees);
  } else {
    // Inner: the certified minimal model (mu_min, and under theta the force scale and no torsion
    // primitives); outer: mu_min only, an estimate like every outer result.
    const ContactModel m = s.model.linearisation() == Linearisation::inner ? *minimal_model(s.model, u)
                           : u.friction_changes() && !frictionless         ? s.model.with_mu(*out.mu_min)
                                                                           : s.model;
    out.minimal = region_set<T>(object, s, m, "minimal", base_reason, out.qr_squared, u.dp, out.filter, control);
  }
  if (sgn(u.theta_degrees) > 0 && out.mu_max) {
    out.maximal = region_set<T>(object, s, s.model.with_mu(*out.mu_max), "maximal",
                                "maximal regions use mu_max, an optimistic bound: not certified", out.qr_squared,
                                Exact(0), out.filter, control);
  }
  return out;
}

template struct RegionSet<Exact>;
template struct RegionSet<Float>;
template IcrResult<Exact> independent_contact_regions<Exact>(const GraspObject&, const IcrSettings&,
                                                             const RunControl&);
template IcrResult<Float> independent_contact_regions<Float>(const GraspObject&, const IcrSettings&,
                                                             const RunControl&);

}  // namespace certgrasp
