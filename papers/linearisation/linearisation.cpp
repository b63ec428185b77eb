// Linearisation-error study (design.md section 6): inner vs outer linearisations of the
// hard-finger cone, SFL and SFE models on a set of grasps. Writes CSV files; papers/
// run_linearisation.sh turns them into plots and papers/linearisation.md.
//
//   linearisation --data data --test-data build/test-data --out DIR [--exact-max-prims 26]
//                 [--float-max-prims 250] [--sfe-exact-max-prims 22] [--samples 200]
//                 [--timing-grasps 6] [--timing-exact-max-m 12] [--parts grasps,gap,sfe,disagree,timing,icr] [--quick]
//
// Every quality is computed from the library API (primitive_wrenches, convex_hull,
// evaluate_closure, independent_contact_regions). Column `arith` says whether a row is exact
// (GMP rationals, CGAL hull, certified) or float (double, qhull, not certified).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

namespace {

using namespace certgrasp;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Object {
  std::string name, kind, path;
  std::unique_ptr<GraspObject> obj;
  std::vector<int> grasp;
  Exact mu_t;  // torsion coefficient, rho / 4 (so the scaled torsion is 0.25)
  std::vector<double> face_area;
};

const Exact kMu(1, 2);

std::string join(const std::vector<int>& v, char sep = ' ') {
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? std::string(1, sep) : "") << v[i];
  return s.str();
}

ContactModel make_model(const std::string& type, const Exact& mut, int m, int K, Linearisation lin) {
  if (type == "hard") return ContactModel::hard(kMu, m, lin);
  if (type == "sfl") return ContactModel::sfl(kMu, mut, m, lin);
  return ContactModel::sfe(kMu, mut, m, K, lin);
}

struct QResult {
  std::string status;
  double q = 0;
  double seconds = 0;
  std::size_t facets = 0;
  bool ok = true;
  double joggle = 0;  // float only: relative perturbation needed after qhull failures (0: none)
};

// Float: when qhull fails (it does on some large SFL/SFE sets: many primitives on one circle
// about a common centre), retry with every coordinate moved by a seeded random relative
// perturbation of at most 1e-10, 1e-9, 1e-8 (far below the gaps measured); the row records it.
template <class T>
QResult quality(const Object& o, const std::vector<int>& grasp, const ContactModel& model) {
  QResult r;
  const auto t0 = Clock::now();
  const auto w = primitive_wrenches<T>(o.obj->contacts<T>(grasp), model, o.obj->torque_frame<T>());
  const int attempts = is_exact_v<T> ? 1 : 4;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    try {
      std::vector<Wrench<T>> pts = w.wrenches;
      double eps = 0;
      if constexpr (!is_exact_v<T>) {
        if (attempt > 0) {
          eps = std::pow(10.0, -11 + attempt);
          std::mt19937_64 rng(static_cast<std::uint64_t>(attempt));
          std::uniform_real_distribution<double> u(-1.0, 1.0);
          for (auto& p : pts)
            for (auto& x : p) x += eps * u(rng) * std::max(1.0, std::abs(x));
        }
      }
      const auto c = evaluate_closure(convex_hull<T>(pts));
      r.status = to_string(c.status);
      r.q = c.quality;
      r.facets = c.num_facets;
      r.ok = true;
      r.joggle = eps;
      break;
    } catch (const HullError& e) {
      r.status = "hull_error";
      r.ok = false;
      std::cerr << "hull error (" << o.name << ", " << to_string(model.type()) << ' ' << model.edges()
                << '/' << model.latitudes() << ", attempt " << attempt << "): " << e.what() << '\n';
    }
  }
  r.seconds = seconds_since(t0);
  return r;
}

struct Options {
  std::string data = "data", test_data = "build/test-data", out = "linearisation-out";
  int exact_max_prims = 26;
  int float_max_prims = 250;
  int samples = 200;
  int sfe_exact_max_prims = 22;
  int timing_grasps = 6;
  int timing_exact_max_m = 12;
  std::string parts = "grasps,gap,sfe,disagree,timing,icr";
  bool quick = false;
};

bool want(const Options& opt, const std::string& part) {
  return ("," + opt.parts + ",").find("," + part + ",") != std::string::npos;
}

