// Linearisation-error study (design.md section 6): inner vs outer linearisations of the
// hard-finger cone, SFL and SFE models on a set of grasps. Writes CSV files; papers/
// run_linearisation.sh turns them into plots and papers/linearisation.md.
//
//   linearisation --data data --test-data build/test-data --out DIR [--exact-max-prims 26]
//                 [--float-max-prims 250]
//                 [--samples 100] [--parts grasps,gap,sfe,disagree,icr] [--quick]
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
  int samples = 100;
  std::string parts = "grasps,gap,sfe,disagree,icr";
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
  // Two sweeps: J at K = 2, and K at J = 16; plus the full grid on the first object.
  std::vector<int> Js = {3, 4, 6, 8, 12, 16, 24, 32}, Ks = {1, 2, 3, 4, 6, 8};
  if (opt.quick) Js = {3, 4}, Ks = {1, 2};
  for (std::size_t oi = 0; oi < objs.size(); ++oi) {
    const auto& o = objs[oi];
    std::vector<std::pair<int, int>> pts;
    for (int J : Js)
      for (int K : Ks)
        if (oi == 0 || K == 2 || J == 16) pts.push_back({J, K});
    for (auto [J, K] : pts) {
      run_point(csv, opt, o, "sfe", J, K);
      std::cerr << "sfe " << o.name << " J=" << J << " K=" << K << '\n';
    }
  }
}

// Random 4-contact grasps (uniform over faces); inner vs outer status per m, float; every
// disagreement with <= 10 primitives per contact is re-checked exactly.
void part_disagree(const Options& opt, const std::vector<Object>& objs) {
  std::ofstream csv(opt.out + "/disagreement.csv");
  csv << "object,model,m,samples,fc_inner,fc_outer,undecided,undecided_exact_checked,"
         "undecided_exact_confirmed,float_failures,joggled,seconds\n";
  // m <= 16: one float hull at m = 64 takes seconds here, times 100 grasps x 20 cases.
  std::vector<int> ms = {3, 4, 5, 6, 8, 10, 12, 16};
  if (opt.quick) ms = {3, 8};
  const int recheck_max = std::min(opt.exact_max_prims, 10);  // exact re-checks up to m = 8 (hard)
  for (const auto& o : objs) {
    std::mt19937_64 rng(12345);
    std::vector<std::vector<int>> grasps;
    const int n = static_cast<int>(o.obj->num_points());
    while (static_cast<int>(grasps.size()) < opt.samples) {
      std::vector<int> g;
      while (g.size() < 4) {
        int p = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
        if (std::find(g.begin(), g.end(), p) == g.end()) g.push_back(p);
      }
      grasps.push_back(g);
    }
    for (const std::string type : {"hard", "sfl"})
      for (int m : ms) {
        const auto t0 = Clock::now();
        const ContactModel in = make_model(type, o.mu_t, m, 0, Linearisation::inner);
        const ContactModel out = make_model(type, o.mu_t, m, 0, Linearisation::outer);
        int fci = 0, fco = 0, und = 0, checked = 0, confirmed = 0, failures = 0, joggled = 0;
        for (const auto& g : grasps) {
          QResult qi, qo;
          try {
            qi = quality<Float>(o, g, in);
            qo = quality<Float>(o, g, out);
          } catch (const Error&) {
            ++failures;
            continue;
          }
          if (!qi.ok || !qo.ok) { ++failures; continue; }
          joggled += (qi.joggle > 0 || qo.joggle > 0);
          const bool a = qi.status == "interior", b = qo.status == "interior";
          fci += a;
          fco += b;
          if (a != b) {
            ++und;
            if (in.primitives_per_contact() <= recheck_max) {
              ++checked;
              const auto ei = quality<Exact>(o, g, in);
              const auto eo = quality<Exact>(o, g, out);
              confirmed += (ei.status == "interior") != (eo.status == "interior");
            }
          }
        }
        csv << o.name << ',' << type << ',' << m << ',' << grasps.size() << ',' << fci << ','
            << fco << ',' << und << ',' << checked << ',' << confirmed << ',' << failures << ','
            << joggled << ',' << format_double(seconds_since(t0)) << '\n';
        csv.flush();
        std::cerr << "disagree " << o.name << ' ' << type << " m=" << m << " undecided " << und
                  << '\n';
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
    else if (a == "--parts") opt.parts = next();
    else if (a == "--quick") opt.quick = true;
    else {
      std::cerr << "usage: linearisation [--data DIR] [--test-data DIR] [--out DIR] "
                   "[--exact-max-prims N] [--float-max-prims N] [--samples S] [--parts grasps,gap,sfe,disagree,icr] "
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
    if (want(opt, "icr")) part_icr(opt, objs);
  } catch (const std::exception& e) {
    std::cerr << "linearisation: error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
