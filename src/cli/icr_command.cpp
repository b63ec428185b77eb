// certgrasp icr: independent contact regions (Algorithm 1) with uncertainty, written as JSON
// with every zone hyperplane so that each membership decision can be re-checked.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/io/output_path.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "certgrasp/report/json.hpp"
#include "certgrasp/report/region_ply.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace certgrasp::cli {

namespace {

struct IcrOptions {
  ModelOptions model;
  std::string contacts;
  std::string alpha, qr;
  std::string task;  ///< --task-wrenches FILE
  std::string kappa = "1", theta = "0", dp = "0";
  std::string rule = "primitive";
  std::string arith = "filtered";
  ResultOutput result;
  std::string ply;
  std::string fingers = "4";
  std::string seed = "1";
  std::string restarts = "8";
  std::string time_budget = "0";
  std::string start_objective = "quality";
  std::string candidates = "8";
  std::string threads = "0";
  bool quiet = false;
};

template <class T>
int run_mode(const IcrOptions& o, const Arithmetic arith) {
  const auto t0 = std::chrono::steady_clock::now();
  const ContactModel model = o.model.contact_model();
  const bool auto_contacts = o.contacts == "auto";
  IcrSettings s{model, auto_contacts ? std::vector<int>{} : parse_contacts(o.contacts, model), {}, {},
                parse_inclusion_rule(o.rule), {}};
  if (!o.alpha.empty()) s.alpha = parse_rational(o.alpha, "alpha");
  if (!o.qr.empty()) s.qr = parse_rational(o.qr, "qr");
  if (!o.task.empty()) s.task = read_task_wrench_file(o.task);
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
    ss.arithmetic = arith;  // float regions start from a float (uncertified) grasp
    ss.seed = static_cast<std::uint64_t>(parse_int(o.seed, "seed", 0, 2000000000));
    ss.restarts = parse_int(o.restarts, "restarts", 1, 100000);
    ss.time_budget_seconds = parse_seconds(o.time_budget);
    // Chosen for its quality, or for the size of the regions this command certifies.
    ss.objective = {parse_synthesis_objective(o.start_objective), s.alpha, s.qr, s.rule, s.uncertainty,
                    parse_int(o.candidates, "candidates", 1, 100000)};
    const SynthesisResult found = synthesize(object, ss);
    if (found.grasps.empty())
      throw GeometryError("--contacts auto found no force-closure grasp: " + found.message);
    s.contacts = found.grasps.front().contacts;
    synthesis = report::starting_grasp_json(found, ss);
  }
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const IcrResult<T> r = independent_contact_regions<T>(object, s, terminal_progress("icr", o.quiet));
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Json j;
  j["command"] = "icr";
  j[o.model.mesh.empty() ? "cloud" : "mesh"] = o.model.object_path();
  Json settings = o.model.to_json();
  settings.update(report::icr_settings_json(s));
  j["settings"] = settings;
  j["contacts"] = s.contacts;
  if (auto_contacts) j["synthesis"] = synthesis;
  j.update(report::icr_result_json(object, s, r, {setup, total}));
  const RegionSet<T>& cert = r.certified();
  if (!o.ply.empty()) report::write_region_ply(o.ply, object, cert.regions, s.contacts);
  o.result.write(j);
  if (!o.quiet) {
    std::cerr << "certgrasp icr: Q_s = " << format_double(r.qs) << ", Q_r = " << format_double(r.qr) << ", "
              << cert.kind << " regions";
    for (auto n : report::region_sizes(cert.regions)) std::cerr << " " << n;
    std::cerr << (cert.certified ? " (certified)" : " (NOT certified)");
    std::cerr << (cert.empty() ? " (EMPTY: " + cert.empty_reasons.front() + ")" : "") << "; "
              << std::fixed << std::setprecision(3) << total << " s\n";
  }
  return kOk;
}

int run(const IcrOptions& o) {
  o.model.refuse_options_that_do_not_apply();
  if (o.contacts != "auto")
    for (const char* name : {"--fingers", "--seed", "--restarts", "--time-budget", "--start-objective", "--candidates"})
      refuse_if_given(*o.model.app, name, "it sets the synthesis of the starting grasp, which runs only with "
                                          "--contacts auto");
  if (parse_synthesis_objective(o.start_objective) == SynthesisObjective::quality)
    refuse_if_given(*o.model.app, "--candidates", "it sets an ICR start objective (--start-objective icr-total or icr-min)");
  if (int(!o.alpha.empty()) + int(!o.qr.empty()) + int(!o.task.empty()) != 1)
    throw InputError("icr", "", "give exactly one of --alpha A, --qr Q or --task-wrenches FILE");
  if (!o.result.given())
    throw InputError("out", "", "--out RESULT.json (or --json for stdout) is required");
  check_output_paths({o.model.mesh, o.model.cloud, o.task}, {o.result.file(), o.ply});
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
  sub->add_option("--time-budget", opts->time_budget, "--contacts auto: wall-time bound of the search in seconds (0 = none)")
      ->capture_default_str();
  sub->add_option("--start-objective", opts->start_objective,
                  "--contacts auto: the start with the best quality, or with the largest regions of this command "
                  "(icr-total: all points, icr-min: the smallest region) among --candidates local optima")
      ->capture_default_str();
  sub->add_option("--candidates", opts->candidates, "--contacts auto with an ICR objective: local optima ranked")
      ->capture_default_str();
  sub->add_option("--alpha", opts->alpha, "Q_r = alpha Q_s, 0 < alpha <= 1");
  sub->add_option("--qr", opts->qr, "absolute required quality Q_r");
  sub->add_option("--task-wrenches", opts->task,
                  "required task wrench set (polytope vertices, or 'ellipsoid' then centre and matrix rows) instead of Q_r");
  sub->add_option("--kappa", opts->kappa, "friction uncertainty: mu_min = mu / kappa (eq. 3)")->capture_default_str();
  sub->add_option("--normal-uncertainty", opts->theta, "half-angle theta of the normal cone, degrees (eqs. 12-13)")
      ->capture_default_str();
  sub->add_option("--position-uncertainty", opts->dp, "radius dp of the contact position ball, mesh units (eqs. 8-11)")
      ->capture_default_str();
  sub->add_option("--rule", opts->rule, "inclusion rule: primitive, paper or lp (a convex combination per zone, exact LP)")->capture_default_str();
  sub->add_option("--arith", opts->arith, "arithmetic: filtered (exact answers, double filter in front), exact or float")->capture_default_str();
  add_result_options(*sub, opts->result, "RESULT.json");
  sub->add_option("--ply", opts->ply, "write the mesh with the regions coloured (PLY)");
  sub->add_option("--threads", opts->threads, "threads growing the regions side by side (0: all cores)")
      ->capture_default_str();
  sub->add_flag("--quiet,-q", opts->quiet, "no progress and no summary on stderr");
  sub->callback([opts, &result]() { result = run(*opts); });
}

}  // namespace certgrasp::cli
