// Tests of `certgrasp icr` (src/cli/icr_command.cpp): the RESULT.json keys, and an INDEPENDENT
// exact re-check of every membership decision from the JSON alone plus the library's per-point
// wrench generator: the zone hyperplanes and threshold_squared are parsed as exact rationals, the
// hyperplanes are checked to support the starting grasp's wrenches with a wrench of the contact
// on each, and for every region point and every mesh neighbour of a region (adjacency computed
// here from the mesh's edges) the rule is decided by code written in this test. Also the --ply
// output (one colour per face) and the error exits with their messages.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/icr/region_growing.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "icr/icr_test_support.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace icr_test;

const std::string kBoxStart = "2140,2212,2408,2646";

/// A rational from RESULT.json ("p/q" or "p"), parsed with GMP directly.
Exact q(const Json& v) {
  EXPECT_TRUE(v.is_string()) << v.dump();
  Exact r;
  EXPECT_EQ(r.set_str(v.get<std::string>(), 10), 0) << v.dump();
  r.canonicalize();
  return r;
}

class IcrCli : public test_support::TempDirTest {
protected:
  /// Runs `certgrasp icr ARGS`; returns the exit code, stderr in err_.
  int icr(const std::string& args) {
    const test_support::CliRun r = test_support::run_cli("icr " + args);
    err_ = r.err;
    return r.code;
  }
  Json read_json(const std::string& name) const {
    std::ifstream in(path(name));
    EXPECT_TRUE(in.good()) << name;
    return Json::parse(in);
  }

  std::string err_;
};

/// Face adjacency computed here: faces sharing an (undirected) edge.
std::vector<std::set<int>> face_neighbours(const Mesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int e = 0; e < 3; ++e) {
      int a = mesh.faces[f][e], b = mesh.faces[f][(e + 1) % 3];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      edges[{a, b}].push_back(static_cast<int>(f));
    }
  std::vector<std::set<int>> out(mesh.faces.size());
  for (const auto& [e, fs] : edges)
    for (int f : fs)
      for (int g : fs)
        if (f != g) out[f].insert(g);
  return out;
}

/// The contact model a RESULT.json was computed with, rebuilt from its settings echo (mu given).
ContactModel model_from(const Json& settings, const Exact& mu) {
  const std::string m = settings.at("model");
  if (m == "hard") return ContactModel::hard(mu, std::stoi(settings.at("edges").get<std::string>()));
  if (m == "sfl")
    return ContactModel::sfl(mu, q(settings.at("mu_torsion")), std::stoi(settings.at("edges").get<std::string>()));
  return ContactModel::sfe(mu, q(settings.at("mu_torsion")), std::stoi(settings.at("J").get<std::string>()),
                           std::stoi(settings.at("K").get<std::string>()));
}

/// The object as the JSON says it was used: its centre and rho.
GraspObject object_from(const std::string& mesh_path, const Json& j) {
  ObjectOptions o;
  o.center = Vec3<Exact>{q(j.at("center")[0]), q(j.at("center")[1]), q(j.at("center")[2])};
  o.rho = q(j.at("rho"));
  return GraspObject::from_mesh(read_mesh(mesh_path), o);
}

struct Recheck {
  int region_points = 0, neighbours = 0;
};

