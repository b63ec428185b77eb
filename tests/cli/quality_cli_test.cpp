// Tests of the `certgrasp quality` command (src/cli/quality_command.cpp), run as a separate
// process: the JSON contract, exact Q^2 against the brute-force oracle
// (tests/oracle/brute_force_hull.hpp) on random rational wrench files, --dump-wrenches checked
// against docs/design.md with normals and centroids computed here from the OFF file, and every bad
// input (non-zero exit, one-line stderr message "certgrasp: error: ...").
//
// All files (inputs, dumps) live in a fresh scratch directory (tests/support/temp_dir.hpp); the
// CLI runs with that directory as its working directory.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/vec3.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using V = Vec3<Exact>;

const std::string kCube = std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off";

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

/// True when d is the double nearest to sqrt(q): q lies between the squares of the midpoints
/// from d to its neighbours (decided exactly).
bool is_nearest_sqrt(double d, const Exact& q) {
  if (sgn(q) == 0) return d == 0;
  const Exact e(d);
  const Exact lo = (e + Exact(std::nextafter(d, 0.0))) / 2;
  const Exact hi = (e + Exact(std::nextafter(d, HUGE_VAL))) / 2;
  return lo * lo <= q && q <= hi * hi;
}

using test_support::CliRun;

/// A minimal independent OFF reader (ASCII, triangles, '#' comments) for data/cube.off.
struct OffMesh {
  std::vector<V> vertices;
  std::vector<std::array<int, 3>> faces;
};

OffMesh read_off(const std::string& path) {
  std::ifstream in(path);
  std::stringstream body;
  for (std::string line; std::getline(in, line);) {
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    body << line << '\n';
  }
  std::string magic;
  body >> magic;
  EXPECT_EQ(magic, "OFF");
  int nv = 0, nf = 0, ne = 0;
  body >> nv >> nf >> ne;
  OffMesh m;
  for (int i = 0; i < nv; ++i) {
    std::string x, y, z;
    body >> x >> y >> z;
    m.vertices.push_back({Exact(std::strtod(x.c_str(), nullptr)), Exact(std::strtod(y.c_str(), nullptr)),
                          Exact(std::strtod(z.c_str(), nullptr))});
  }
  for (int i = 0; i < nf; ++i) {
    int k, a, b, c;
    body >> k >> a >> b >> c;
    EXPECT_EQ(k, 3);
    m.faces.push_back({a, b, c});
  }
  return m;
}

class QualityCli : public test_support::TempDirTest {
protected:
  /// certgrasp ARGS, run in dir_.
  CliRun run(const std::vector<std::string>& args) { return test_support::run_cli(args, dir_.string()); }

  Json run_json(const std::vector<std::string>& args) {
    std::vector<std::string> a = args;
    a.push_back("--json");
    const CliRun r = run(a);
    EXPECT_EQ(r.code, 0) << r.err;
    try {
      return Json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out;
      return Json::object();
    }
  }

  /// A bad input: non-zero exit `code`, nothing on stdout, one line on stderr starting with
  /// "certgrasp: error:".
  void expect_error(const std::vector<std::string>& args, int code, const std::string& mentions = "") {
    const CliRun r = run(args);
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    EXPECT_EQ(r.code, code) << cmd << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("certgrasp: error:", 0), 0u) << cmd << "\nstderr: " << r.err;
    EXPECT_FALSE(r.err.empty());
    if (!r.err.empty()) {
      EXPECT_EQ(r.err.back(), '\n') << cmd;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << cmd << "\nmore than one line:\n" << r.err;
    }
    EXPECT_TRUE(r.out.empty()) << cmd << "\nstdout: " << r.out;
    if (!mentions.empty()) EXPECT_NE(r.err.find(mentions), std::string::npos) << cmd << "\nstderr: " << r.err;
  }

  std::string wrench_file(const std::string& name, const std::vector<Wrench<Exact>>& w) {
    std::string text = "# written by quality_cli_test\n";
    for (const auto& x : w) {
      for (int i = 0; i < 6; ++i) text += (i ? " " : "") + to_string(x[i]);
      text += "\n";
    }
    return write(name, text);
  }
};

