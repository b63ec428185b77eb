// certgrasp grasp: synthesis of locally optimal force-closure grasps on a mesh (hill climbing
// over mesh neighbours with restarts, float search, exact certification of the result unless
// --arith float).
#include <charconv>
#include <chrono>
#include <iostream>
#include <memory>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "certgrasp/io/output_path.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace certgrasp::cli {

namespace {

struct GraspOptions {
  ModelOptions model;
  std::string fingers;
  std::string seed = "1";
  std::string restarts = "8";
  std::string iterations = "200";
  std::string move_radius = "0";
  std::string time_budget = "0";
  std::string best = "1";
  std::string min_spacing = "0";
  std::string initial;
  std::string arith = "filtered";
  std::string objective = "quality";
  std::string icr_alpha, icr_qr;
  std::string candidates = "8";
  bool no_verify = false;
  ResultOutput result;
  bool quiet = false;
};

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw InputError("seed", text, "must be an integer between 0 and 18446744073709551615");
  return v;
}

std::string status_word(const SynthesizedGrasp& g, bool certified) {
  if (!g.local_optimum_verified) return "NOT verified as a local optimum";
  return certified ? "local optimum (verified exactly)" : "local optimum of the float score (not certified)";
}

int run(const GraspOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.fingers.empty()) throw InputError("fingers", "", "--fingers N is required");
  o.model.refuse_options_that_do_not_apply();
  if (parse_int(o.best, "best", 1, 1000000) == 1)
    refuse_if_given(*o.model.app, "--min-spacing", "it is the distance between returned grasps and --best is 1");
  check_output_paths({o.model.mesh, o.model.cloud}, {o.result.file()});
  const ContactModel model = o.model.contact_model();
  const GraspObject object = o.model.object();
  SynthesisSettings s{.model = model, .fingers = parse_int(o.fingers, "fingers", 2, 1000000)};
  check_grasp_size(static_cast<std::size_t>(s.fingers), static_cast<std::size_t>(model.primitives_per_contact()));
  s.seed = parse_seed(o.seed);
  s.restarts = parse_int(o.restarts, "restarts", 1, 100000000);
  s.max_iterations = parse_int(o.iterations, "iterations", 0, 100000000);
  s.move_radius = parse_int(o.move_radius, "move-radius", 0, 1000000);
  s.time_budget_seconds = parse_seconds(o.time_budget);
  s.best = parse_int(o.best, "best", 1, 1000000);
  s.min_spacing = parse_int(o.min_spacing, "min-spacing", 0, 1000000);
  if (!o.initial.empty()) s.initial = parse_index_list(o.initial, "initial");
  s.verify_local_optimum = !o.no_verify;
  s.arithmetic = parse_arithmetic(o.arith);
  s.objective.objective = parse_synthesis_objective(o.objective);
  const bool by_regions = s.objective.objective != SynthesisObjective::quality;
  if (!by_regions)
    for (const char* name : {"--icr-alpha", "--icr-qr", "--candidates"})
      refuse_if_given(*o.model.app, name, "it sets an ICR objective (--objective icr-total or icr-min)");
  if (by_regions) {
    if (!o.icr_alpha.empty()) s.objective.alpha = parse_rational(o.icr_alpha, "icr-alpha");
    if (!o.icr_qr.empty()) s.objective.qr = parse_rational(o.icr_qr, "icr-qr");
    if (!s.objective.alpha && !s.objective.qr) s.objective.alpha = Exact(1, 2);
    s.objective.candidates = parse_int(o.candidates, "candidates", 1, 100000);
  }
  const bool certified = is_certified(s.arithmetic);

  // Progress on stderr: one line per restart, and at most one per second within a climb.
  SynthesisProgress progress;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(t0);
  if (!o.quiet) {
    progress = [restarts = s.restarts, last](int restart, int iteration, double best) {
      const auto now = std::chrono::steady_clock::now();
      if (iteration != 0 && now - *last < std::chrono::seconds(1)) return;
      *last = now;
      std::cerr << "certgrasp grasp: restart " << restart + 1 << "/" << restarts
                << ", iteration " << iteration << ", best Q so far "
                << (best > 0 ? format_double(best) : std::string("none (no force closure yet)"))
                << std::endl;
    };
  }
  const SynthesisResult r = synthesize(object, s, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!o.quiet)
    std::cerr << "certgrasp grasp: done: " << r.restarts_done << " restart(s), " << r.evaluations
              << " float and " << r.exact_evaluations << " exact evaluations, "
              << format_double(seconds) << " s" << std::endl;

  Json out;
  out["command"] = "grasp";
  out[o.model.mesh.empty() ? "cloud" : "mesh"] = o.model.object_path();
  out["settings"] = o.model.to_json();
  out.update(report::synthesis_settings_json(s));
  out.update(report::synthesis_result_json(object, s, r));
  out["seconds"] = seconds;
  if (!object.notes().empty()) out["notes"] = object.notes();

  o.result.write(out);
  if (!o.result.to_stdout()) {
    std::cout << "certgrasp grasp: " << s.fingers << " contacts on " << o.model.object_path() << " ("
              << object.num_points() << " " << to_string(object.point_kind())
              << (object.point_kind() == PointKind::cloud ? " points" : "") << "), model " << o.model.model
              << (o.model.mu.empty() ? "" : ", mu " + o.model.mu) << ", seed " << s.seed << "\n";
    std::cout << "  search: " << r.restarts_done << " restart(s), " << r.evaluations
              << " float evaluations (" << r.hull_failures << " hull failures), ";
    if (certified) std::cout << r.exact_evaluations << " exact, ";
    std::cout << format_double(seconds) << " s\n";
    for (std::size_t k = 0; k < r.grasps.size(); ++k) {
      const auto& g = r.grasps[k];
      std::cout << "  grasp " << k + 1 << ": contacts ";
      for (std::size_t i = 0; i < g.contacts.size(); ++i)
        std::cout << (i ? "," : "") << g.contacts[i];
      std::cout << "\n    status: "
                << (certified ? to_string(g.exact.status) + " (exact), " : to_string(g.floating.status) + " (float, not certified), ")
                << (s.verify_local_optimum ? status_word(g, certified) : "local optimum not checked (--no-verify)");
      if (certified)
        std::cout << "\n    quality Q = " << format_double(g.exact.quality) << "   (Q^2 = " << to_string(g.exact.quality_squared)
                  << ", exact; float Q " << format_double(g.float_quality) << ")\n";
      else
        std::cout << "\n    quality Q = " << format_double(g.float_quality) << "   (float, not certified)\n";
      if (by_regions) {
        std::cout << "    certified regions: sizes";
        for (std::size_t n : g.region_sizes) std::cout << " " << n;
        std::cout << " (total " << g.region_total << ", smallest " << g.region_min << ")"
                  << (g.region_note.empty() ? "" : "; " + g.region_note) << "\n";
      }
    }
    if (by_regions)
      std::cout << "  objective " << o.objective << ": " << r.candidates_ranked << " certified candidates ranked, "
                << format_double(r.seconds_regions) << " s growing their regions\n";
    if (!r.message.empty()) std::cout << "  note: " << r.message << "\n";
    for (const auto& n : object.notes()) std::cout << "  note: " << n << "\n";
  }
  if (r.grasps.empty()) {
    std::cerr << "certgrasp: error: " << r.message << "\n";
    return kGeometry;
  }
  return kOk;
}

}  // namespace