std::vector<Object> load_objects(const Options& opt) {
  struct Spec { std::string name, kind, path; };
  std::vector<Spec> specs = {
      {"ellipsoid", "synthetic", opt.data + "/ellipsoid.off"},
      {"box", "synthetic", opt.data + "/box.off"},
      {"cylinder", "synthetic", opt.data + "/cylinder.off"},
      {"elephant", "real", opt.test_data + "/elephant.off"},
      {"fandisk", "real", opt.test_data + "/fandisk.off"},
  };
  if (opt.quick) specs.resize(2);
  std::vector<Object> out;
  for (const auto& s : specs) {
    Object o;
    o.name = s.name;
    o.kind = s.kind;
    o.path = s.path;
    ObjectOptions oo;
    oo.rho_auto = true;
    o.obj = std::make_unique<GraspObject>(GraspObject::from_mesh(read_mesh(s.path), oo));
    o.mu_t = o.obj->rho() / 4;
    const auto& mesh = o.obj->mesh();
    for (const auto& f : mesh.faces) {
      const auto& a = mesh.vertices[f[0]];
      const auto& b = mesh.vertices[f[1]];
      const auto& c = mesh.vertices[f[2]];
      const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
      const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      o.face_area.push_back(0.5 * std::sqrt(cx * cx + cy * cy + cz * cz));
    }
    // The grasp: synthesized for the inner hard cone, m = 8, mu = 1/2 (deterministic seed).
    SynthesisSettings ss{.model = ContactModel::hard(kMu, 8), .fingers = 4};
    ss.seed = 1;
    ss.restarts = opt.quick ? 2 : 6;
    ss.verify_local_optimum = false;
    const auto sr = synthesize(*o.obj, ss);
    if (sr.grasps.empty()) throw std::runtime_error("no grasp found on " + s.name + ": " + sr.message);
    o.grasp = sr.grasps.front().contacts;
    std::cerr << "object " << s.name << ": " << mesh.num_faces() << " faces, rho "
              << to_double(o.obj->rho()) << ", grasp " << join(o.grasp) << ", Q(hard m=8 inner) "
              << sr.grasps.front().exact.quality << "\n";
    out.push_back(std::move(o));
  }
  return out;
}

void write_gap_row(std::ofstream& csv, const Object& o, const std::string& type, int m, int K,
                   const std::string& arith, const ContactModel& in, const QResult& qi,
                   const QResult& qo) {
  const double gap = qo.q > 0 ? (qo.q - qi.q) / qo.q : std::nan("");
  csv << o.name << ',' << o.kind << ',' << type << ',' << m << ',' << K << ','
      << in.primitives_per_contact() << ',' << arith << ',' << qi.status << ',' << qo.status << ','
      << format_double(qi.q) << ',' << format_double(qo.q) << ',' << format_double(gap) << ','
      << qi.facets << ',' << qo.facets << ',' << format_double(qi.seconds) << ','
      << format_double(qo.seconds) << ',' << format_double(std::max(qi.joggle, qo.joggle)) << '\n';
  csv.flush();
}

void run_point(std::ofstream& csv, const Options& opt, const Object& o, const std::string& type,
               int m, int K) {
  const ContactModel in = make_model(type, o.mu_t, m, K, Linearisation::inner);
  const ContactModel out = make_model(type, o.mu_t, m, K, Linearisation::outer);
  if (in.primitives_per_contact() <= opt.float_max_prims) {
    const auto qi = quality<Float>(o, o.grasp, in);
    const auto qo = quality<Float>(o, o.grasp, out);
    write_gap_row(csv, o, type, m, K, "float", in, qi, qo);
  }
  if (in.primitives_per_contact() <= opt.exact_max_prims) {
    const auto qi = quality<Exact>(o, o.grasp, in);
    const auto qo = quality<Exact>(o, o.grasp, out);
    write_gap_row(csv, o, type, m, K, "exact", in, qi, qo);
  }
}

const char* kGapHeader =
    "object,kind,model,m_or_J,K,primitives_per_contact,arith,status_inner,status_outer,q_inner,"
    "q_outer,rel_gap,facets_inner,facets_outer,seconds_inner,seconds_outer,joggle\n";

void part_gap(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/gap_hard_sfl.csv");
  csv << kGapHeader;
  std::vector<int> ms = {3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 40, 48, 64};
  if (opt.quick) ms = {3, 4, 8};
  for (const auto& o : objs)
    for (const std::string type : {"hard", "sfl"})
      for (int m : ms) {
        run_point(csv, opt, o, type, m, 0);
        std::cerr << "gap " << o.name << ' ' << type << " m=" << m << '\n';
      }
}