Wrench<Exact> zero6() {
  Wrench<Exact> w;
  for (auto& x : w) x = 0;
  return w;
}

std::vector<Wrench<Exact>> cross_polytope(int dims = 6) {
  std::vector<Wrench<Exact>> pts;
  for (int i = 0; i < dims; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w = zero6();
      w[i] = s;
      pts.push_back(w);
    }
  return pts;
}

// ------------------------------------------------------------------ JSON contract, wrench files

TEST_F(QualityCli, CrossPolytopeJson) {
  const std::string f = wrench_file("cp.txt", cross_polytope());
  const Json j = run_json({"quality", "--wrenches", f});
  for (const char* key : {"status", "force_closure", "rank", "quality", "quality_squared", "facets", "arithmetic"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["force_closure"], true);
  EXPECT_EQ(j["rank"], 6);
  EXPECT_EQ(j["quality_squared"], "1/6");
  EXPECT_EQ(j["facets"], 64);
  EXPECT_EQ(j["arithmetic"], "filtered");  // the default
  ASSERT_TRUE(j.contains("filter"));
  EXPECT_EQ(j["exact_fallbacks"], j["filter"]["exact_fallbacks"]);
  for (const char* key : {"filtered_decisions", "exact_fallbacks", "hull_fallbacks"})
    EXPECT_TRUE(j["filter"].contains(key)) << key;
  EXPECT_TRUE(is_nearest_sqrt(j["quality"].get<double>(), rat(1, 6))) << j["quality"];
}

// The filtered default and --arith exact give the same answer, string for string.
TEST_F(QualityCli, FilteredAndExactPrintTheSameAnswer) {
  const std::string cp = wrench_file("cp2.txt", cross_polytope());
  const std::string box = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  const std::string boundary = std::string(CERTGRASP_SOURCE_DIR) + "/data/boundary_wrenches.txt";
  const std::vector<std::vector<std::string>> inputs = {
      {"--wrenches", cp},
      {"--wrenches", boundary},
      {"--mesh", box, "--contacts", "2140,2212,2408,2646", "--mu", "1/2", "--edges", "6"},
      {"--mesh", box, "--contacts", "2140,2212,2408,2646", "--model", "sfl", "--mu", "0.3", "--mu-torsion", "0.5",
       "--edges", "5"},
      {"--mesh", box, "--contacts", "2140,2212", "--mu", "1/2", "--edges", "4"}};
  for (const auto& in : inputs) {
    std::vector<std::string> fa = {"quality"}, ea = {"quality", "--arith", "exact"};
    fa.insert(fa.end(), in.begin(), in.end());
    ea.insert(ea.end(), in.begin(), in.end());
    const Json f = run_json(fa), e = run_json(ea);
    SCOPED_TRACE(in[1]);
    for (const char* key : {"status", "force_closure", "rank", "quality", "quality_squared", "facets"})
      EXPECT_EQ(f[key], e[key]) << key;
    EXPECT_FALSE(e.contains("filter"));
  }
}

TEST_F(QualityCli, RationalAndDecimalEntriesAreExact) {
  // An axis-scaled cross-polytope +-a_i e_i: facets sum s_i x_i / a_i <= 1, so
  // Q^2 = 1 / sum_i a_i^-2, written with decimals, p/q and exponents.
  const std::vector<std::string> a = {"1/3", "0.5", "2", "1e0", "1.25", "7/2"};
  std::string text = "# axis-scaled cross polytope\n\n";
  Exact sum = 0;
  for (int i = 0; i < 6; ++i) {
    const Exact ai = parse_rational(a[i]);
    sum += 1 / (ai * ai);
    for (int s : {1, -1}) {
      for (int k = 0; k < 6; ++k) text += (k == i ? (s > 0 ? a[i] : "-" + a[i]) : std::string("0")) + (k < 5 ? " " : "");
      text += s > 0 ? "   # plus\n" : "\n";
    }
  }
  const Json j = run_json({"quality", "--wrenches", write("scaled.txt", text)});
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["quality_squared"], to_string(Exact(1 / sum)));
}

