// certgrasp icr: independent contact regions (Algorithm 1) with uncertainty, written as JSON
// with every zone hyperplane so that each membership decision can be re-checked.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace certgrasp::cli {

namespace {

struct IcrOptions {
  ModelOptions model;
  std::string contacts;
  std::string alpha, qr;
  std::string kappa = "1", theta = "0", dp = "0";
  std::string rule = "primitive";
  std::string arith = "filtered";
  std::string out;
  std::string ply;
  std::string fingers = "4";
  std::string seed = "1";
  std::string restarts = "8";
  std::string threads = "0";
  bool quiet = false;
};

template <class T>
std::string number_string(const T& x) {
  if constexpr (is_exact_v<T>) {
    return to_string(x);
  } else {
    return format_double(x);
  }
}

template <class T>
Json zones_json(const SearchZones<T>& z) {
  Json all = Json::array();
  for (const auto& cz : z.contacts) {
    Json c;
    Json facets = Json::array();
    for (int k : cz.facets) {
      const auto& f = z.facets[k];
      Json normal = Json::array();
      for (int i = 0; i < 6; ++i) normal.push_back(number_string(f.normal[i]));
      facets.push_back({{"normal", normal}, {"offset", number_string(f.offset)}});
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

std::vector<std::size_t> sizes(const std::vector<std::vector<int>>& regions) {
  std::vector<std::size_t> s;
  for (const auto& r : regions) s.push_back(r.size());
  return s;
}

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
  j["region_sizes"] = sizes(rs.regions);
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

const std::array<std::array<unsigned char, 3>, 8> kPalette{{{228, 26, 28}, {55, 126, 184}, {77, 175, 74},
                                                              {152, 78, 163}, {255, 127, 0}, {166, 86, 40},
                                                              {247, 129, 191}, {0, 170, 170}}};

template <class T>
int run_mode(const IcrOptions& o, const Arithmetic arith) {
  const auto t0 = std::chrono::steady_clock::now();
  const ContactModel model = o.model.contact_model();
  const bool auto_contacts = o.contacts == "auto";
  IcrSettings s{model, auto_contacts ? std::vector<int>{} : parse_index_list(o.contacts, "contacts"), {}, {},
                parse_inclusion_rule(o.rule), {}};
  if (!o.alpha.empty()) s.alpha = parse_rational(o.alpha, "alpha");
  if (!o.qr.empty()) s.qr = parse_rational(o.qr, "qr");
  s.uncertainty.kappa = parse_rational(o.kappa, "kappa");
  s.uncertainty.theta_degrees = parse_rational(o.theta, "normal-uncertainty");
  s.uncertainty.dp = parse_rational(o.dp, "position-uncertainty");
  s.uncertainty.validate();
  s.arithmetic = arith;
  s.threads = parse_int(o.threads, "threads", 0, 1024);
  const GraspObject object = o.model.object();
  Json synthesis;
  if (auto_contacts) {
    // Step 1 of Algorithm 1: find a starting force-closure grasp (local optimum of the quality).
    SynthesisSettings ss{.model = model, .fingers = parse_int(o.fingers, "fingers", 2, 64)};
    if (is_certified(arith)) ss.certification = arith;
    ss.seed = static_cast<std::uint64_t>(parse_int(o.seed, "seed", 0, 2000000000));
    ss.restarts = parse_int(o.restarts, "restarts", 1, 100000);
    const SynthesisResult found = synthesize(object, ss);
    if (found.grasps.empty())
      throw GeometryError("--contacts auto found no force-closure grasp: " + found.message);
    s.contacts = found.grasps.front().contacts;
    synthesis = {{"seed", ss.seed}, {"restarts", found.restarts_done}, {"evaluations", found.evaluations},
                 {"local_optimum_verified", found.grasps.front().local_optimum_verified},
                 {"seconds", found.seconds}};
  }
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const IcrResult<T> r = independent_contact_regions<T>(object, s);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Json j;
  j["command"] = "icr";
  j[o.model.mesh.empty() ? "cloud" : "mesh"] = o.model.object_path();
  Json settings = o.model.to_json();
  settings["rule"] = o.rule;
  if (s.alpha) settings["alpha"] = to_string(*s.alpha);
  if (s.qr) settings["qr"] = to_string(*s.qr);
  settings["kappa"] = to_string(s.uncertainty.kappa);
  settings["normal_uncertainty_degrees"] = to_string(s.uncertainty.theta_degrees);
  settings["position_uncertainty"] = to_string(s.uncertainty.dp);
  settings["arith"] = to_string(arith);
  j["settings"] = settings;
  j["contacts"] = s.contacts;
  if (auto_contacts) j["synthesis"] = synthesis;
  j["num_points"] = object.num_points();
  j["center"] = vec3_json(object.center());
  j["rho"] = to_string(object.rho());
  j["start_status"] = to_string(r.start.status);
  j["start_facets"] = r.start.num_facets;
  j["q_s"] = r.qs;
  j["q_r"] = r.qr;
  if (is_certified(arith)) {
    j["q_s_squared"] = to_string(r.qs_squared);
    j["q_r_squared"] = to_string(r.qr_squared);
  } else {
    // Float mode: the squares of the doubles, printed as decimals (not exact values).
    j["q_s_squared"] = format_double(r.qs * r.qs);
    j["q_r_squared"] = format_double(r.qr * r.qr);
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
  j["region_sizes"] = sizes(cert.regions);
  if (r.minimal) {
    j["nominal_regions"] = r.nominal.regions;
    j["nominal_region_sizes"] = sizes(r.nominal.regions);
  }
  if (r.maximal) {
    j["maximal_regions"] = r.maximal->regions;
    j["maximal_region_sizes"] = sizes(r.maximal->regions);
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
    j["zones"] = zones_json(*cert.zones);
    j["zone_position_uncertainty_over_rho"] = to_string(Exact(cert.dp / object.rho()));
  }
  j["timings"] = {{"setup_seconds", setup}, {"total_seconds", total},
                  {"hull_seconds", cert.seconds_hull}, {"zones_seconds", cert.seconds_zones},
                  {"growing_seconds", cert.seconds_growing}};
  std::vector<std::string> notes = object.notes();
  if (arith == Arithmetic::filtered) {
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

  if (!o.ply.empty()) {
    // One colour per finger's region, the starting points black; faces for `faces`, vertex
    // colours for `vertices`, coloured points for clouds.
    const Mesh& mesh = object.mesh();
    std::vector<std::array<unsigned char, 3>> colors(object.num_points(), {200, 200, 200});
    for (std::size_t i = 0; i < cert.regions.size(); ++i)
      for (int f : cert.regions[i]) colors[f] = kPalette[i % kPalette.size()];
    for (int f : s.contacts) colors[f] = {20, 20, 20};
    switch (object.point_kind()) {
      case PointKind::faces: write_ply(o.ply, mesh, &colors); break;
      case PointKind::vertices: write_ply(o.ply, mesh, nullptr, &colors); break;
      case PointKind::cloud: write_points_ply(o.ply, mesh.vertices, colors); break;
    }
  }
  write_json(o.out, j);
  if (!o.quiet) {
    std::cerr << "certgrasp icr: Q_s = " << format_double(r.qs) << ", Q_r = " << format_double(r.qr) << ", "
              << cert.kind << " regions";
    for (auto n : sizes(cert.regions)) std::cerr << " " << n;
    std::cerr << (cert.certified ? " (certified)" : " (NOT certified)");
    std::cerr << (cert.empty() ? " (EMPTY: " + cert.empty_reasons.front() + ")" : "") << "; "
              << std::fixed << std::setprecision(3) << total << " s\n";
  }
  return kOk;
}

int run(const IcrOptions& o) {
  if (o.alpha.empty() == o.qr.empty()) throw InputError("icr", "", "give exactly one of --alpha A or --qr Q");
  if (o.out.empty()) throw InputError("out", "", "--out RESULT.json is required ('-' for stdout)");
  const Arithmetic arith = parse_arithmetic(o.arith);
  return is_certified(arith) ? run_mode<Exact>(o, arith) : run_mode<Float>(o, arith);
}

}  // namespace

void register_icr(CLI::App& app, int& result) {
  auto opts = std::make_shared<IcrOptions>();
  CLI::App* sub = app.add_subcommand("icr", "independent contact regions (Algorithm 1) with uncertainty");
  sub->footer(
      "Examples:\n"
      "  certgrasp icr --mesh data/box.off --contacts 2140,2212,2408,2646 --model hard --mu 1/2 --alpha 1/2 \\\n"
      "      --out result.json --ply regions.ply\n"
      "  certgrasp icr --mesh data/ellipsoid.off --contacts auto --fingers 4 --mu 1/2 --alpha 1/2 --out r.json\n"
      "  certgrasp icr --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 0.3 --qr 0.03 --kappa 2 \\\n"
      "      --normal-uncertainty 3 --position-uncertainty 0.01 --out result.json");
  opts->model.add_to(*sub, true);
  sub->add_option("--contacts", opts->contacts,
                  "starting grasp: point indices i,j,k,... (0-based), or 'auto' to synthesize one")
      ->required();
  sub->add_option("--fingers", opts->fingers, "--contacts auto: number of fingers")->capture_default_str();
  sub->add_option("--seed", opts->seed, "--contacts auto: random seed")->capture_default_str();
  sub->add_option("--restarts", opts->restarts, "--contacts auto: restarts of the local search")
      ->capture_default_str();
  sub->add_option("--alpha", opts->alpha, "Q_r = alpha Q_s, 0 < alpha <= 1");
  sub->add_option("--qr", opts->qr, "absolute required quality Q_r");
  sub->add_option("--kappa", opts->kappa, "friction uncertainty: mu_min = mu / kappa (eq. 3)")->capture_default_str();
  sub->add_option("--normal-uncertainty", opts->theta, "half-angle theta of the normal cone, degrees (eqs. 12-13)")
      ->capture_default_str();
  sub->add_option("--position-uncertainty", opts->dp, "radius dp of the contact position ball, mesh units (eqs. 8-11)")
      ->capture_default_str();
  sub->add_option("--rule", opts->rule, "inclusion rule: primitive or paper")->capture_default_str();
  sub->add_option("--arith", opts->arith, "arithmetic: filtered (exact answers, double filter in front), exact or float")->capture_default_str();
  sub->add_option("--out", opts->out, "RESULT.json ('-' for stdout)")->required();
  sub->add_option("--ply", opts->ply, "write the mesh with the regions coloured (PLY)");
  sub->add_option("--threads", opts->threads, "threads growing the regions side by side (0: all cores)")
      ->capture_default_str();
  sub->add_flag("--quiet,-q", opts->quiet, "no summary on stderr");
  sub->callback([opts, &result]() { result = run(*opts); });
}

}  // namespace certgrasp::cli