void part_sfe(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/gap_sfe.csv");
  csv << kGapHeader;
  // The full (J, K) grid up to J = 16, K = 4 (at most 114 primitives per contact) on every
  // object; on the first object also J = 24, 32 and K = 6, 8 (up to --float-max-prims). Exact
  // hulls up to --sfe-exact-max-prims primitives per contact.
  std::vector<int> Js = {3, 4, 6, 8, 12, 16, 24, 32}, Ks = {1, 2, 3, 4, 6, 8};
  if (opt.quick) Js = {3, 4}, Ks = {1, 2};
  Options o_opt = opt;
  o_opt.exact_max_prims = std::min(opt.exact_max_prims, opt.sfe_exact_max_prims);
  for (std::size_t oi = 0; oi < objs.size(); ++oi) {
    const auto& o = objs[oi];
    for (int J : Js)
      for (int K : Ks) {
        if (oi != 0 && (J > 16 || K > 4)) continue;
        run_point(csv, o_opt, o, "sfe", J, K);
        std::cerr << "sfe " << o.name << " J=" << J << " K=" << K << '\n';
      }
  }
}

// Random 4-contact grasps, 4 distinct faces drawn uniformly (seeded per object).
std::vector<std::vector<int>> random_grasps(const Object& o, int count) {
  std::mt19937_64 rng(12345);
  std::vector<std::vector<int>> grasps;
  const int n = static_cast<int>(o.obj->num_points());
  while (static_cast<int>(grasps.size()) < count) {
    std::vector<int> g;
    while (g.size() < 4) {
      int p = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
      if (std::find(g.begin(), g.end(), p) == g.end()) g.push_back(p);
    }
    grasps.push_back(g);
  }
  return grasps;
}

struct Sandwich {
  bool ok = false;
  bool fc_inner = false, fc_outer = false;
  double q_inner = 0, q_outer = 0;
  double seconds = 0;
};

// Inner and outer status and quality of one grasp, in `mode` (the library's sandwich).
Sandwich sandwich(const Object& o, const std::vector<int>& g, const ContactModel& model, Arithmetic mode) {
  Sandwich s;
  GraspQualitySettings gs{.model = model, .linearisation = QualityLinearisation::sandwich};
  gs.arithmetic = mode;
  const auto t0 = Clock::now();
  try {
    const GraspQuality q = grasp_quality(*o.obj, g, gs);
    s.fc_inner = q.inner->status() == ClosureStatus::interior;
    s.fc_outer = q.outer->status() == ClosureStatus::interior;
    s.q_inner = q.quality_lower;
    s.q_outer = q.quality_upper;
    s.ok = true;
  } catch (const HullError&) {
    s.ok = false;
  }
  s.seconds = seconds_since(t0);
  return s;
}

// Inner vs outer force closure of random grasps per m: certified statuses (filtered mode, the
// exact answers), and the float sandwich beside them. Undecided: outer force closure, inner not
// (nothing proven about the true grasp at this m).
void part_disagree(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/disagreement.csv");
  csv << "object,model,m,samples,fc_inner,fc_outer,undecided,float_failures,float_undecided,"
         "float_wrong_inner,float_wrong_outer,seconds_filtered,seconds_float\n";
  std::vector<int> ms = {3, 4, 5, 6, 8, 10, 12, 16};
  if (opt.quick) ms = {3, 8};
  for (const auto& o : objs) {
    const auto grasps = random_grasps(o, opt.quick ? 20 : opt.samples);
    for (const std::string type : {"hard", "sfl"})
      for (int m : ms) {
        const ContactModel model = make_model(type, o.mu_t, m, 0, Linearisation::inner);
        int fci = 0, fco = 0, und = 0, failures = 0, fund = 0, wi = 0, wo = 0;
        double tc = 0, tf = 0;
        for (const auto& g : grasps) {
          const Sandwich c = sandwich(o, g, model, Arithmetic::filtered);
          const Sandwich f = sandwich(o, g, model, Arithmetic::floating);
          tc += c.seconds;
          tf += f.seconds;
          CERTGRASP_ASSERT(c.ok, "the certified hull does not fail");
          CERTGRASP_ASSERT(!(c.fc_inner && !c.fc_outer), "inner force closure implies outer");
          fci += c.fc_inner;
          fco += c.fc_outer;
          und += c.fc_outer && !c.fc_inner;
          if (!f.ok) {
            ++failures;
            continue;
          }
          fund += f.fc_outer != f.fc_inner;
          wi += f.fc_inner != c.fc_inner;
          wo += f.fc_outer != c.fc_outer;
        }
        csv << o.name << ',' << type << ',' << m << ',' << grasps.size() << ',' << fci << ',' << fco << ','
            << und << ',' << failures << ',' << fund << ',' << wi << ',' << wo << ',' << format_double(tc)
            << ',' << format_double(tf) << '\n';
        csv.flush();
        std::cerr << "disagree " << o.name << ' ' << type << " m=" << m << " undecided " << und << "/" << fco
                  << '\n';
      }
  }
}