TEST_F(QualityCli, RankFiveIsDegenerate) {
  const Json j = run_json({"quality", "--wrenches", wrench_file("r5.txt", cross_polytope(5))});
  EXPECT_EQ(j["status"], "degenerate");
  EXPECT_EQ(j["rank"], 5);
  EXPECT_EQ(j["force_closure"], false);
  EXPECT_EQ(j["quality"], 0.0);
  EXPECT_EQ(j["quality_squared"], "0");
}

TEST_F(QualityCli, OriginOnBoundaryAndOutside) {
  // Cross-polytope shifted by 1/6 in every coordinate: origin exactly on a facet.
  std::vector<Wrench<Exact>> b = cross_polytope();
  for (auto& w : b)
    for (auto& x : w) x += rat(1, 6);
  const Json jb = run_json({"quality", "--wrenches", wrench_file("b.txt", b)});
  EXPECT_EQ(jb["status"], "boundary");
  EXPECT_EQ(jb["force_closure"], false);
  EXPECT_EQ(jb["quality_squared"], "0");
  // Shifted by 1/5: the origin is outside.
  std::vector<Wrench<Exact>> o = cross_polytope();
  for (auto& w : o)
    for (auto& x : w) x += rat(1, 5);
  const Json jo = run_json({"quality", "--wrenches", wrench_file("o.txt", o)});
  EXPECT_EQ(jo["status"], "outside");
  EXPECT_EQ(jo["quality_squared"], "0");
}

TEST_F(QualityCli, FloatModeHasNoExactQuality) {
  const Json j = run_json({"quality", "--wrenches", wrench_file("cp.txt", cross_polytope()), "--arith", "float"});
  EXPECT_EQ(j["arithmetic"], "float");
  EXPECT_FALSE(j.contains("quality_squared"));
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["rank"], 6);
  EXPECT_NEAR(j["quality"].get<double>(), 1 / std::sqrt(6.0), 1e-12);
}

TEST_F(QualityCli, CrossCheckReportsAgreement) {
  const Json j = run_json({"quality", "--wrenches", wrench_file("cp.txt", cross_polytope()), "--cross-check"});
  ASSERT_TRUE(j.contains("cross_check"));
  EXPECT_EQ(j["cross_check"]["agree"], true);
  EXPECT_TRUE(j["cross_check"]["disagreements"].empty());
}