/// The independent re-check of `regions` from RESULT.json: zones parsed exactly, hyperplanes
/// validated against the starting grasp's wrenches, every region point passes and every
/// neighbour of a region fails the rule decided here. `model` is the certified model (mu_min
/// under kappa / theta); c = dp / rho as the JSON states it.
Recheck recheck(const Json& j, const std::string& mesh_path, const ContactModel& model, bool keep_start) {
  Recheck rc;
  const GraspObject object = object_from(mesh_path, j);
  const Mesh mesh = read_mesh(mesh_path);
  const auto nb = face_neighbours(mesh);
  const std::vector<int> contacts = j.at("contacts").get<std::vector<int>>();
  const auto regions = j.at("regions").get<std::vector<std::vector<int>>>();
  const Exact qr2 = q(j.at("q_r_squared"));
  const Exact c = j.contains("zone_position_uncertainty_over_rho") ? q(j.at("zone_position_uncertainty_over_rho")) : Exact(0);
  const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(contacts), model, object.torque_frame<Exact>());
  const auto& zones = j.at("zones");
  EXPECT_EQ(zones.size(), contacts.size());
  for (std::size_t i = 0; i < contacts.size() && i < zones.size(); ++i) {
    SCOPED_TRACE("contact " + std::to_string(i));
    const Json& zj = zones[i];
    EXPECT_EQ(q(zj.at("threshold_squared")), qr2);
    const std::string rule = zj.at("rule");
    EXPECT_EQ(rule, j.at("settings").at("rule").get<std::string>());
    ZoneData z;
    const bool lp = rule == "lp";
    std::vector<Exact> lp_thresholds;  // lp: the LP's right-hand sides, upper bounds of Q_r |a|
    for (const auto& f : zj.at("facets")) {
      std::array<Exact, 6> a;
      EXPECT_EQ(f.at("normal").size(), 6u);
      for (int k = 0; k < 6; ++k) a[k] = q(f.at("normal")[k]);
      z.normals.push_back(a);
      z.offsets.push_back(q(f.at("offset")));
      EXPECT_EQ(f.contains("lp_threshold"), lp);
      if (lp) {
        const Exact t = q(f.at("lp_threshold"));
        EXPECT_GE(sgn(t), 0);
        EXPECT_GE(t * t, qr2 * dot_exact(a, a)) << "lp_threshold below Q_r |a|";
        lp_thresholds.push_back(t);
      }
    }
    z.primitive_zones = zj.at("primitive_zones").get<std::vector<std::vector<int>>>();
    const auto zone_primitive = zj.at("zone_primitive").get<std::vector<int>>();
    EXPECT_EQ(zone_primitive.size(), z.primitive_zones.size());
    EXPECT_FALSE(z.normals.empty());
    // Each hyperplane supports the starting grasp's wrenches, strictly separates the origin, and
    // holds a wrench of this contact (the definition of F(i)).
    for (std::size_t k = 0; k < z.normals.size(); ++k) {
      EXPECT_GT(sgn(z.offsets[k]), 0) << "facet " << k;
      bool own = false;
      int on = 0;
      for (std::size_t p = 0; p < w.size(); ++p) {
        const Exact v = dot_exact(z.normals[k], w.wrenches[p]);
        EXPECT_LE(v, z.offsets[k]) << "facet " << k << " cuts the starting hull";
        if (v == z.offsets[k]) {
          ++on;
          own |= w.contact_of[p] == static_cast<int>(i);
        }
      }
      EXPECT_GE(on, 6) << "facet " << k;
      EXPECT_TRUE(own) << "facet " << k << " has no wrench of this contact";
    }
    // Each primitive zone: facets through the named primitive wrench of this contact.
    std::set<int> used;
    for (std::size_t zi = 0; zi < z.primitive_zones.size() && zi < zone_primitive.size(); ++zi) {
      const int jp = zone_primitive[zi];
      EXPECT_GE(jp, 0);
      EXPECT_LT(jp, model.primitives_per_contact());
      const Wrench<Exact>& x = w.wrenches[i * model.primitives_per_contact() + jp];
      for (int lf : z.primitive_zones[zi]) {
        EXPECT_GE(lf, 0);
        EXPECT_LT(lf, static_cast<int>(z.normals.size()));
        used.insert(lf);
        if (lf >= 0 && lf < static_cast<int>(z.normals.size())) {
          EXPECT_EQ(dot_exact(z.normals[lf], x), z.offsets[lf]) << "zone " << zi << " facet " << lf;
        }
      }
    }
    EXPECT_EQ(used.size(), z.normals.size()) << "every facet of F(i) belongs to some primitive zone";
    // Memberships.
    const bool paper = rule == "paper";
    if (lp) {
      EXPECT_EQ(sgn(c), 0) << "the lp re-check here has no position uncertainty";
    }
    auto passes = [&](int p) {
      const auto pw = point_wrenches<Exact>(object, model, p);
      return lp ? independent_lp_rule(z, lp_thresholds, qr2, pw) : independent_rule(z, paper, qr2, c, pw);
    };
    const std::vector<int>& region = regions[i];
    const std::set<int> in(region.begin(), region.end());
    if (region.empty()) continue;
    EXPECT_EQ(region.front(), contacts[i]);
    for (int p : region) {
      if (keep_start && p == contacts[i]) continue;
      EXPECT_TRUE(passes(p)) << "region point " << p << " fails the re-check";
      ++rc.region_points;
    }
    std::set<int> outside;
    for (int p : region)
      for (int s : nb[p])
        if (!in.count(s)) outside.insert(s);
    for (int s : outside) {
      if (is_zero(object.contact<Exact>(static_cast<int>(s)).normal)) continue;
      EXPECT_FALSE(passes(s)) << "neighbour " << s << " passes the re-check but is not in the region";
      ++rc.neighbours;
    }
  }
  return rc;
}

struct Ply {
  std::size_t vertices = 0, faces = 0;
  bool colour_props = false;
  std::vector<std::array<int, 3>> colours;
  std::vector<std::array<int, 3>> faces_v;
};

