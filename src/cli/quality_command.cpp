// certgrasp quality: force-closure status and exact Ferrari-Canny quality of a wrench set or of
// a grasp on a mesh.
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "certgrasp/closure.hpp"
#include "certgrasp/cross_check.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace certgrasp::cli {

namespace {

struct QualityOptions {
  ModelOptions model;
  std::string wrenches;
  std::string contacts;
  std::string arith = "filtered";
  std::string dump;
  bool json = false;
  bool cross = false;
};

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

std::string status_sentence(ClosureStatus s, int rank) {
  switch (s) {
    case ClosureStatus::interior: return "force closure (origin strictly inside the wrench hull)";
    case ClosureStatus::boundary: return "NOT force closure: the origin lies on the boundary of the wrench hull";
    case ClosureStatus::outside: return "NOT force closure: the origin lies outside the wrench hull";
    case ClosureStatus::degenerate:
      return "NOT force closure: the wrenches span only an affine subspace of dimension " +
             std::to_string(rank) + " < 6";
  }
  return "";
}

int run(const QualityOptions& o) {
  const Arithmetic arith = parse_arithmetic(o.arith);
  const bool from_mesh = o.model.has_object();
  if (from_mesh == !o.wrenches.empty())
    throw InputError("quality", "", "give exactly one of --wrenches FILE, --mesh FILE or --cloud FILE");
  Json out;
  out["arithmetic"] = to_string(arith);
  WrenchSet<Exact> exact_w;
  WrenchSet<Float> float_w;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> notes;
  if (from_mesh) {
    if (o.contacts.empty()) throw InputError("contacts", "", "--mesh and --cloud need --contacts i,j,k");
    const ContactModel model = o.model.contact_model();
    const GraspObject object = o.model.object();
    const std::vector<int> idx = parse_index_list(o.contacts, "contacts");
    out[o.model.mesh.empty() ? "cloud" : "mesh"] = o.model.object_path();
    out["contacts"] = idx;
    out["settings"] = o.model.to_json();
    out["center"] = vec3_json(object.center());
    out["center_given"] = object.center_given();
    out["rho"] = to_string(object.rho());
    GeneratorReport report;
    if (is_certified(arith) || o.cross) {
      exact_w = primitive_wrenches(object.contacts<Exact>(idx), model, object.torque_frame<Exact>(), &report);
      out["mu_effective"] = to_string(report.mu_effective);
      out["mu_effective_double"] = to_double(report.mu_effective);
    }
    if (arith == Arithmetic::floating) {
      float_w = primitive_wrenches(object.contacts<Float>(idx), model, object.torque_frame<Float>());
      if (!o.cross) out["mu_effective"] = to_string(model.mu());
    }
    out["primitives_per_contact"] = model.primitives_per_contact();
    notes = object.notes();
  } else {
    exact_w = read_wrench_file(o.wrenches);
    out["wrenches_file"] = o.wrenches;
    if (arith == Arithmetic::floating) float_w = convert_wrenches<Float>(exact_w);
  }
  out["wrenches"] = is_certified(arith) ? exact_w.size() : float_w.size();
  if (!o.dump.empty()) {
    write_file_atomically(o.dump, [&](std::ostream& s) {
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

  int status_rank = 0;
  ClosureStatus status;
  double quality;
  std::string q2;
  if (is_certified(arith)) {
    FilterStats stats;
    auto r = evaluate_closure(certified_convex_hull(exact_w.wrenches, arith, &stats), arith, &stats);
    out.update(closure_json(r));
    if (arith == Arithmetic::filtered) {
      out["filter"] = filter_json(stats);
      out["exact_fallbacks"] = stats.exact_fallbacks;
    }
    status = r.status, status_rank = r.rank, quality = r.quality, q2 = to_string(r.quality_squared);
  } else {
    auto r = evaluate_closure(convex_hull(float_w.wrenches));
    out.update(closure_json(r));
    status = r.status, status_rank = r.rank, quality = r.quality;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out["seconds"] = seconds;
  if (o.cross) {
    CrossCheck c = cross_check(exact_w.wrenches);
    Json cj;
    cj["agree"] = c.agree();
    cj["exact"] = closure_json(c.exact);
    if (!c.float_failed) cj["float"] = closure_json(c.floating);
    cj["disagreements"] = c.disagreements;
    out["cross_check"] = cj;
  }
  if (!notes.empty()) out["notes"] = notes;

  if (o.json) {
    std::cout << out.dump(2) << '\n';
    return kOk;
  }
  std::cout << "certgrasp quality (" << to_string(arith) << " arithmetic)\n";
  if (from_mesh)
    std::cout << "  object: " << o.model.object_path() << ", contacts " << o.contacts << ", model "
              << o.model.model << ", mu " << o.model.mu << "\n";
  std::cout << "  wrenches: " << out["wrenches"].get<std::size_t>() << ", hull facets: "
            << out["facets"].get<std::size_t>() << ", affine rank: " << status_rank << "\n";
  std::cout << "  status: " << to_string(status) << " -- " << status_sentence(status, status_rank) << "\n";
  std::cout << "  quality Q = " << format_double(quality);
  if (q2.size() > 80) {
    std::cout << "   (Q^2 exact: a rational of " << q2.size() << " characters; --json prints it)";
  } else if (!q2.empty()) {
    std::cout << "   (Q^2 = " << q2 << ", exact)";
  }
  std::cout << "\n";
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
      "  certgrasp quality --mesh data/box.off --contacts 2140,2212,2408,2646 --model sfe --mu 0.3 \\\n"
      "      --mu-torsion 0.1 --J 8 --K 3 --rho auto --dump-wrenches w.txt");
  opts->model.add_to(*sub, false);
  sub->add_option("--wrenches", opts->wrenches, "wrench file: six numbers per line, '#' comments");
  sub->add_option("--contacts", opts->contacts, "contact point indices i,j,k,... (0-based)");
  sub->add_option("--arith", opts->arith, "arithmetic: filtered (exact answers, double filter in front), exact or float")->capture_default_str();
  sub->add_option("--dump-wrenches", opts->dump, "write the primitive wrenches used (exact rationals)");
  sub->add_flag("--json", opts->json, "print one JSON object");
  sub->add_flag("--cross-check", opts->cross, "also run exact and float side by side and report disagreements");
  sub->callback([opts, &result]() { result = run(*opts); });
}

}  // namespace certgrasp::cli