TEST_F(QualityCli, HumanReadableSummary) {
  const CliRun r = run({"quality", "--wrenches", wrench_file("cp.txt", cross_polytope())});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("interior"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1/6"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(QualityCli, ExactQualityMatchesOracleOnRandomRationalSets) {
  std::mt19937_64 rng(424242);
  auto small_rational = [&] {
    return rat(static_cast<long>(rng() % 19) - 9, static_cast<long>(rng() % 9) + 1);
  };
  int interior = 0;
  for (int trial = 0; trial < 16; ++trial) {
    std::vector<Wrench<Exact>> pts;
    auto perturbed = [&](Wrench<Exact> w) {
      for (auto& x : w) x += small_rational() / 4;
      return w;
    };
    switch (trial % 4) {
      case 0:  // the cross-polytope +-e_i, perturbed (12 points): mostly interior
        for (const auto& w : cross_polytope()) pts.push_back(perturbed(w));
        break;
      case 1:
      case 2: {  // the simplex e_i, -(1,...,1), perturbed, plus 0..3 random points
        for (int i = 0; i < 6; ++i) {
          Wrench<Exact> w = zero6();
          w[i] = 1;
          pts.push_back(perturbed(w));
        }
        pts.push_back(perturbed(Wrench<Exact>{-1, -1, -1, -1, -1, -1}));
        for (int k = static_cast<int>(rng() % 4); k > 0; --k) {
          Wrench<Exact> w;
          for (auto& x : w) x = small_rational();
          pts.push_back(w);
        }
        break;
      }
      default:  // unstructured, 7..12 points: mostly outside
        for (int k = 7 + static_cast<int>(rng() % 6); k > 0; --k) {
          Wrench<Exact> w;
          for (auto& x : w) x = small_rational();
          pts.push_back(w);
        }
    }
    ASSERT_LE(pts.size(), 12u);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Json j = run_json({"quality", "--wrenches", wrench_file("r" + std::to_string(trial) + ".txt", pts)});
    const oracle::Hull h = oracle::brute_force_hull(pts);
    EXPECT_EQ(j["status"], oracle::to_string(oracle::oracle_status(h)));
    EXPECT_EQ(j["rank"], h.affine_rank);
    EXPECT_EQ(j["quality_squared"], to_string(oracle::oracle_quality_squared(h)));
    if (h.affine_rank == 6) EXPECT_EQ(j["facets"], h.facets.size());
    EXPECT_TRUE(is_nearest_sqrt(j["quality"].get<double>(), oracle::oracle_quality_squared(h)));
    interior += j["status"] == "interior";
  }
  EXPECT_GE(interior, 6);
}

// ------------------------------------------------------------------ mesh input

TEST_F(QualityCli, MeshJsonFields) {
  const Json j = run_json({"quality", "--mesh", kCube, "--contacts", "0,3,4,7,8,11", "--model", "hard", "--mu", "0.5",
                           "--edges", "4"});
  for (const char* key : {"status", "force_closure", "rank", "quality", "quality_squared", "facets", "arithmetic",
                          "center", "rho", "mu_effective"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["center"], Json::array({"0", "0", "0"}));
  EXPECT_EQ(j["rho"], "1");
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["rank"], 6);
  const Exact mu_eff = parse_rational(j["mu_effective"].get<std::string>());
  EXPECT_LE(mu_eff, rat(1, 2));
  EXPECT_GE(to_double(mu_eff), 0.5 * (1 - 1e-15));
  const Exact q2 = parse_rational(j["quality_squared"].get<std::string>());
  EXPECT_GT(q2, 0);
  EXPECT_TRUE(is_nearest_sqrt(j["quality"].get<double>(), q2)) << j["quality"];
}

TEST_F(QualityCli, RhoAutoOnCube) {
  const Json j = run_json({"quality", "--mesh", kCube, "--contacts", "0,3,4,7,8,11", "--model", "hard", "--mu", "1/2",
                           "--edges", "4", "--rho", "auto"});
  const Exact r = parse_rational(j["rho"].get<std::string>());
  EXPECT_GE(r * r, 3);
  const Exact prev(std::nextafter(to_double(r), 0.0));
  EXPECT_LT(prev * prev, 3);
}

/// Checks a dump file against docs/design.md for a grasp on data/cube.off.
void check_cube_dump(const std::string& dump, const std::vector<int>& idx, const ContactModel& model, const Exact& rho) {
  const OffMesh mesh = read_off(kCube);
  const V center{0, 0, 0};  // the cube is symmetric about the origin
  // Every line parses back exactly, with the contact column.
  const WrenchSet<Exact> w = read_wrench_file(dump);
  ASSERT_EQ(static_cast<int>(w.size()), model.primitives_per_contact() * static_cast<int>(idx.size()));
  std::vector<int> per_contact(idx.size(), 0);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const int c = w.contact_of[k];
    ASSERT_GE(c, 0);
    ASSERT_LT(c, static_cast<int>(idx.size()));
    ++per_contact[c];
    const auto& face = mesh.faces[idx[c]];
    const V& a = mesh.vertices[face[0]];
    const V& b = mesh.vertices[face[1]];
    const V& d = mesh.vertices[face[2]];
    const V p = Exact(rat(1, 3)) * (a + b + d);  // centroid
    const V N = cross(d - a, b - a);             // inward normal, not unit
    const V f{w.wrenches[k][0], w.wrenches[k][1], w.wrenches[k][2]};
    const V torque{w.wrenches[k][3], w.wrenches[k][4], w.wrenches[k][5]};
    // torque = ((p - c) x f + t N) / rho with t N a rational multiple of the exact normal.
    const V residual = rho * torque - cross(p - center, f);
    const V par = cross(residual, N);
    ASSERT_TRUE(sgn(par[0]) == 0 && sgn(par[1]) == 0 && sgn(par[2]) == 0) << "line " << k + 1;
    const Exact t = dot(residual, N) / squared_norm(N);
    if (model.type() == ContactType::hard) ASSERT_EQ(t, 0) << "line " << k + 1;
    ASSERT_GT(dot(f, N), 0);
    if (model.linearisation() == Linearisation::inner) {
      ASSERT_TRUE(primitive_inside_ideal_set(N, f, t, model)) << "line " << k + 1;
    } else {
      ASSERT_GE(dot(f, N) * dot(f, N), squared_norm(N)) << "outer height below 1, line " << k + 1;
    }
  }
  for (int n : per_contact) EXPECT_EQ(n, model.primitives_per_contact());
}