Ply read_ply(const std::string& p) {
  Ply out;
  std::ifstream in(p);
  std::string line;
  bool in_face = false;
  std::vector<std::string> face_props;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string w1, w2, w3;
    ls >> w1 >> w2 >> w3;
    if (w1 == "element") {
      in_face = w2 == "face";
      (in_face ? out.faces : out.vertices) = std::stoul(w3);
    } else if (w1 == "property" && in_face && w2 == "uchar") {
      face_props.push_back(w3);
    }
  }
  out.colour_props = face_props == std::vector<std::string>{"red", "green", "blue"};
  for (std::size_t v = 0; v < out.vertices && std::getline(in, line); ++v) {
  }
  for (std::size_t f = 0; f < out.faces && std::getline(in, line); ++f) {
    std::istringstream ls(line);
    int n = 0;
    std::array<int, 3> vi{}, col{-1, -1, -1};
    ls >> n >> vi[0] >> vi[1] >> vi[2] >> col[0] >> col[1] >> col[2];
    if (n != 3 || ls.fail()) col = {-1, -1, -1};
    std::string rest;
    if (ls >> rest) col = {-2, -2, -2};  // more than one colour per face
    out.colours.push_back(col);
    out.faces_v.push_back(vi);
  }
  return out;
}

// ---- RESULT.json: keys, values, independent re-check, PLY ------------------------------------

// The filtered default and --arith exact write the same answer: qualities, regions and zones.
TEST_F(IcrCli, FilteredAndExactWriteTheSameResult) {
  const std::string box = data_file("box.off"), cyl = data_file("cylinder.off");
  const std::vector<std::string> cases = {
      "--mesh '" + box + "' --contacts " + kBoxStart + " --model hard --mu 1/2 --edges 4 --alpha 1/2",
      "--mesh '" + box + "' --contacts " + kBoxStart +
          " --model sfl --mu 0.3 --mu-torsion 0.5 --edges 4 --qr 0.01 --kappa 5/4 --position-uncertainty 0.002",
      "--mesh '" + cyl + "' --contacts auto --fingers 3 --mu 1/2 --edges 5 --alpha 3/5 --normal-uncertainty 2"};
  for (const std::string& c : cases) {
    SCOPED_TRACE(c);
    ASSERT_EQ(icr(c + " --out '" + path("f.json") + "' --quiet"), 0) << err_;
    ASSERT_EQ(icr(c + " --arith exact --out '" + path("e.json") + "' --quiet"), 0) << err_;
    const Json f = read_json("f.json"), e = read_json("e.json");
    for (const char* key : {"contacts", "q_s_squared", "q_r_squared", "regions", "region_sizes", "zones", "mu_min",
                            "nominal_regions", "maximal_regions", "start_facets"})
      EXPECT_EQ(f.contains(key) ? f.at(key) : Json(), e.contains(key) ? e.at(key) : Json()) << key;
    EXPECT_FALSE(e.contains("filter"));
  }
}

// --contacts auto --start-objective icr-total: the start with the largest certified regions of this
// very command among the candidates, never smaller than the best-Q start's (same seed and search);
// the objective is echoed in the synthesis record; options of the objective need --contacts auto.
TEST_F(IcrCli, StartChosenForLargeRegions) {
  const std::string base = "--mesh '" + data_file("box.off") +
                           "' --contacts auto --fingers 4 --seed 3 --restarts 4 --mu 1/2 --edges 4 --qr 0.05 --quiet";
  ASSERT_EQ(icr(base + " --out '" + path("q.json") + "'"), 0) << err_;
  ASSERT_EQ(icr(base + " --start-objective icr-total --candidates 4 --out '" + path("r.json") + "'"), 0) << err_;
  const Json by_q = read_json("q.json"), by_r = read_json("r.json");
  auto total = [](const Json& j) {
    std::size_t n = 0;
    for (const auto& r : j.at("regions")) n += r.size();
    return n;
  };
  EXPECT_GE(total(by_r), total(by_q));
  EXPECT_EQ(by_r.at("synthesis").at("objective"), "icr-total");
  EXPECT_EQ(by_q.at("synthesis").at("objective"), "quality");
  EXPECT_GE(by_r.at("synthesis").at("candidates_ranked").get<int>(), 2);
  EXPECT_EQ(icr("--mesh '" + data_file("box.off") + "' --contacts " + kBoxStart +
                " --mu 1/2 --qr 0.05 --start-objective icr-total --out '" + path("x.json") + "' --quiet"),
            1);
  EXPECT_EQ(icr(base + " --candidates 4 --out '" + path("y.json") + "'"), 1) << "--candidates without an ICR objective";
}