void register_grasp(CLI::App& app, int& result) {
  auto opts = std::make_shared<GraspOptions>();
  CLI::App* sub = app.add_subcommand(
      "grasp", "find locally optimal force-closure grasps on a mesh or point cloud (float search, exact certificate)");
  sub->footer(
      "Hill climbing over point neighbours from random (or --initial) starts with restarts; the\n"
      "search uses the float quality, the returned grasps are certified in exact arithmetic and\n"
      "checked exactly to be local optima (no single neighbour move improves Q^2); with --arith float\n"
      "they keep their float answers and are checked in float, nothing certified.\n"
      "Progress goes to stderr (silence with --quiet). Exit code 3: no force-closure grasp found.\n"
      "Examples:\n"
      "  certgrasp grasp --mesh data/box.off --fingers 4 --model hard --mu 1/2 --json\n"
      "  certgrasp grasp --mesh data/cylinder.off --fingers 3 --model sfl --mu 0.3 --mu-torsion 0.1 \\\n"
      "      --seed 7 --restarts 16 --best 3 --min-spacing 4 --time-budget 30\n"
      "  certgrasp grasp --mesh data/box.off --fingers 4 --mu 1/2 --objective icr-total --icr-qr 0.05");
  opts->model.add_to(*sub, true);
  sub->add_option("--fingers,-n", opts->fingers, "number of contacts n >= 2")->required();
  sub->add_option("--seed", opts->seed, "random seed (the result is deterministic for a seed)")
      ->capture_default_str();
  sub->add_option("--restarts", opts->restarts, "number of climbs from different starts")
      ->capture_default_str();
  sub->add_option("--iterations", opts->iterations, "accepted moves per climb at most")
      ->capture_default_str();
  sub->add_option("--move-radius", opts->move_radius,
                  "first move radius of a climb in neighbour rings, halved down to 1 (0 = automatic, 1 = neighbours only)")
      ->capture_default_str();
  sub->add_option("--time-budget", opts->time_budget, "wall-time bound of the search in seconds (0 = none)")
      ->capture_default_str();
  sub->add_option("--best", opts->best, "number of distinct grasps to return")->capture_default_str();
  sub->add_option("--min-spacing", opts->min_spacing,
                  "minimum Hausdorff distance in neighbour hops between returned grasps")
      ->capture_default_str();
  sub->add_option("--initial", opts->initial, "start the first climb from these point indices i,j,k,...");
  sub->add_option("--arith", opts->arith, "arithmetic of the returned grasps: filtered (exact answers, double filter "
                                         "in front), exact, or float (not certified)")
      ->capture_default_str();
  sub->add_flag("--no-verify", opts->no_verify, "skip the exact local-optimum check of the result");
  sub->add_option("--objective", opts->objective,
                  "quality (largest certified Q), icr-total or icr-min (largest certified ICRs, all points or the "
                  "smallest region, among the --candidates best-Q local optima)")
      ->capture_default_str();
  sub->add_option("--icr-alpha", opts->icr_alpha, "ICR objectives: Q_r = alpha Q_s of each candidate (default 1/2)");
  sub->add_option("--icr-qr", opts->icr_qr, "ICR objectives: an absolute Q_r instead of --icr-alpha");
  sub->add_option("--candidates", opts->candidates, "ICR objectives: how many certified local optima are ranked")
      ->capture_default_str();
  add_result_options(*sub, opts->result, "the grasps found");
  sub->add_flag("--quiet,-q", opts->quiet, "no progress on stderr");
  sub->callback([opts, &result]() { result = run(*opts); });
}

}  // namespace certgrasp::cli