TEST_F(QualityCli, DumpWrenchesSatisfyTheContract) {
  struct Case {
    std::vector<std::string> args;
    ContactModel model;
  };
  const std::vector<int> idx = {0, 3, 4, 9};  // z = -1, z = +1, y = -1, x = -1
  const std::vector<Case> cases = {
      {{"--model", "hard", "--mu", "1/2", "--edges", "5"}, ContactModel::hard(rat(1, 2), 5)},
      {{"--model", "sfl", "--mu", "0.3", "--mu-torsion", "0.1", "--edges", "4"},
       ContactModel::sfl(rat(3, 10), rat(1, 10), 4)},
      {{"--model", "sfe", "--mu", "0.3", "--mu-torsion", "1/7", "--J", "4", "--K", "2"},
       ContactModel::sfe(rat(3, 10), rat(1, 7), 4, 2)},
      {{"--model", "hard", "--mu", "1/2", "--edges", "5", "--linearisation", "outer"},
       ContactModel::hard(rat(1, 2), 5, Linearisation::outer)},
  };
  for (const auto& rho : {std::string("1"), std::string("auto"), std::string("3/2")}) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      SCOPED_TRACE("case " + std::to_string(i) + " rho " + rho);
      const std::string dump = path("dump" + std::to_string(i) + ".txt");
      std::vector<std::string> args = {"quality", "--mesh", kCube, "--contacts", "0,3,4,9",
                                       "--rho", rho, "--dump-wrenches", dump};
      args.insert(args.end(), cases[i].args.begin(), cases[i].args.end());
      const Json j = run_json(args);
      ASSERT_TRUE(fs::exists(dump));
      const Exact r = parse_rational(j["rho"].get<std::string>());
      if (rho == "3/2") EXPECT_EQ(r, rat(3, 2));
      check_cube_dump(dump, idx, cases[i].model, r);
      // The dumped wrenches, fed back, give the same exact quality.
      const Json back = run_json({"quality", "--wrenches", dump});
      EXPECT_EQ(back["quality_squared"], j["quality_squared"]);
      EXPECT_EQ(back["status"], j["status"]);
    }
  }
}

// ------------------------------------------------------------------ bad input

TEST_F(QualityCli, TaskWrenchesOnTheCrossPolytope) {
  // CH(+-e_i): facets s.x <= 1. The box [-r, r]^6 has h(s) = 6r, the ball of radius r (M = r^2 I)
  // h(s) = r sqrt(6): closed forms of containment and of the largest scale.
  const std::string w = wrench_file("cp.txt", cross_polytope());
  std::vector<Wrench<Exact>> box;
  for (int m = 0; m < 64; ++m) {
    Wrench<Exact> v;
    for (int i = 0; i < 6; ++i) v[i] = (m >> i & 1) ? rat(1, 8) : rat(-1, 8);
    box.push_back(v);
  }
  const Json jb = run_json({"quality", "--wrenches", w, "--task-wrenches", wrench_file("box.txt", box)});
  ASSERT_TRUE(jb.contains("task"));
  EXPECT_EQ(jb["task"]["kind"], "polytope");
  EXPECT_EQ(jb["task"]["contained"], true);
  EXPECT_EQ(jb["task"]["certified"], true);
  EXPECT_EQ(jb["task"]["scale"], "4/3");
  EXPECT_EQ(jb["task"]["scale_exact"], true);
  const std::string ball = write("ball.txt", "ellipsoid\n0 0 0 0 0 0\n1/4 0 0 0 0 0\n0 1/4 0 0 0 0\n0 0 1/4 0 0 0\n"
                                             "0 0 0 1/4 0 0\n0 0 0 0 1/4 0\n0 0 0 0 0 1/4\n");
  const Json je = run_json({"quality", "--wrenches", w, "--task-wrenches", ball});
  EXPECT_EQ(je["task"]["kind"], "ellipsoid");
  EXPECT_EQ(je["task"]["contained"], false) << "r = 1/2: 6 r^2 = 3/2 > 1";
  EXPECT_EQ(je["task"]["certified"], false);
  EXPECT_EQ(je["task"]["scale_exact"], false);
  const Exact t(je["task"]["scale"].get<std::string>());
  EXPECT_LE(6 * t * t / 4, 1) << "t_low (1/2) sqrt(6) <= 1";
  EXPECT_GT(6 * t * t / 4 * (1 + Exact(1, mpz_class(1) << 40)), 1) << "t_low tight";
  expect_error({"quality", "--wrenches", w, "--task-wrenches", write("bad.txt", "ellipsoid\n0 0 0 0 0 0\n")}, 2, "7 rows");
  expect_error({"quality", "--wrenches", w, "--task-wrenches", path("none.txt")}, 2, "none.txt");
  expect_error({"quality", "--wrenches", w, "--arith", "float", "--task-wrenches", wrench_file("b2.txt", box)}, 2,
               "certified arithmetic");
}