TEST_F(IcrCli, ResultJsonKeysRecheckAndPlyBoxHard) {
  const std::string mesh = data_file("box.off");
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + kBoxStart + " --model hard --mu 1/2 --edges 4 --alpha 1/2 --out '" +
                path("r.json") + "' --ply '" + path("r.ply") + "' --quiet"),
            0)
      << err_;
  EXPECT_EQ(err_, "") << "--quiet prints nothing";
  const Json j = read_json("r.json");
  for (const char* key : {"settings", "contacts", "q_s", "q_s_squared", "q_r", "q_r_squared", "regions", "region_sizes",
                          "center", "rho", "timings", "zones"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"mu_min", "mu_max", "nominal_regions", "maximal_regions", "empty_reasons"})
    EXPECT_FALSE(j.contains(key)) << key << " without uncertainty";
  // Settings echo.
  const Json& s = j.at("settings");
  EXPECT_EQ(s.at("model"), "hard");
  EXPECT_EQ(q(s.at("mu")), rat(1, 2));
  EXPECT_EQ(s.at("edges"), "4");
  EXPECT_EQ(s.at("rule"), "primitive");
  EXPECT_EQ(q(s.at("alpha")), rat(1, 2));
  EXPECT_EQ(q(s.at("kappa")), Exact(1));
  EXPECT_EQ(q(s.at("normal_uncertainty_degrees")), Exact(0));
  EXPECT_EQ(q(s.at("position_uncertainty")), Exact(0));
  EXPECT_EQ(s.at("arith"), "filtered");  // the default
  ASSERT_TRUE(j.contains("exact_fallbacks"));
  EXPECT_EQ(j.at("filter").at("hulls"), 1);
  EXPECT_EQ(s.at("points"), "faces");
  EXPECT_EQ(j.at("contacts").get<std::vector<int>>(), (std::vector<int>{2140, 2212, 2408, 2646}));
  // Qualities: exact squares, Q_r^2 = alpha^2 Q_s^2, doubles near their roots.
  const GraspObject object = object_from(mesh, j);
  const Exact qs2 = q(j.at("q_s_squared")), qr2 = q(j.at("q_r_squared"));
  EXPECT_EQ(qs2, exact_closure(object, ContactModel::hard(rat(1, 2), 4), {2140, 2212, 2408, 2646}).quality_squared);
  EXPECT_EQ(qr2, qs2 / 4);
  EXPECT_NEAR(j.at("q_s").get<double>(), std::sqrt(to_double(qs2)), 1e-15);
  EXPECT_NEAR(j.at("q_r").get<double>(), std::sqrt(to_double(qr2)), 1e-15);
  // Centre: the exact solid centroid of the box centred at the origin; rho default 1.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(q(j.at("center")[k]), Exact(0));
  EXPECT_EQ(q(j.at("rho")), Exact(1));
  EXPECT_TRUE(j.at("timings").contains("total_seconds"));
  EXPECT_GE(j.at("timings").at("total_seconds").get<double>(), 0.0);
  // Regions and sizes.
  const auto regions = j.at("regions").get<std::vector<std::vector<int>>>();
  const auto sizes = j.at("region_sizes").get<std::vector<std::size_t>>();
  ASSERT_EQ(regions.size(), 4u);
  ASSERT_EQ(sizes.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(sizes[i], regions[i].size());
    EXPECT_GT(regions[i].size(), 1u) << "a non-trivial region is expected at alpha = 1/2";
  }
  // The independent re-check.
  const Recheck rc = recheck(j, mesh, ContactModel::hard(rat(1, 2), 4), true);
  EXPECT_GT(rc.region_points, 0);
  EXPECT_GT(rc.neighbours, 0);
  // The PLY: the mesh, one colour per face; starts marked, fingers coloured, the rest grey.
  ASSERT_TRUE(fs::exists(path("r.ply")));
  const Ply ply = read_ply(path("r.ply"));
  EXPECT_EQ(ply.vertices, object.mesh().num_vertices());
  EXPECT_EQ(ply.faces, object.mesh().num_faces());
  EXPECT_TRUE(ply.colour_props);
  ASSERT_EQ(ply.colours.size(), ply.faces);
  std::map<int, int> finger_of;
  for (int i = 0; i < 4; ++i)
    for (int f : regions[i]) finger_of[f] = i;
  const std::vector<int> starts{2140, 2212, 2408, 2646};
  std::vector<std::set<std::array<int, 3>>> finger_colours(4);
  std::set<std::array<int, 3>> start_colours, other_colours;
  for (std::size_t f = 0; f < ply.faces; ++f) {
    const auto& col = ply.colours[f];
    ASSERT_GE(col[0], 0) << "face " << f << " has no single colour";
    ASSERT_LE(col[0], 255);
    const bool is_start = std::find(starts.begin(), starts.end(), static_cast<int>(f)) != starts.end();
    if (is_start) start_colours.insert(col);
    else if (finger_of.count(static_cast<int>(f))) finger_colours[finger_of[static_cast<int>(f)]].insert(col);
    else other_colours.insert(col);
  }
  EXPECT_EQ(start_colours.size(), 1u) << "the starting contacts share one marker colour";
  EXPECT_EQ(other_colours.size(), 1u) << "faces outside the regions share one colour";
  std::set<std::array<int, 3>> all_fingers;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(finger_colours[i].size(), 1u) << "finger " << i << " has one colour";
    all_fingers.insert(finger_colours[i].begin(), finger_colours[i].end());
  }
  EXPECT_EQ(all_fingers.size(), 4u) << "one colour per finger";
  for (const auto& c : all_fingers) {
    EXPECT_FALSE(other_colours.count(c));
    EXPECT_FALSE(start_colours.count(c));
  }
  // The PLY's faces are the mesh's faces.
  for (std::size_t f = 0; f < ply.faces; ++f)
    EXPECT_EQ(std::set<int>(ply.faces_v[f].begin(), ply.faces_v[f].end()),
              std::set<int>(object.mesh().faces[f].begin(), object.mesh().faces[f].end()));
}