// Runtime against accuracy per m (hard finger): the sandwich of the object's grasp and of the
// first `timing_grasps` random grasps that are outer force closure at m = 8, in exact, filtered
// and float arithmetic; the relative gap of each grasp at that m.
void part_timing(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/timing.csv");
  csv << "object,m,grasps,arith,seconds_mean,seconds_max,rel_gap_mean,rel_gap_min,rel_gap_max,agree\n";
  std::vector<int> ms = {3, 4, 6, 8, 12, 16, 24};
  if (opt.quick) ms = {3, 8};
  for (const auto& o : objs) {
    std::vector<std::vector<int>> set = {o.grasp};
    const ContactModel m8 = make_model("hard", o.mu_t, 8, 0, Linearisation::inner);
    for (const auto& g : random_grasps(o, opt.samples)) {
      if (static_cast<int>(set.size()) > (opt.quick ? 2 : opt.timing_grasps)) break;
      const Sandwich s = sandwich(o, g, m8, Arithmetic::floating);
      if (s.ok && s.fc_inner && s.fc_outer) set.push_back(g);
    }
    for (int m : ms) {
      const ContactModel model = make_model("hard", o.mu_t, m, 0, Linearisation::inner);
      std::vector<Sandwich> ref;
      for (Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact, Arithmetic::floating}) {
        if (mode == Arithmetic::exact && m > opt.timing_exact_max_m) continue;
        double total = 0, worst = 0, gsum = 0, gmin = 1e300, gmax = 0;
        int n = 0, agree = 0;
        for (std::size_t i = 0; i < set.size(); ++i) {
          const Sandwich s = sandwich(o, set[i], model, mode);
          CERTGRASP_ASSERT(s.ok || mode == Arithmetic::floating, "only the float hull may fail");
          if (!s.ok) continue;
          ++n;
          total += s.seconds;
          worst = std::max(worst, s.seconds);
          const double gap = s.q_outer > 0 ? (s.q_outer - s.q_inner) / s.q_outer : 0;
          gsum += gap;
          gmin = std::min(gmin, gap);
          gmax = std::max(gmax, gap);
          if (mode == Arithmetic::filtered) {
            ref.push_back(s);
            ++agree;
          } else {
            const Sandwich& r = ref[i];
            agree += r.fc_inner == s.fc_inner && r.fc_outer == s.fc_outer &&
                     std::abs(r.q_inner - s.q_inner) <= 1e-12 * std::max(1.0, r.q_inner) &&
                     std::abs(r.q_outer - s.q_outer) <= 1e-12 * std::max(1.0, r.q_outer);
          }
        }
        csv << o.name << ',' << m << ',' << n << ',' << to_string(mode) << ',' << format_double(n ? total / n : 0)
            << ',' << format_double(worst) << ',' << format_double(n ? gsum / n : 0) << ',' << format_double(gmin)
            << ',' << format_double(gmax) << ',' << agree << '\n';
        csv.flush();
      }
      std::cerr << "timing " << o.name << " m=" << m << '\n';
    }
  }
}