TEST_F(QualityCli, BadWrenchFiles) {
  expect_error({"quality", "--wrenches", path("missing.txt")}, 2, "missing.txt");
  expect_error({"quality", "--wrenches", write("num.txt", "1 0 0 0 0 0\n1 2 x 4 5 6\n")}, 2, ":2");
  expect_error({"quality", "--wrenches", write("nan.txt", "1 0 0 0 0 0\n0 0 0\t0 0 0\nnan 0 0 0 0 0\n")}, 2, ":3");
  expect_error({"quality", "--wrenches", write("inf.txt", "1 0 0 0 0 inf\n")}, 2, ":1");
  expect_error({"quality", "--wrenches", write("cols.txt", "1 0 0 0 0 0\n1 0 0 0 0\n")}, 2, ":2");
  expect_error({"quality", "--wrenches", write("cols8.txt", "0 1 0 0 0 0 0 0\n")}, 2, ":1");
  expect_error({"quality", "--wrenches", write("zero.txt", "1 0 0 0 0 1/0\n")}, 2);
  expect_error({"quality", "--wrenches", write("empty.txt", "# nothing\n\n")}, 2);
}

TEST_F(QualityCli, BadModelParameters) {
  const std::vector<std::string> base = {"quality", "--mesh", kCube, "--contacts", "0,3,4,7,8,11"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expect_error(with({"--model", "hard", "--mu", "0"}), 2, "mu");
  expect_error(with({"--model", "hard", "--mu=-1"}), 2, "mu");
  expect_error(with({"--model", "hard", "--mu", "-1"}), 2, "mu");
  expect_error(with({"--model", "hard", "--mu", "abc"}), 2, "mu");
  expect_error(with({"--model", "hard", "--mu", "nan"}), 2, "mu");
  expect_error(with({"--model", "hard"}), 2, "mu");  // --mu missing
  expect_error(with({"--model", "hard", "--mu", "0.5", "--edges", "2"}), 2, "edges");
  expect_error(with({"--model", "sfe", "--mu", "0.5", "--mu-torsion", "0.1", "--J", "2"}), 2, "J");
  expect_error(with({"--model", "sfe", "--mu", "0.5", "--mu-torsion", "0.1", "--K", "0"}), 2, "K");
  expect_error(with({"--model", "sfl", "--mu", "0.5"}), 2, "mu-torsion");
  expect_error(with({"--model", "sfl", "--mu", "0.5", "--mu-torsion", "0"}), 2);
  expect_error(with({"--model", "soft", "--mu", "0.5"}), 2, "model");
  expect_error(with({"--model", "hard", "--mu", "0.5", "--linearisation", "middle"}), 2);
  expect_error(with({"--model", "hard", "--mu", "0.5", "--rho", "0"}), 2, "rho");
  expect_error(with({"--model", "hard", "--mu", "0.5", "--rho", "x"}), 2, "rho");
  expect_error(with({"--model", "hard", "--mu", "0.5", "--center", "1,2"}), 2, "center");
  expect_error(with({"--model", "hard", "--mu", "0.5", "--arith", "double"}), 2, "arith");
}

// Frictionless contacts on data/box.off (centred at the origin, rho 1): the status of seven
// contacts by the brute-force oracle on wrenches (N, p x N) built here from the OFF file (force
// closure does not depend on their lengths, docs/design.md P2.4) is what the CLI certifies, both
// ways; six contacts are degenerate with the reason; friction options are refused.
TEST_F(QualityCli, FrictionlessContactsOnTheBox) {
  const std::string box = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  const OffMesh mesh = read_off(box);
  auto oracle_interior = [&](const std::vector<int>& idx) {
    std::vector<Wrench<Exact>> w;
    for (int f : idx) {
      const V& a = mesh.vertices[mesh.faces[f][0]];
      const V& b = mesh.vertices[mesh.faces[f][1]];
      const V& c = mesh.vertices[mesh.faces[f][2]];
      const V p = Exact(1, 3) * (a + b + c);
      const V N = cross(c - a, b - a);  // inward for counter-clockwise faces
      const V t = cross(p, N);
      w.push_back({N[0], N[1], N[2], t[0], t[1], t[2]});
    }
    return oracle::oracle_status(w) == oracle::Status::interior;
  };
  for (const std::vector<int>& idx : {std::vector<int>{2074, 2190, 2312, 2640, 259, 1691, 2479},
                                      std::vector<int>{2074, 2190, 2312, 2640, 1000, 1691, 2479}}) {
    std::string list;
    for (int f : idx) list += (list.empty() ? "" : ",") + std::to_string(f);
    const bool interior = oracle_interior(idx);
    for (const char* lin : {"inner", "outer", "sandwich"}) {
      const Json j = run_json({"quality", "--mesh", box, "--contacts", list, "--model", "frictionless",
                               "--linearisation", lin});
      EXPECT_EQ(j["certifies"], interior ? "force_closure" : "not_force_closure") << list << " " << lin;
      EXPECT_EQ(j["force_closure"], interior) << list << " " << lin;
      EXPECT_EQ(j["primitives_per_contact"], 1);
    }
  }
  EXPECT_TRUE(oracle_interior({2074, 2190, 2312, 2640, 259, 1691, 2479}));
  EXPECT_FALSE(oracle_interior({2074, 2190, 2312, 2640, 1000, 1691, 2479}));
  const Json six = run_json({"quality", "--mesh", box, "--contacts", "2074,2190,2312,2640,259,1691", "--model",
                             "frictionless"});
  EXPECT_EQ(six["status"], "degenerate");
  EXPECT_EQ(six["certifies"], "not_force_closure");
  ASSERT_TRUE(six.contains("notes"));
  EXPECT_NE(six["notes"].dump().find("at least 7"), std::string::npos) << six["notes"];
  const std::vector<std::string> base = {"quality", "--mesh", box, "--contacts", "2074,2190,2312,2640,259,1691,2479",
                                         "--model", "frictionless"};
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--mu", "1/2"}, {"--edges", "4"}, {"--mu-torsion", "1/10"}, {"--j", "4"}}) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    expect_error(a, 1, extra.front());
  }
  std::vector<std::string> tilted = base;
  for (const char* x : {"--normal-uncertainty", "1"}) tilted.push_back(x);
  expect_error(tilted, 3, "no force common to all its possible normals");
  expect_error({"grasp", "--mesh", box, "--model", "frictionless", "--fingers", "6"}, 2, "at least 7");
}