TEST_F(IcrCli, UncertaintyKeysAndRobustRecheck) {
  const std::string mesh = data_file("box.off");
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + kBoxStart +
                " --model hard --mu 1/2 --edges 4 --alpha 1/4 --kappa 11/10 --normal-uncertainty 2"
                " --position-uncertainty 1/100 --out '" + path("u.json") + "' --quiet"),
            0)
      << err_;
  const Json j = read_json("u.json");
  for (const char* key : {"mu_min", "mu_min_double", "mu_max", "mu_max_double", "nominal_regions", "maximal_regions",
                          "regions", "zones", "zone_position_uncertainty_over_rho", "region_sets"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("regions_kind"), "minimal");
  EXPECT_EQ(q(j.at("settings").at("kappa")), rat(11, 10));
  EXPECT_EQ(q(j.at("settings").at("normal_uncertainty_degrees")), Exact(2));
  EXPECT_EQ(q(j.at("settings").at("position_uncertainty")), rat(1, 100));
  EXPECT_EQ(q(j.at("zone_position_uncertainty_over_rho")), rat(1, 100));
  const Exact mu_min = q(j.at("mu_min")), mu_max = q(j.at("mu_max"));
  EXPECT_EQ(j.at("mu_min_double").get<double>(), to_double(mu_min));
  EXPECT_EQ(j.at("mu_max_double").get<double>(), to_double(mu_max));
  // tan(atan(mu / kappa) -+ theta), long double, with a margin far above its rounding.
  const long double pi = 3.141592653589793238462643383279502884L;
  const long double lo = std::tan(std::atan(5.0L / 11.0L) - 2.0L * pi / 180.0L);
  const long double hi = std::tan(std::atan(0.5L) + 2.0L * pi / 180.0L);
  EXPECT_LE(static_cast<long double>(to_double(mu_min)), lo * (1 + 1e-17L));
  EXPECT_GT(static_cast<long double>(to_double(mu_min)), lo * (1 - 1e-14L));
  EXPECT_GE(static_cast<long double>(to_double(mu_max)), hi * (1 - 1e-17L));
  EXPECT_LT(static_cast<long double>(to_double(mu_max)), hi * (1 + 1e-14L));
  const auto sets = j.at("region_sets");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].at("kind"), "nominal");
  EXPECT_EQ(sets[0].at("certified"), false);
  EXPECT_EQ(sets[1].at("kind"), "minimal");
  EXPECT_EQ(sets[1].at("certified"), true);
  EXPECT_EQ(q(sets[1].at("mu")), mu_min);
  EXPECT_EQ(sets[2].at("kind"), "maximal");
  EXPECT_EQ(sets[2].at("certified"), false);
  EXPECT_EQ(q(sets[2].at("mu")), mu_max);
  EXPECT_EQ(j.at("nominal_regions").size(), 4u);
  EXPECT_EQ(j.at("maximal_regions").size(), 4u);
  // The certified (minimal) regions are re-checked with mu_min and the robust test; the start is
  // tested too under dp > 0.
  // The minimal primitives are scaled for the tilted normals (docs/design.md section 7): the scale is
  // the library's certified bound for mu_min and theta = 2 degrees.
  const Exact scale = q(sets[1].at("force_scale"));
  EXPECT_EQ(scale, normal_cone_force_scale(mu_min, Exact(2)));
  EXPECT_LT(scale, 1);
  EXPECT_EQ(sets[1].at("torsion_dropped"), false);
  const Recheck rc = recheck(j, mesh, model_from(j.at("settings"), mu_min).with_force_scale(scale), false);
  EXPECT_GT(rc.region_points, 3);
  EXPECT_GT(rc.neighbours, 0);
}