// ICR sizes, inner vs outer hard cone at fixed Q_r, per m (float; exact at m = 4 and 8).
template <class T>
void icr_row(std::ofstream& csv, const Object& o, int m, const Exact& qr, Linearisation lin,
             const char* arith) {
  IcrSettings s{.model = ContactModel::hard(kMu, m, lin), .contacts = o.grasp};
  s.qr = qr;
  const auto t0 = Clock::now();
  std::string status = "ok";
  std::size_t faces = 0;
  double area = 0, qs = 0;
  std::vector<std::size_t> per;
  try {
    const auto r = independent_contact_regions<T>(*o.obj, s);
    qs = r.qs;
    for (const auto& reg : r.nominal.regions) {
      per.push_back(reg.size());
      faces += reg.size();
      for (int f : reg) area += o.face_area[f];
    }
  } catch (const Error& e) {
    status = "failed";
  }
  std::ostringstream ps;
  for (std::size_t i = 0; i < per.size(); ++i) ps << (i ? " " : "") << per[i];
  csv << o.name << ',' << m << ',' << to_string(lin) << ',' << arith << ',' << format_double(to_double(qr))
      << ',' << format_double(qs) << ',' << status << ',' << faces << ',' << ps.str() << ','
      << format_double(area) << ',' << format_double(seconds_since(t0)) << '\n';
  csv.flush();
}

void part_icr(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/icr_sizes.csv");
  csv << "object,m,linearisation,arith,q_r,q_s,status,faces_total,faces_per_region,area_total,"
         "seconds\n";
  std::vector<int> ms = {3, 4, 6, 8, 12, 16, 32, 64};
  if (opt.quick) ms = {3, 8};
  for (const auto& o : objs) {
    // Q_r: half the float inner quality at m = 3, rounded down to 3 significant digits.
    const auto q3 = quality<Float>(o, o.grasp, ContactModel::hard(kMu, 3));
    const double target = 0.5 * q3.q;
    const double scale = std::pow(10.0, std::floor(std::log10(target)) - 2);
    const Exact qr = Exact(static_cast<long>(std::floor(target / scale))) *
                     parse_rational(format_double(scale));
    for (int m : ms) {
      for (auto lin : {Linearisation::inner, Linearisation::outer}) {
        icr_row<Float>(csv, o, m, qr, lin, "float");
        if (m == 4 || m == 8) icr_row<Exact>(csv, o, m, qr, lin, "exact");
      }
      std::cerr << "icr " << o.name << " m=" << m << '\n';
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--data") opt.data = next();
    else if (a == "--test-data") opt.test_data = next();
    else if (a == "--out") opt.out = next();
    else if (a == "--exact-max-prims") opt.exact_max_prims = std::stoi(next());
    else if (a == "--float-max-prims") opt.float_max_prims = std::stoi(next());
    else if (a == "--samples") opt.samples = std::stoi(next());
    else if (a == "--sfe-exact-max-prims") opt.sfe_exact_max_prims = std::stoi(next());
    else if (a == "--timing-grasps") opt.timing_grasps = std::stoi(next());
    else if (a == "--timing-exact-max-m") opt.timing_exact_max_m = std::stoi(next());
    else if (a == "--parts") opt.parts = next();
    else if (a == "--quick") opt.quick = true;
    else {
      std::cerr << "usage: linearisation [--data DIR] [--test-data DIR] [--out DIR] "
                   "[--exact-max-prims N] [--float-max-prims N] [--sfe-exact-max-prims N] [--samples S] "
                   "[--timing-grasps G] [--timing-exact-max-m M] [--parts grasps,gap,sfe,disagree,timing,icr] "
                   "[--quick]\n";
      return a == "--help" ? 0 : 1;
    }
  }
  try {
    std::filesystem::create_directories(opt.out);
    const auto objs = load_objects(opt);
    if (want(opt, "grasps")) {
      std::ofstream csv(opt.out + "/grasps.csv");
      csv << "object,kind,path,faces,rho,mu,mu_torsion,contacts\n";
      for (const auto& o : objs)
        csv << o.name << ',' << o.kind << ',' << o.path << ',' << o.obj->mesh().num_faces() << ','
            << format_double(to_double(o.obj->rho())) << ',' << to_string(kMu) << ','
            << format_double(to_double(o.mu_t)) << ',' << join(o.grasp) << '\n';
    }
    if (want(opt, "gap")) part_gap(opt, objs);
    if (want(opt, "sfe")) part_sfe(opt, objs);
    if (want(opt, "disagree")) part_disagree(opt, objs);
    if (want(opt, "timing")) part_timing(opt, objs);
    if (want(opt, "icr")) part_icr(opt, objs);
  } catch (const std::exception& e) {
    std::cerr << "linearisation: error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