TEST_F(QualityCli, BadContacts) {
  auto args = [&](const std::string& contacts) {
    return std::vector<std::string>{"quality", "--mesh", kCube, "--contacts", contacts, "--model", "hard", "--mu", "0.5"};
  };
  expect_error(args("0,3,12"), 2, "12");
  expect_error(args("0,3,100000"), 2, "100000");
  expect_error(args("0,3,0"), 2, "duplicate");
  expect_error(args("0,a"), 2, "contacts");
  expect_error(args("0,1.5"), 2, "contacts");
  expect_error({"quality", "--mesh", kCube, "--model", "hard", "--mu", "0.5"}, 2, "contacts");  // none
}

TEST_F(QualityCli, ZeroAreaFaceAsContact) {
  const OffMesh cube = read_off(kCube);
  std::string verts;
  for (const auto& v : cube.vertices) verts += to_string(v[0]) + " " + to_string(v[1]) + " " + to_string(v[2]) + "\n";
  std::string faces;
  for (const auto& f : cube.faces) faces += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  // (a) a face with a repeated vertex: the mesh stays closed (the face has no edges).
  const std::string rep = write("repeated.off", "OFF\n8 13 0\n" + verts + faces + "3 0 0 1\n");
  expect_error({"quality", "--mesh", rep, "--contacts", "0,3,12", "--model", "hard", "--mu", "0.5"}, 2, "12");
  // Control: the other faces of that mesh work.
  EXPECT_EQ(run({"quality", "--mesh", rep, "--contacts", "0,3,4,7,8,11", "--model", "hard", "--mu", "0.5"}).code, 0);
  // (b) a collinear face on three distinct vertices (edge v0-v4 becomes non-manifold: a centre
  // is needed to get past the mesh check).
  const std::string col = write("collinear.off", "OFF\n9 13 0\n" + verts + "0 -1 -1\n" + faces + "3 0 8 4\n");
  expect_error({"quality", "--mesh", col, "--contacts", "0,12", "--model", "hard", "--mu", "0.5", "--center", "0,0,0"},
               2, "12");
}