TEST_F(IcrCli, SflRecheckWithAutoRhoOnCylinder) {
  const std::string mesh = data_file("cylinder.off");
  const GraspObject obj = load_object(mesh);
  const std::vector<int> start = find_start_grasp(obj, ContactModel::hard(rat(1, 2), 4));
  ASSERT_EQ(start.size(), 4u);
  std::ostringstream cs;
  for (std::size_t i = 0; i < start.size(); ++i) cs << (i ? "," : "") << start[i];
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + cs.str() +
                " --model sfl --mu 1/2 --mu-torsion 1/5 --edges 4 --rho auto --alpha 1/2 --out '" + path("s.json") +
                "' --quiet"),
            0)
      << err_;
  const Json j = read_json("s.json");
  EXPECT_NE(q(j.at("rho")), Exact(1)) << "rho auto is the largest centre-vertex distance, not 1";
  EXPECT_EQ(q(j.at("settings").at("mu_torsion")), rat(1, 5));
  const Recheck rc = recheck(j, mesh, model_from(j.at("settings"), rat(1, 2)), true);
  EXPECT_GT(rc.region_points, 0);
  EXPECT_GT(rc.neighbours, 0);
}

TEST_F(IcrCli, PaperRuleRecheckSixContacts) {
  // Six hard contacts with little friction: paper regions larger than the bare start exist.
  const std::string mesh = data_file("box.off");
  const ContactModel m = ContactModel::hard(rat(1, 5), 3);
  const std::vector<int> start = find_nontrivial_paper_grasp(load_object(mesh), m, 6, rat(1, 2), 3);
  ASSERT_EQ(start.size(), 6u);
  std::ostringstream cs;
  for (std::size_t i = 0; i < start.size(); ++i) cs << (i ? "," : "") << start[i];
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + cs.str() + " --model hard --mu 1/5 --edges 3 --rule paper --alpha 1/2 --out '" +
                path("p.json") + "' --quiet"),
            0)
      << err_;
  const Json j = read_json("p.json");
  EXPECT_EQ(j.at("settings").at("rule"), "paper");
  const Recheck rc = recheck(j, mesh, m, true);
  EXPECT_GT(rc.region_points, 0) << "a paper region with more than the start";
  EXPECT_GT(rc.neighbours, 0);
}

TEST_F(IcrCli, LpRuleRecheckBoxSfl) {
  // --rule lp: each facet carries its LP right-hand side; memberships re-checked with cddlib's LP.
  const std::string mesh = data_file("box.off");
  const ContactModel m = ContactModel::sfl(rat(1, 2), rat(1, 5), 4);
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + kBoxStart +
                " --model sfl --mu 1/2 --mu-torsion 1/5 --edges 4 --rule lp --alpha 1/3 --out '" + path("lp.json") +
                "' --quiet"),
            0)
      << err_;
  const Json j = read_json("lp.json");
  EXPECT_EQ(j.at("settings").at("rule"), "lp");
  EXPECT_GT(j.at("zone_lps").get<int>(), 0) << "some zones needed the LP";
  const Recheck rc = recheck(j, mesh, m, true);
  EXPECT_GT(rc.region_points, 0);
  EXPECT_GT(rc.neighbours, 0);
}

