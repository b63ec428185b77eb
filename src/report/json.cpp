#include "certgrasp/report/json.hpp"

namespace certgrasp::report {

namespace {

template <class T>
std::string number_string(const T& x) {
  if constexpr (is_exact_v<T>) {
    return to_string(x);
  } else {
    return format_double(x);
  }
}

}  // namespace

Json exact_json(const Exact& q) { return to_string(q); }

Json vec3_json(const Vec3<Exact>& v) { return Json::array({to_string(v[0]), to_string(v[1]), to_string(v[2])}); }

std::vector<std::size_t> region_sizes(const std::vector<std::vector<int>>& regions) {
  std::vector<std::size_t> s;
  for (const auto& r : regions) s.push_back(r.size());
  return s;
}

Json filter_json(const FilterStats& s) {
  Json j;
  j["filtered_decisions"] = s.filtered;
  j["exact_fallbacks"] = s.exact_fallbacks;
  j["hulls"] = s.hulls;
  j["hull_fallbacks"] = s.hull_fallbacks;
  j["exact_planes"] = s.exact_planes;
  j["interval_facets"] = s.interval_facets;
  if (!s.hull_fallback_reason.empty()) j["hull_fallback_reason"] = s.hull_fallback_reason;
  return j;
}

template <class T>
Json closure_json(const ClosureResult<T>& r) {
  Json j;
  j["status"] = to_string(r.status);
  j["force_closure"] = r.force_closure();
  j["rank"] = r.rank;
  j["quality"] = r.quality;
  if constexpr (is_exact_v<T>) j["quality_squared"] = to_string(r.quality_squared);
  j["facets"] = r.num_facets;
  return j;
}
template Json closure_json(const ClosureResult<Exact>&);
template Json closure_json(const ClosureResult<Float>&);

Json force_closure_json(ClosureStatus status, std::optional<Linearisation> lin) {
  const bool interior = status == ClosureStatus::interior;
  if (!lin) return interior;
  if (*lin == Linearisation::inner) return interior ? Json(true) : Json(nullptr);
  return interior ? Json(nullptr) : Json(false);
}

Json quality_side_json(const QualitySide& side, Linearisation lin) {
  const bool exact = side.exact_wrenches.size() > 0;
  Json j = exact ? closure_json(side.exact) : closure_json(side.floating);
  // Frictionless primitives decide force closure both ways (docs/design.md P2.4).
  j["force_closure"] = force_closure_json(
      side.status(), side.model.type() == ContactType::frictionless ? std::nullopt : std::optional(lin));
  j["wrenches"] = exact ? side.exact_wrenches.size() : side.float_wrenches.size();
  if (exact) {
    j["mu_effective"] = to_string(side.generator.mu_effective);
    j["mu_effective_double"] = to_double(side.generator.mu_effective);
  }
  return j;
}

Json grasp_quality_json(const GraspObject& object, const GraspQuality& g, const Uncertainty& u) {
  Json out;
  out["center"] = vec3_json(object.center());
  out["center_given"] = object.center_given();
  out["rho"] = to_string(object.rho());
  out["linearisation"] = to_string(g.linearisation);
  out["certifies"] = to_string(g.certifies);
  const QualitySide& main = g.inner ? *g.inner : *g.outer;
  if (u.friction_changes()) {
    Json uj;
    uj["kappa"] = to_string(u.kappa);
    uj["normal_uncertainty_degrees"] = to_string(u.theta_degrees);
    uj["mu_min"] = to_string(main.model.mu());
    uj["mu_min_double"] = to_double(main.model.mu());
    uj["force_scale"] = to_string(main.model.force_scale());
    uj["force_scale_double"] = to_double(main.model.force_scale());
    uj["torsion_dropped"] = main.model.torsion_dropped();
    out["uncertainty"] = uj;
  }
  if (g.linearisation == QualityLinearisation::sandwich) {
    out["inner"] = quality_side_json(*g.inner, Linearisation::inner);
    out["outer"] = quality_side_json(*g.outer, Linearisation::outer);
    out["force_closure"] = g.certifies == Certifies::force_closure       ? Json(true)
                           : g.certifies == Certifies::not_force_closure ? Json(false)
                                                                         : Json(nullptr);
    out["quality_lower"] = g.quality_lower;
    out["quality_upper"] = g.quality_upper;
    if (g.quality_lower_squared) {
      out["quality_lower_squared"] = to_string(*g.quality_lower_squared);
      out["quality_upper_squared"] = to_string(*g.quality_upper_squared);
    }
    out["wrenches"] = out["inner"]["wrenches"];
  } else {
    out.update(quality_side_json(main, g.inner ? Linearisation::inner : Linearisation::outer));
  }
  out["primitives_per_contact"] = main.model.primitives_per_contact();
  if (g.arithmetic == Arithmetic::filtered) {
    out["filter"] = filter_json(g.filter);
    out["exact_fallbacks"] = g.filter.exact_fallbacks;
  }
  return out;
}

std::vector<std::string> grasp_quality_notes(const GraspQuality& g, const Uncertainty& u) {
  std::vector<std::string> notes;
  if (!g.note.empty()) notes.push_back(g.note);
  if (!u.friction_changes()) return notes;
  const ContactModel& m = (g.inner ? *g.inner : *g.outer).model;
  if (m.type() == ContactType::frictionless) {
    notes.push_back("frictionless contacts have no friction to reduce: kappa changes nothing");
    return notes;
  }
  notes.push_back("the primitives are the certified minimal model: mu_min = " + format_double(to_double(m.mu())) +
                  ", every primitive scaled by s = " + format_double(to_double(m.force_scale())) +
                  ", so the result holds for every true normal within the cone and every friction >= mu / kappa");
  if (m.torsion_dropped())
    notes.push_back("soft finger under normal uncertainty: the torsion primitives act about the nominal normal "
                    "and are left out; only the force primitives (the cone edges) are used");
  return notes;
}

Json wrench_set_quality_json(const WrenchSetQuality& q) {
  Json out;
  out["wrenches"] = q.wrenches;
  out.update(is_certified(q.arithmetic) ? closure_json(q.exact) : closure_json(q.floating));
  if (q.arithmetic == Arithmetic::filtered) {
    out["filter"] = filter_json(q.filter);
    out["exact_fallbacks"] = q.filter.exact_fallbacks;
  }
  out["certifies"] = to_string(q.certifies);
  out["force_closure"] = force_closure_json(q.status(), std::nullopt);
  return out;
}

Json cross_check_json(const CrossCheck& c) {
  Json j;
  j["agree"] = c.agree();
  j["exact"] = closure_json(c.exact);
  if (!c.float_failed) j["float"] = closure_json(c.floating);
  j["disagreements"] = c.disagreements;
  return j;
}

template <class T>
Json search_zones_json(const SearchZones<T>& z) {
  Json all = Json::array();
  for (const auto& cz : z.contacts) {
    Json c;
    Json facets = Json::array();
    for (int k : cz.facets) {
      const auto& f = z.facets[k];
      Json normal = Json::array();
      for (int i = 0; i < 6; ++i) normal.push_back(number_string(f.normal[i]));
      Json facet{{"normal", normal}, {"offset", number_string(f.offset)}};
      // lp: the LP's right-hand side, an upper bound of Q_r |a| (docs/design.md P4.8).
      if (z.rule == InclusionRule::lp) facet["lp_threshold"] = number_string(f.lp_threshold);
      // Task wrench space: the test a.x - task_shift > sqrt(task_root_argument) (section 4.3).
      if (z.task) {
        facet["task_shift"] = number_string(f.shift);
        facet["task_root_argument"] = number_string(f.threshold);
      }
      facets.push_back(std::move(facet));
    }
    c["facets"] = facets;
    c["primitive_zones"] = cz.primitive_zones;
    c["zone_primitive"] = cz.zone_primitive;
    c["threshold_squared"] = to_string(z.qr_squared);
    c["rule"] = to_string(z.rule);
    all.push_back(c);
  }
  return all;
}
template Json search_zones_json(const SearchZones<Exact>&);
template Json search_zones_json(const SearchZones<Float>&);

template <class T>
Json region_set_json(const RegionSet<T>& rs) {
  Json j;
  j["kind"] = rs.kind;
  j["certified"] = rs.certified;
  if (!rs.certified) j["not_certified_reason"] = rs.not_certified_reason;
  j["mu"] = to_string(rs.mu);
  j["mu_double"] = to_double(rs.mu);
  j["force_scale"] = to_string(rs.force_scale);
  j["force_scale_double"] = to_double(rs.force_scale);
  j["torsion_dropped"] = rs.torsion_dropped;
  j["position_uncertainty"] = to_string(rs.dp);
  j["start_status"] = to_string(rs.start.status);
  j["start_quality"] = rs.start.quality;
  j["region_sizes"] = region_sizes(rs.regions);
  bool any_reason = false;
  for (const auto& r : rs.empty_reasons) any_reason |= !r.empty();
  if (any_reason) j["empty_reasons"] = rs.empty_reasons;
  std::size_t tested = 0;
  for (const auto& s : rs.stats) tested += s.points_tested;
  j["points_tested"] = tested;
  j["seconds_hull"] = rs.seconds_hull;
  j["seconds_growing"] = rs.seconds_growing;
  return j;
}
template Json region_set_json(const RegionSet<Exact>&);
template Json region_set_json(const RegionSet<Float>&);

Json icr_settings_json(const IcrSettings& s) {
  Json j;
  j["rule"] = to_string(s.rule);
  if (s.alpha) j["alpha"] = to_string(*s.alpha);
  if (s.qr) j["qr"] = to_string(*s.qr);
  if (s.task) {
    Json t;
    t["kind"] = to_string(s.task->kind);
    if (s.task->kind == TaskKind::polytope) {
      t["vertices"] = s.task->vertices.size();
    }
    j["task_wrenches"] = t;
  }
  j["kappa"] = to_string(s.uncertainty.kappa);
  j["normal_uncertainty_degrees"] = to_string(s.uncertainty.theta_degrees);
  j["position_uncertainty"] = to_string(s.uncertainty.dp);
  j["arith"] = to_string(s.arithmetic);
  return j;
}

Json starting_grasp_json(const SynthesisResult& found, const SynthesisSettings& s) {
  Json j{{"seed", s.seed},
         {"restarts", found.restarts_done},
         {"evaluations", found.evaluations},
         {"local_optimum_verified", !found.grasps.empty() && found.grasps.front().local_optimum_verified},
         {"seconds", found.seconds},
         {"objective", to_string(s.objective.objective)}};
  if (s.objective.objective != SynthesisObjective::quality) {
    j["candidates"] = s.objective.candidates;
    j["candidates_ranked"] = found.candidates_ranked;
    j["seconds_regions"] = found.seconds_regions;
  }
  return j;
}

template <class T>
Json icr_result_json(const GraspObject& object, const IcrSettings& s, const IcrResult<T>& r, const IcrTimes& times) {
  const bool certified_mode = is_exact_v<T>;
  Json j;
  j["arithmetic"] = to_string(s.arithmetic);
  j["num_points"] = object.num_points();
  j["center"] = vec3_json(object.center());
  j["rho"] = to_string(object.rho());
  j["start_status"] = to_string(r.start.status);
  j["start_facets"] = r.start.num_facets;
  j["q_s"] = r.qs;
  j["q_r"] = r.qr;
  if (certified_mode) {
    j["q_s_squared"] = to_string(r.qs_squared);
    j["q_r_squared"] = to_string(r.qr_squared);
  } else {
    // Float mode: the squares of the doubles, printed as decimals (not exact values).
    j["q_s_squared"] = format_double(to_double(r.qs_squared));
    j["q_r_squared"] = format_double(to_double(r.qr_squared));
  }
  if (r.mu_min) {
    j["mu_min"] = to_string(*r.mu_min);
    j["mu_min_double"] = to_double(*r.mu_min);
  }
  if (r.mu_max) {
    j["mu_max"] = to_string(*r.mu_max);
    j["mu_max_double"] = to_double(*r.mu_max);
  }
  const RegionSet<T>& cert = r.certified();
  j["regions_kind"] = cert.kind;
  j["certified"] = cert.certified;
  if (!cert.certified) j["not_certified_reason"] = cert.not_certified_reason;
  j["regions"] = cert.regions;
  j["region_sizes"] = region_sizes(cert.regions);
  if (r.minimal) {
    j["nominal_regions"] = r.nominal.regions;
    j["nominal_region_sizes"] = region_sizes(r.nominal.regions);
  }
  if (r.maximal) {
    j["maximal_regions"] = r.maximal->regions;
    j["maximal_region_sizes"] = region_sizes(r.maximal->regions);
  }
  Json families = Json::array({region_set_json(r.nominal)});
  if (r.minimal) families.push_back(region_set_json(*r.minimal));
  if (r.maximal) families.push_back(region_set_json(*r.maximal));
  j["region_sets"] = families;
  if (cert.empty()) {
    j["empty"] = true;
    j["empty_reasons"] = cert.empty_reasons;
  }
  if (cert.zones) {
    j["zones"] = search_zones_json(*cert.zones);
    j["zone_position_uncertainty_over_rho"] = to_string(Exact(cert.dp / object.rho()));
  }
  j["timings"] = {{"setup_seconds", times.setup_seconds}, {"total_seconds", times.total_seconds},
                  {"hull_seconds", cert.seconds_hull},    {"zones_seconds", cert.seconds_zones},
                  {"growing_seconds", cert.seconds_growing}};
  if (s.rule == InclusionRule::lp) {
    // Zones decided by an LP (neither served by one wrench nor refused by one facet).
    std::size_t lps = 0;
    for (const auto* rs : {&r.nominal, r.minimal ? &*r.minimal : nullptr, r.maximal ? &*r.maximal : nullptr})
      if (rs)
        for (const auto& st : rs->stats) lps += st.zone_tests.lps;
    j["zone_lps"] = lps;
  }
  std::vector<std::string> notes = object.notes();
  if (s.arithmetic == Arithmetic::filtered && certified_mode) {
    // Decisions the double filters proved, and those left to rationals: hull certificates,
    // closure minima and zone tests (the zone filter runs in both certified modes).
    std::size_t zone_tests = 0, zone_exact = 0;
    for (const auto* rs : {&r.nominal, r.minimal ? &*r.minimal : nullptr, r.maximal ? &*r.maximal : nullptr}) {
      if (!rs) continue;
      for (const auto& st : rs->stats) zone_tests += st.zone_tests.tests, zone_exact += st.zone_tests.exact_fallbacks;
    }
    j["filter"] = filter_json(r.filter);  // hulls and closures
    j["filter"]["zone_tests"] = zone_tests;
    j["filter"]["zone_exact_fallbacks"] = zone_exact;
    j["exact_fallbacks"] = r.filter.exact_fallbacks + zone_exact;
  }
  if (!cert.certified) notes.push_back("the " + cert.kind + " regions are NOT certified: " + cert.not_certified_reason);
  if (cert.torsion_dropped)
    notes.push_back("soft finger under normal uncertainty: the minimal regions use the force primitives only (the "
                    "torsion primitives act about the nominal normal, outside the soft set of a tilted one)");
  if (sgn(cert.force_scale - 1) != 0)
    notes.push_back("normal uncertainty: the minimal primitives are scaled by s = " +
                    format_double(to_double(cert.force_scale)) + " so that f.n' <= 1 for every admissible normal");
  if (!notes.empty()) j["notes"] = notes;
  return j;
}
template Json icr_result_json(const GraspObject&, const IcrSettings&, const IcrResult<Exact>&, const IcrTimes&);
template Json icr_result_json(const GraspObject&, const IcrSettings&, const IcrResult<Float>&, const IcrTimes&);

Json synthesis_settings_json(const SynthesisSettings& s) {
  Json out;
  out["fingers"] = s.fingers;
  out["seed"] = s.seed;
  out["restarts"] = s.restarts;
  out["iterations"] = s.max_iterations;
  out["move_radius"] = s.move_radius;
  out["time_budget_seconds"] = s.time_budget_seconds;
  out["best"] = s.best;
  out["min_spacing"] = s.min_spacing;
  if (!s.initial.empty()) out["initial"] = s.initial;
  out["objective"] = to_string(s.objective.objective);
  if (s.objective.objective != SynthesisObjective::quality) {
    if (s.objective.alpha) out["icr_alpha"] = to_string(*s.objective.alpha);
    if (s.objective.qr) out["icr_qr"] = to_string(*s.objective.qr);
    out["candidates"] = s.objective.candidates;
  }
  return out;
}

Json synthesized_grasp_json(const SynthesizedGrasp& g, Arithmetic arithmetic, bool checked) {
  const bool certified = is_certified(arithmetic);
  Json j;
  j["contacts"] = g.contacts;
  j.update(certified ? closure_json(g.exact) : closure_json(g.floating));
  j["certified"] = certified;
  j["float_quality"] = g.float_quality;
  j["local_optimum_verified"] = g.local_optimum_verified;
  j["verification"] = !checked ? "skipped" : certified ? "exact" : "float";
  j["neighbour_moves_checked"] = g.neighbour_moves_checked;
  j["refinements"] = g.refinements;
  j["restart"] = g.restart;
  j["mu_effective"] = to_string(g.mu_effective);
  j["mu_effective_double"] = to_double(g.mu_effective);
  if (!g.region_sizes.empty()) {
    j["region_sizes"] = g.region_sizes;
    j["region_total"] = g.region_total;
    j["region_min"] = g.region_min;
    if (!g.region_note.empty()) j["region_note"] = g.region_note;
  }
  return j;
}

Json synthesis_result_json(const GraspObject& object, const SynthesisSettings& s, const SynthesisResult& r) {
  Json out;
  out["num_points"] = object.num_points();
  out["center"] = vec3_json(object.center());
  out["center_given"] = object.center_given();
  out["rho"] = to_string(object.rho());
  out["primitives_per_contact"] = s.model.primitives_per_contact();
  Json grasps = Json::array();
  for (const auto& g : r.grasps) grasps.push_back(synthesized_grasp_json(g, s.arithmetic, s.verify_local_optimum));
  out["grasps"] = grasps;
  out["found"] = !r.grasps.empty();
  out["evaluations"] = r.evaluations;
  out["moves"] = r.moves;
  out["exact_evaluations"] = r.exact_evaluations;
  out["arithmetic"] = to_string(s.arithmetic);
  if (s.arithmetic == Arithmetic::filtered) {
    out["exact_fallbacks"] = r.filter.exact_fallbacks;
    out["filter"] = filter_json(r.filter);
  }
  out["hull_failures"] = r.hull_failures;
  out["restarts_done"] = r.restarts_done;
  out["local_optima"] = r.local_optima;
  out["budget_exhausted"] = r.budget_exhausted;
  out["message"] = r.message;
  if (s.objective.objective != SynthesisObjective::quality) {
    out["candidates_ranked"] = r.candidates_ranked;
    out["seconds_regions"] = r.seconds_regions;
  }
  return out;
}

}  // namespace certgrasp::report