TEST_F(QualityCli, OpenMeshNeedsCenter) {
  const OffMesh cube = read_off(kCube);
  std::string text = "OFF\n8 11 0\n";
  for (const auto& v : cube.vertices) text += to_string(v[0]) + " " + to_string(v[1]) + " " + to_string(v[2]) + "\n";
  for (int f = 0; f < 11; ++f)
    text += "3 " + std::to_string(cube.faces[f][0]) + " " + std::to_string(cube.faces[f][1]) + " " +
            std::to_string(cube.faces[f][2]) + "\n";
  const std::string open = write("open.off", text);
  expect_error({"quality", "--mesh", open, "--contacts", "0,3,4,7", "--model", "hard", "--mu", "0.5"}, 3, "center");
  const Json j = run_json({"quality", "--mesh", open, "--contacts", "0,3,4,7,8", "--model", "hard", "--mu", "0.5",
                           "--center", "0,0,1/10"});
  EXPECT_EQ(j["center"], Json::array({"0", "0", "1/10"}));
}

TEST_F(QualityCli, MissingOrBadMeshFile) {
  expect_error({"quality", "--mesh", path("nope.off"), "--contacts", "0,1", "--model", "hard", "--mu", "0.5"}, 2, "nope.off");
  const std::string junk = write("junk.off", "this is not a mesh\n");
  const CliRun r = run({"quality", "--mesh", junk, "--contacts", "0,1", "--model", "hard", "--mu", "0.5"});
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err.rfind("certgrasp: error:", 0), 0u) << r.err;
}

TEST_F(QualityCli, NeitherOrBothInputs) {
  expect_error({"quality"}, 2, "--wrenches");
  expect_error({"quality", "--model", "hard", "--mu", "0.5"}, 2);
  const std::string f = wrench_file("cp.txt", cross_polytope());
  expect_error({"quality", "--wrenches", f, "--mesh", kCube, "--contacts", "0,1", "--mu", "0.5"}, 2);
}

TEST_F(QualityCli, DumpToUnwritablePathFails) {
  const std::string f = wrench_file("cp.txt", cross_polytope());
  expect_error({"quality", "--wrenches", f, "--dump-wrenches", path("no/such/dir/w.txt")}, 2);
}

TEST_F(QualityCli, UnknownOptionIsUsageError) {
  const CliRun r = run({"quality", "--wrenches", wrench_file("cp.txt", cross_polytope()), "--frobnicate"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_FALSE(r.err.empty());
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// Command-line parse errors are one line with the same "certgrasp: error:" prefix as every
// other bad input (regression: CLI11's own two-line message used to be printed).
TEST_F(QualityCli, UnknownOptionMessageIsOneLine) {
  expect_error({"quality", "--wrenches", wrench_file("cp.txt", cross_polytope()), "--frobnicate"}, 1, "--frobnicate");
  expect_error({"quality", "--mu"}, 1);  // option without its value
}

}  // namespace
}  // namespace certgrasp