TEST_F(IcrCli, TaskEllipsoidRecheckBoxHard) {
  // --task-wrenches with an ellipsoid: each facet's task_shift = a.c and task_root_argument =
  // a^T M a, recomputed here from the file's c and M; every region point has a wrench in each of
  // its primitive zones (a.x - shift > 0 and (a.x - shift)^2 > a^T M a, decided here), every
  // neighbour outside fails that. Both --alpha and --task-wrenches: refused.
  const std::string mesh = data_file("box.off");
  const ContactModel m = ContactModel::hard(rat(1, 2), 4);
  const Exact r2 = rat(1, 40000);  // M = r^2 I, r = 1/200, centre (1/1000, 0, ..)
  std::string text = "ellipsoid\n1/1000 0 0 0 0 0\n";
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) text += (j ? " " : "") + std::string(i == j ? "1/40000" : "0");
    text += "\n";
  }
  const std::string task = write("task.txt", text);
  ASSERT_EQ(icr("--mesh '" + mesh + "' --contacts " + kBoxStart + " --model hard --mu 1/2 --edges 4 --task-wrenches '" +
                task + "' --out '" + path("t.json") + "' --quiet"),
            0)
      << err_;
  const Json j = read_json("t.json");
  EXPECT_EQ(j.at("settings").at("task_wrenches").at("kind"), "ellipsoid");
  EXPECT_EQ(j.at("certified"), true);
  const GraspObject object = object_from(mesh, j);
  const auto nb = face_neighbours(read_mesh(mesh));
  const auto regions = j.at("regions").get<std::vector<std::vector<int>>>();
  const std::vector<int> contacts = j.at("contacts").get<std::vector<int>>();
  int checked = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Json& zj = j.at("zones")[i];
    std::vector<std::array<Exact, 6>> normals;
    std::vector<Exact> shift, root;
    for (const auto& f : zj.at("facets")) {
      std::array<Exact, 6> a;
      for (int k = 0; k < 6; ++k) a[k] = q(f.at("normal")[k]);
      EXPECT_EQ(q(f.at("task_shift")), a[0] / 1000);
      EXPECT_EQ(q(f.at("task_root_argument")), r2 * dot_exact(a, a));
      normals.push_back(a);
      shift.push_back(a[0] / 1000);
      root.push_back(r2 * dot_exact(a, a));
    }
    const auto zones = zj.at("primitive_zones").get<std::vector<std::vector<int>>>();
    auto passes = [&](int p) {
      const auto pw = point_wrenches<Exact>(object, m, p);
      for (const auto& zone : zones) {
        bool served = false;
        for (const auto& x : pw) {
          bool all = true;
          for (int k : zone) {
            const Exact d = dot_exact(normals[k], x) - shift[k];
            all = all && sgn(d) > 0 && d * d > root[k];
          }
          served = served || all;
        }
        if (!served) return false;
      }
      return true;
    };
    const std::set<int> in(regions[i].begin(), regions[i].end());
    for (int p : regions[i]) {
      if (p == contacts[i]) continue;
      EXPECT_TRUE(passes(p)) << "region point " << p;
      ++checked;
      for (int s : nb[p])
        if (!in.count(s) && !is_zero(object.contact<Exact>(s).normal)) {
          EXPECT_FALSE(passes(s)) << "neighbour " << s;
        }
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_NE(icr("--mesh '" + mesh + "' --contacts " + kBoxStart + " --mu 1/2 --alpha 1/2 --task-wrenches '" + task +
                "' --out '" + path("u.json") + "' --quiet"),
            0);
  EXPECT_NE(err_.find("--task-wrenches"), std::string::npos) << err_;
}

// The review's case: outer regions were written as certified. Every certified field of
// RESULT.json and the notes must now say they are not.
TEST_F(IcrCli, OuterLinearisationRegionsAreNotCertified) {
  ASSERT_EQ(icr("--mesh '" + data_file("box.off") + "' --contacts " + kBoxStart +
                " --model hard --mu 1/2 --edges 4 --alpha 4/5 --linearisation outer --out '" + path("o.json") +
                "' --quiet"),
            0)
      << err_;
  const Json j = read_json("o.json");
  EXPECT_EQ(j.at("certified"), false);
  EXPECT_FALSE(j.at("not_certified_reason").get<std::string>().empty());
  for (const auto& set : j.at("region_sets")) EXPECT_EQ(set.at("certified"), false);
  bool says = false;
  for (const auto& n : j.at("notes")) says |= n.get<std::string>().find("NOT certified") != std::string::npos;
  EXPECT_TRUE(says);
  ASSERT_EQ(icr("--mesh '" + data_file("box.off") + "' --contacts " + kBoxStart +
                " --model hard --mu 1/2 --edges 4 --alpha 4/5 --out '" + path("i.json") + "' --quiet"),
            0)
      << err_;
  EXPECT_EQ(read_json("i.json").at("certified"), true);
}

TEST_F(IcrCli, FloatModeMarksRegionsUncertified) {
  const std::string mesh = data_file("box.off");
  const std::string common = "--mesh '" + mesh + "' --contacts " + kBoxStart + " --model hard --mu 1/2 --edges 4 --alpha 1/2 ";
  ASSERT_EQ(icr(common + "--arith float --out '" + path("f.json") + "' --quiet"), 0) << err_;
  ASSERT_EQ(icr(common + "--out '" + path("e.json") + "' --quiet"), 0) << err_;
  const Json f = read_json("f.json"), e = read_json("e.json");
  EXPECT_EQ(f.at("settings").at("arith"), "float");
  ASSERT_TRUE(f.contains("notes"));
  bool says = false;
  for (const auto& n : f.at("notes")) says |= n.get<std::string>().find("not certified") != std::string::npos;
  EXPECT_TRUE(says) << f.at("notes").dump();
  EXPECT_NEAR(f.at("q_s").get<double>(), e.at("q_s").get<double>(), 1e-12);
  // The box is well conditioned: the float regions equal the exact ones (as sets).
  const auto rf = f.at("regions").get<std::vector<std::vector<int>>>();
  const auto re = e.at("regions").get<std::vector<std::vector<int>>>();
  ASSERT_EQ(rf.size(), re.size());
  for (std::size_t i = 0; i < rf.size(); ++i)
    EXPECT_EQ(std::set<int>(rf[i].begin(), rf[i].end()), std::set<int>(re[i].begin(), re[i].end())) << i;
}

