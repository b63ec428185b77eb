// certgrasp quality: force-closure status and exact Ferrari-Canny quality of a wrench set or of
// a grasp on a mesh.
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/quality/cross_check.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/io/output_path.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "cli_common.hpp"
#include "progress.hpp"
#include "commands.hpp"

namespace certgrasp::cli {

namespace {

struct QualityOptions {
  ModelOptions model;
  std::string wrenches;
  std::string contacts;
  std::string arith = "filtered";
  std::string dump;
  std::string kappa = "1", theta = "0";
  std::string task;  ///< --task-wrenches FILE
  ResultOutput result;
  bool cross = false;
  bool quiet = false;
};

std::string status_sentence(ClosureStatus s, int rank) {
  switch (s) {
    case ClosureStatus::interior: return "the origin lies strictly inside the wrench hull";
    case ClosureStatus::boundary: return "the origin lies on the boundary of the wrench hull";
    case ClosureStatus::outside: return "the origin lies outside the wrench hull";
    case ClosureStatus::degenerate:
      return "the wrenches span only an affine subspace of dimension " + std::to_string(rank) + " < 6";
  }
  return "";
}

ClosureStatus parse_status(const std::string& s) {
  for (ClosureStatus c : {ClosureStatus::interior, ClosureStatus::boundary, ClosureStatus::outside})
    if (to_string(c) == s) return c;
  return ClosureStatus::degenerate;
}

/// What the result proves, in words.
std::string certifies_sentence(Certifies c, Arithmetic arith, bool wrench_file, bool sandwich) {
  if (!is_certified(arith))
    return "nothing is certified (float arithmetic decides in double; use --arith filtered or exact)";
  const std::string about = wrench_file ? "the given wrench set" : "the true (non-linearised) grasp";
  switch (c) {
    case Certifies::force_closure: return "certified: " + about + " is force closure";
    case Certifies::not_force_closure: return "certified: " + about + " is NOT force closure";
    case Certifies::nothing: break;
  }
  if (sandwich)
    return "nothing is certified about the true grasp: the inner hull misses the origin and the outer one holds it "
           "(more edges narrow the bracket)";
  return "nothing is certified about the true grasp (an inner hull without the origin inside, or an outer hull "
         "with it inside, proves nothing; try --linearisation sandwich or more edges)";
}

void write_dump(const std::string& path, Arithmetic arith, const WrenchSet<Exact>& exact_w,
                const WrenchSet<Float>& float_w) {
  write_file_atomically(path, [&](std::ostream& s) {
    if (is_certified(arith)) {
      write_wrenches(s, exact_w);
    } else {
      WrenchSet<Exact> as_exact;
      for (std::size_t k = 0; k < float_w.size(); ++k) {
        Wrench<Exact> w;
        for (int i = 0; i < 6; ++i) w[i] = exact_from_double(float_w.wrenches[k][i]);
        as_exact.add(w, float_w.contact_of[k]);
      }
      write_wrenches(s, as_exact);
    }
  });
}

int run(const QualityOptions& o) {
  const Arithmetic arith = parse_arithmetic(o.arith);
  const bool from_mesh = o.model.has_object();
  if (from_mesh == !o.wrenches.empty())
    throw InputError("quality", "", "give exactly one of --wrenches FILE, --mesh FILE or --cloud FILE");
  if (from_mesh) {
    o.model.refuse_options_that_do_not_apply();
  } else {
    std::vector<std::string> grasp_options = ModelOptions::option_names();
    grasp_options.insert(grasp_options.end(), {"--contacts", "--kappa", "--normal-uncertainty"});
    for (const auto& name : grasp_options)
      refuse_if_given(*o.model.app, name,
                      "it describes a grasp on an object (--mesh or --cloud); a wrench file is its own contact "
                      "model");
  }
  check_output_paths({o.model.mesh, o.model.cloud, o.wrenches, o.task}, {o.dump, o.result.file()});
  Uncertainty u;
  u.kappa = parse_rational(o.kappa, "kappa");
  u.theta_degrees = parse_rational(o.theta, "normal-uncertainty");
  u.validate();
  Json out;
  out["arithmetic"] = to_string(arith);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> notes;
  std::optional<GraspQuality> g;
  WrenchSet<Exact> exact_w;  // the wrenches decided (inner side of a sandwich), for dump and cross-check
  WrenchSet<Float> float_w;
  Certifies certified = Certifies::nothing;
  std::optional<GraspObject> object;  // built once: for the quality and, in float mode, the cross-check
  std::vector<int> idx;
  if (from_mesh) {
    if (o.contacts.empty()) throw InputError("contacts", "", "--mesh and --cloud need --contacts i,j,k");
    GraspQualitySettings settings{o.model.contact_model(true), parse_quality_linearisation(o.model.linearisation),
                                  u, arith};
    object.emplace(o.model.object());
    idx = parse_contacts(o.contacts, settings.model);
    out[o.model.mesh.empty() ? "cloud" : "mesh"] = o.model.object_path();
    out["contacts"] = idx;
    out["settings"] = o.model.to_json();
    g = grasp_quality(*object, idx, settings, terminal_progress("quality", o.quiet));
    certified = g->certifies;
    out.update(report::grasp_quality_json(*object, *g, u));
    const QualitySide& main = g->inner ? *g->inner : *g->outer;
    exact_w = main.exact_wrenches;
    float_w = main.float_wrenches;
    notes = object->notes();
    for (const auto& n : report::grasp_quality_notes(*g, u)) notes.push_back(n);
  } else {
    exact_w = read_wrench_file(o.wrenches);
    out["wrenches_file"] = o.wrenches;
    if (arith == Arithmetic::floating) float_w = convert_wrenches<Float>(exact_w);
    const WrenchSetQuality q = wrench_set_quality(exact_w, arith, terminal_progress("quality", o.quiet));
    certified = q.certifies;
    out.update(report::wrench_set_quality_json(q));
  }
  if (!o.dump.empty()) write_dump(o.dump, arith, exact_w, float_w);
  std::string task_line;
  if (!o.task.empty()) {
    // T ⊆ CH(W) and the largest scale (docs/design.md section 3.2), on the exact hull of the
    // wrenches decided (the inner side of a sandwich). Certifies only an inner side or a wrench set.
    if (!is_certified(arith))
      throw InputError("task-wrenches", o.task, "needs a certified arithmetic (--arith filtered or exact)");
    const TaskWrenchSpace task = read_task_wrench_file(o.task);
    const ConvexHull<Exact> hull = certified_convex_hull(exact_w.wrenches, arith);
    Json t;
    t["file"] = o.task;
    t["kind"] = to_string(task.kind);
    const bool proves = !g || g->inner.has_value();
    if (hull.affine_rank < 6) {
      t["contained"] = nullptr;
      t["certified"] = false;
      t["reason"] = "the wrench hull is not full-dimensional (affine rank " + std::to_string(hull.affine_rank) + ")";
      task_line = "task wrench set: not decided (" + t["reason"].get<std::string>() + ")";
    } else {
      const TaskContainment c = task_containment(hull, task);
      t["contained"] = c.contained;
      if (!c.contained) t["violated_facet"] = c.violated_facet;
      t["certified"] = proves && c.contained;
      t["scale_exists"] = c.scale_exists;
      t["scale_unbounded"] = c.scale_unbounded;
      t["scale_exact"] = c.scale_exact;
      if (c.scale_exists && !c.scale_unbounded) {
        t["scale"] = to_string(c.scale);
        t["scale_double"] = to_double(c.scale);
      }
      const std::string about = from_mesh ? "the true grasp's wrench space" : "the hull of the given wrenches";
      task_line = c.contained ? (proves ? "certified: the task wrench set lies inside " + about
                                        : "the task wrench set lies inside the outer hull (nothing is certified)")
                              : std::string("the task wrench set is NOT inside the hull computed (facet ") +
                                    std::to_string(c.violated_facet) + ")" +
                                    (from_mesh ? "; nothing is certified about the true grasp" : "");
      if (c.scale_exists && !c.scale_unbounded)
        task_line += "; largest scale " + std::string(c.scale_exact ? "t = " : "t >= ") + format_double(to_double(c.scale));
    }
    out["task"] = t;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out["seconds"] = seconds;
  if (o.cross) {
    // Float mode keeps no exact wrenches: the library builds them for the same model.
    out["cross_check"] = report::cross_check_json(
        exact_w.size() > 0 ? cross_check(exact_w.wrenches)
                           : cross_check(*object, idx, (g->inner ? *g->inner : *g->outer).model));
  }
  if (!notes.empty()) out["notes"] = notes;

  o.result.write(out);
  if (o.result.to_stdout()) return kOk;
  std::cout << "certgrasp quality (" << to_string(arith) << " arithmetic";
  if (g) std::cout << ", " << to_string(g->linearisation) << " linearisation";
  std::cout << ")\n";
  if (from_mesh)
    std::cout << "  object: " << o.model.object_path() << ", contacts " << o.contacts << ", model "
              << o.model.model << (o.model.mu.empty() ? "" : ", mu " + o.model.mu) << "\n";
  auto print_side = [&](const std::string& label, const Json& j) {
    std::cout << "  " << label << "wrenches: " << j["wrenches"].get<std::size_t>() << ", hull facets: "
              << j["facets"].get<std::size_t>() << ", affine rank: " << j["rank"].get<int>() << "\n";
    std::cout << "  " << label << "status: " << j["status"].get<std::string>() << " -- "
              << status_sentence(parse_status(j["status"].get<std::string>()), j["rank"].get<int>()) << "\n";
    std::cout << "  " << label << "quality Q = " << format_double(j["quality"].get<double>());
    if (j.contains("quality_squared")) {
      const std::string q2 = j["quality_squared"].get<std::string>();
      if (q2.size() > 80)
        std::cout << "   (Q^2 exact: a rational of " << q2.size() << " characters; --json prints it)";
      else
        std::cout << "   (Q^2 = " << q2 << ", exact)";
    }
    std::cout << "\n";
  };
  if (g && g->linearisation == QualityLinearisation::sandwich) {
    print_side("inner ", out["inner"]);
    print_side("outer ", out["outer"]);
    std::cout << "  true quality in [" << format_double(g->quality_lower) << ", " << format_double(g->quality_upper)
              << "]" << (is_certified(arith) ? " (certified bracket)" : " (double estimates)") << "\n";
  } else {
    print_side("", out);
  }
  std::cout << "  " << certifies_sentence(certified, arith, !from_mesh,
                                                g && g->linearisation == QualityLinearisation::sandwich) << "\n";
  if (!task_line.empty()) std::cout << "  " << task_line << "\n";
  for (const auto& n : notes) std::cout << "  note: " << n << "\n";
  if (o.cross) {
    const auto& cj = out["cross_check"];
    std::cout << "  cross-check exact vs float: " << (cj["agree"].get<bool>() ? "agree" : "DISAGREE") << "\n";
    for (const auto& d : cj["disagreements"]) std::cout << "    " << d.get<std::string>() << "\n";
  }
  std::cout << "  time: " << std::fixed << std::setprecision(3) << seconds << " s\n";
  return kOk;
}

}  // namespace

void register_quality(CLI::App& app, int& result) {
  auto opts = std::make_shared<QualityOptions>();
  CLI::App* sub = app.add_subcommand("quality", "force-closure status and exact Ferrari-Canny quality");
  sub->footer(
      "Examples:\n"
      "  certgrasp quality --wrenches data/cross_polytope.txt\n"
      "  certgrasp quality --mesh data/box.off --contacts 2140,2212,2408,2646 --model hard --mu 1/2 --json\n"
      "  certgrasp quality --mesh data/box.off --contacts 59,1151,1022 --mu 1/5 --edges 4 --linearisation sandwich\n"
      "  certgrasp quality --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2 --normal-uncertainty 10\n"
      "  certgrasp quality --mesh data/box.off --contacts 2140,2212,2408,2646 --model sfe --mu 0.3 \\\n"
      "      --mu-torsion 0.1 --j 8 --k 3 --rho auto --dump-wrenches w.txt");
  opts->model.add_to(*sub, false);
  sub->add_option("--wrenches", opts->wrenches, "wrench file: six numbers per line, '#' comments");
  sub->add_option("--contacts", opts->contacts, "contact point indices i,j,k,... (0-based)");
  sub->add_option("--arith", opts->arith, "arithmetic: filtered (exact answers, double filter in front), exact or float")->capture_default_str();
  sub->add_option("--task-wrenches", opts->task,
                  "required task wrench set: does the hull contain it, and its largest scale (vertices, or 'ellipsoid')");
  sub->add_option("--dump-wrenches", opts->dump,
                  "write the primitive wrenches used (exact rationals; the inner ones of a sandwich)");
  sub->add_option("--kappa", opts->kappa, "friction uncertainty: mu_min = mu / kappa (eq. 3)")->capture_default_str();
  sub->add_option("--normal-uncertainty", opts->theta,
                  "half-angle theta of the cone of true normals, degrees: certified minimal primitives")
      ->capture_default_str();
  add_result_options(*sub, opts->result, "the result");
  sub->add_flag("--cross-check", opts->cross, "also run exact and float side by side and report disagreements");
  sub->add_flag("--quiet,-q", opts->quiet, "no progress on stderr (shown on a terminal for runs over a second)");
  sub->callback([opts, &result]() { result = run(*opts); });
}

}  // namespace certgrasp::cli