TEST_F(IcrCli, EmptyMinimalRegionsSayWhy) {
  ASSERT_EQ(icr("--mesh '" + data_file("box.off") + "' --contacts " + kBoxStart +
                " --model hard --mu 1/2 --edges 4 --alpha 1/2 --kappa 1000 --out '" + path("k.json") + "'"),
            0)
      << err_;
  const Json j = read_json("k.json");
  EXPECT_EQ(j.at("regions_kind"), "minimal");
  EXPECT_EQ(j.value("empty", false), true);
  ASSERT_TRUE(j.contains("empty_reasons"));
  for (const auto& r : j.at("empty_reasons")) EXPECT_FALSE(r.get<std::string>().empty());
  for (const auto& r : j.at("regions")) EXPECT_TRUE(r.empty());
  for (auto sz : j.at("region_sizes").get<std::vector<int>>()) EXPECT_EQ(sz, 0);
  EXPECT_EQ(q(j.at("mu_min")), rat(1, 2000));
  EXPECT_NE(err_.find("EMPTY"), std::string::npos) << "the summary says the regions are empty: " << err_;
}

// ---- errors -------------------------------------------------------------------------------------

TEST_F(IcrCli, ErrorsExitNonZeroWithAClearMessage) {
  const std::string mesh = data_file("box.off");
  const std::string base = "--mesh '" + mesh + "' --contacts " + kBoxStart + " --model hard --mu 1/2 --edges 4 ";
  struct Case {
    std::string args, needle1, needle2;
  };
  const std::vector<Case> cases{
      {"--alpha 0", "alpha", "(0, 1]"},
      {"--alpha 1.5", "alpha", "(0, 1]"},
      {"--alpha -1/2", "alpha", "(0, 1]"},
      {"--qr 10", "Q_r", "Q_s"},
      {"--alpha 1/2 --kappa 0.5", "kappa", ">= 1"},
      {"--alpha 1/2 --normal-uncertainty -1", "normal-uncertainty", ">= 0"},
      {"--alpha 1/2 --position-uncertainty -1", "position-uncertainty", ">= 0"},
      {"", "alpha", "qr"},
      {"--alpha 1/2 --qr 1/100", "alpha", "qr"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string out = path("never.json");
    const int rc = icr(base + c.args + " --out '" + out + "'");
    EXPECT_NE(rc, 0);
    EXPECT_EQ(rc, 2) << "input errors exit with code 2";
    EXPECT_NE(err_.find(c.needle1), std::string::npos) << err_;
    EXPECT_NE(err_.find(c.needle2), std::string::npos) << err_;
    EXPECT_NE(err_.find("error"), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(out)) << "no RESULT.json on error";
  }
  // Not force closure: rank-deficient (all on one small patch) and full rank but outside (on the
  // top and +x faces: every force has f . (1, 0, 1) < 0). The message names the status and rank.
  const GraspObject box = load_object(mesh);
  const ContactModel m = ContactModel::hard(rat(1, 2), 4);
  std::vector<int> top;
  for (const auto& d : std::vector<std::array<double, 3>>{{0.3, 0.2, 1}, {-0.3, 0.2, 1}, {1, 0.2, 0.1}, {1, -0.3, -0.1}})
    top.push_back(extreme_point(box, d));
  for (const std::vector<int>& g : {std::vector<int>{0, 1, 2, 3}, top}) {
    const ClosureResult<Exact> cr = exact_closure(box, m, g);
    ASSERT_FALSE(cr.force_closure());
    std::ostringstream cs;
    for (std::size_t i = 0; i < g.size(); ++i) cs << (i ? "," : "") << g[i];
    SCOPED_TRACE("contacts " + cs.str() + " (" + to_string(cr.status) + ")");
    const int rc = icr("--mesh '" + mesh + "' --contacts " + cs.str() + " --model hard --mu 1/2 --edges 4 --alpha 1/2 --out '" +
                       path("nfc.json") + "'");
    EXPECT_EQ(rc, 3) << "geometry errors exit with code 3";
    EXPECT_NE(err_.find("not force closure"), std::string::npos) << err_;
    EXPECT_NE(err_.find(to_string(cr.status)), std::string::npos) << err_;
    EXPECT_NE(err_.find("rank " + std::to_string(cr.rank)), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(path("nfc.json")));
  }
  EXPECT_EQ(exact_closure(box, m, top).status, ClosureStatus::outside) << "the top-face grasp covers 'outside'";
}

}  // namespace
}  // namespace certgrasp
