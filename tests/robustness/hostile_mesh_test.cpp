// Hostile and broken meshes (item 3), through the library (read_mesh, GraspObject,
// solid_properties) and the CLI (`certgrasp quality --mesh ... --contacts ... --mu 1/2`, run as a
// separate process). Each case either gets a correct answer, checked exactly (centroid, normals,
// Q^2 against the clean cube), or a clear error: an exception of the documented type in the
// library and a one-line "certgrasp: error: ..." with a non-zero exit code from the CLI.
// Nothing may crash (a signal is exit code 128 + n here) or return a silently wrong centroid or
// normal. The table of cases and outcomes is docs/robustness.md.
//
// The base object is the cube [-1, 1]^3 of data/cube.off (12 faces; face f has its centroid on
// side: 0,1 z=-1; 2,3 z=+1; 4,5 y=-1; 6,7 y=+1; 8,9 x=-1; 10,11 x=+1) and the grasp
// kGrasp = one triangle on each side, force closure with hard fingers, mu = 1/2, 8 edges.
// Real broken meshes come from Debian's libcgal-demo data (scripts/fetch_test_data.sh).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/mesh/mass_properties.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using V = Vec3<Exact>;

const std::vector<int> kGrasp = {8, 10, 0, 2, 4, 6};
const char* const kGraspText = "8,10,0,2,4,6";

Exact rat(long p, long q = 1) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

/// The cube of data/cube.off scaled by s and shifted by t (coordinates s * (+-1) + t).
Mesh cube(double s = 1, Vec3<double> t = {0, 0, 0}) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({s * ((i & 4) ? 1.0 : -1.0) + t[0], s * ((i & 2) ? 1.0 : -1.0) + t[1],
                          s * ((i & 1) ? 1.0 : -1.0) + t[2]});
  m.faces = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}, {0, 4, 5}, {0, 5, 1},
             {2, 3, 7}, {2, 7, 6}, {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}};
  return m;
}

Mesh reversed(Mesh m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

/// Appends b's vertices and faces to a.
Mesh merged(Mesh a, const Mesh& b) {
  const int off = static_cast<int>(a.vertices.size());
  for (const auto& v : b.vertices) a.vertices.push_back(v);
  for (const auto& f : b.faces) a.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return a;
}

std::string off_text(const Mesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.faces.size()) + " 0\n";
  for (const auto& v : m.vertices) s += format_double(v[0]) + " " + format_double(v[1]) + " " + format_double(v[2]) + "\n";
  for (const auto& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

using test_support::shell_quote;

/// Real meshes from CGAL's demo data (Debian libcgal-demo), fetched once.
std::string real_mesh(const std::string& name) {
  const std::string dir = CERTGRASP_TEST_DATA_DIR;
  const std::string path = dir + "/" + name;
  if (!fs::exists(path)) {
    const std::string cmd = "sh " + shell_quote(std::string(CERTGRASP_SOURCE_DIR) + "/scripts/fetch_test_data.sh") +
                            " " + shell_quote(dir);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "fetch_test_data.sh failed";
  }
  return path;
}

struct CliRun : test_support::CliRun {
  Json json() const {
    try {
      return Json::parse(out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << out << "\nstderr: " << err;
      return Json::object();
    }
  }
};

struct Quality {
  ClosureStatus status;
  Exact q2;
};

Quality quality(const GraspObject& g, const std::vector<int>& contacts, const Exact& mu = rat(1, 2)) {
  const ContactModel m = ContactModel::hard(mu, 8);
  const WrenchSet<Exact> w = primitive_wrenches(g.contacts<Exact>(contacts), m, g.torque_frame<Exact>());
  const ClosureResult<Exact> r = evaluate_closure(convex_hull(w.wrenches));
  return {r.status, r.quality_squared};
}

bool has_note(const GraspObject& g, const std::string& part) {
  for (const auto& n : g.notes())
    if (n.find(part) != std::string::npos) return true;
  return false;
}

class HostileMesh : public test_support::TempDirTest {
protected:
  using TempDirTest::write;
  std::string write(const std::string& name, const Mesh& m) const { return write(name, off_text(m)); }

  /// certgrasp ARGS, run in dir_.
  CliRun run(const std::vector<std::string>& args) const { return {test_support::run_cli(args, dir_.string())}; }
  /// certgrasp quality --mesh FILE --contacts C --mu 1/2 --json [extra...]
  CliRun quality_cli(const std::string& mesh, const std::string& contacts, std::vector<std::string> extra = {}) const {
    std::vector<std::string> a = {"quality", "--mesh", mesh, "--contacts", contacts, "--mu", "1/2", "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    return run(a);
  }
  /// A clear error: the expected exit code, nothing on stdout, one line on stderr that starts
  /// with "certgrasp: error: " and contains `part`.
  static void expect_clear_error(const CliRun& r, int code, const std::string& part) {
    EXPECT_EQ(r.code, code) << "stdout: " << r.out << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("certgrasp: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << "expected '" << part << "' in: " << r.err;
  }
};

// The reference: the clean cube, centroid 0, kGrasp force closure.
TEST_F(HostileMesh, CleanCubeReference) {
  const GraspObject g = GraspObject::from_mesh(cube());
  EXPECT_EQ(g.center(), (V{0, 0, 0}));
  EXPECT_TRUE(g.notes().empty());
  const Quality q = quality(g, kGrasp);
  EXPECT_EQ(q.status, ClosureStatus::interior);
  const CliRun r = quality_cli(write("cube.off", cube()), kGraspText);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = r.json();
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["quality_squared"], to_string(q.q2));
}

// Inward-facing closed mesh (every face reversed, negative volume): repaired on purpose by
// reversing all faces, with a note; the centroid, the normals and Q^2 are then exactly those of
// the clean cube.
TEST_F(HostileMesh, InwardFacingClosedMeshIsReorientedWithANote) {
  const Mesh in = reversed(cube());
  EXPECT_LT(sgn(solid_properties(in).volume), 0);
  const GraspObject g = GraspObject::from_mesh(in);
  const GraspObject ref = GraspObject::from_mesh(cube());
  EXPECT_TRUE(has_note(g, "reversed")) << "no note about the repair";
  EXPECT_EQ(g.center(), (V{0, 0, 0}));
  ASSERT_EQ(g.num_points(), ref.num_points());
  for (int f = 0; f < static_cast<int>(g.num_points()); ++f)
    EXPECT_EQ(g.contact<Exact>(f).normal, ref.contact<Exact>(f).normal) << f;
  EXPECT_EQ(solid_properties(g.mesh()).volume, 8);
  // Inward normals: n . (c - p) > 0 on a convex body.
  for (int f = 0; f < static_cast<int>(g.num_points()); ++f) {
    const Contact<Exact> c = g.contact<Exact>(f);
    EXPECT_GT(sgn(dot(c.normal, g.center() - c.point)), 0) << f;
  }
  EXPECT_EQ(quality(g, kGrasp).q2, quality(ref, kGrasp).q2);

  const CliRun r = quality_cli(write("inward.off", in), kGraspText);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = r.json();
  EXPECT_EQ(j["status"], "interior");
  EXPECT_EQ(j["quality_squared"], to_string(quality(ref, kGrasp).q2));
  ASSERT_TRUE(j.contains("notes"));
  EXPECT_NE(j["notes"].dump().find("reversed"), std::string::npos) << j["notes"].dump();
  EXPECT_EQ(j["center"].dump().find("/"), std::string::npos);  // exact 0, no fraction
}

// One face flipped (misoriented): the mesh is closed but its three edges are traversed the same
// way twice. Refused without a centre (the centroid is undefined); with --center the answer uses
// the file's face order and says so in a note (the flipped face's normal then points out of the
// object: the user has taken responsibility).
TEST_F(HostileMesh, OneFlippedFaceIsRefusedWithoutACentre) {
  Mesh m = cube();
  std::swap(m.faces[0][1], m.faces[0][2]);
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.inconsistent_edges, 3u);
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  EXPECT_THROW(solid_properties(m), GeometryError);
  const std::string file = write("flipped.off", m);
  expect_clear_error(quality_cli(file, kGraspText), 3, "inconsistently oriented");

  ObjectOptions o;
  o.center = V{0, 0, 0};
  const GraspObject g = GraspObject::from_mesh(m, o);
  EXPECT_TRUE(has_note(g, "file's face order"));
  const CliRun r = quality_cli(file, kGraspText, {"--center", "0,0,0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.json()["notes"].dump().find("face order"), std::string::npos);
  // Contacts away from the flipped face: the same answer as on the clean cube.
  const std::vector<int> away = {8, 10, 1, 2, 4, 6};
  EXPECT_EQ(quality(g, away).q2, quality(GraspObject::from_mesh(cube()), away).q2);
}

// Holes (an open mesh: the last face removed, a triangular hole with 3 boundary edges): the
// solid centroid is undefined, refused without a centre; with --center 0,0,0 the grasp (which
// does not touch the hole) has exactly the clean cube's quality.
TEST_F(HostileMesh, OpenMeshNeedsACentreAndThenMatchesTheClosedOne) {
  Mesh m = cube();
  m.faces.pop_back();
  EXPECT_EQ(mesh_topology(m).boundary_edges, 3u);
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  const std::string file = write("open.off", m);
  expect_clear_error(quality_cli(file, kGraspText), 3, "boundary");
  ObjectOptions o;
  o.center = V{0, 0, 0};
  const GraspObject g = GraspObject::from_mesh(m, o);
  EXPECT_EQ(quality(g, kGrasp).q2, quality(GraspObject::from_mesh(cube()), kGrasp).q2);
  const CliRun r = quality_cli(file, kGraspText, {"--center", "0,0,0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["quality_squared"], to_string(quality(g, kGrasp).q2));
}

// A real open mesh: Debian's elephant-with-holes.off.
TEST_F(HostileMesh, ElephantWithHoles) {
  const std::string file = real_mesh("elephant-with-holes.off");
  const Mesh m = read_mesh(file);
  const MeshTopology t = mesh_topology(m);
  EXPECT_GT(t.boundary_edges, 0u);
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  expect_clear_error(quality_cli(file, "0,100,200,300"), 3, "boundary");
  const CliRun r = quality_cli(file, "0,100,200,300", {"--center", "0,0,0"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.json().contains("status"));
}

// Non-manifold edge: a fin triangle on edge (0, 2) of the cube, three faces on that edge.
// Not a closed 2-manifold: refused without a centre, works with one.
TEST_F(HostileMesh, NonManifoldEdge) {
  Mesh m = cube();
  m.vertices.push_back({-2, 0, -2});
  m.faces.push_back({0, 2, 8});
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  const std::string file = write("fin.off", m);
  expect_clear_error(quality_cli(file, kGraspText), 3, "non-manifold");
  const CliRun r = quality_cli(file, kGraspText, {"--center", "0,0,0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["quality_squared"], to_string(quality(GraspObject::from_mesh(cube()), kGrasp).q2));
}

// Duplicate vertices that faces use (vertex 8 = vertex 7, face 2 uses 8): certgrasp does not
// merge OFF/OBJ/PLY vertices (only STL corners), so topologically the mesh has a slit (boundary
// edges) and is refused without a centre: a clear error, not a wrong centroid.
TEST_F(HostileMesh, ReferencedDuplicateVertexIsAnOpenMesh) {
  Mesh m = cube();
  m.vertices.push_back(m.vertices[7]);
  m.faces[2] = {1, 5, 8};
  EXPECT_EQ(mesh_topology(m).boundary_edges, 4u);
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  expect_clear_error(quality_cli(write("dup.off", m), kGraspText), 3, "boundary");
}

// Duplicate vertices that no face uses: ignored by the topology and the solid; the answer is
// exactly the clean cube's.
TEST_F(HostileMesh, UnreferencedDuplicateVertexChangesNothing) {
  Mesh m = cube();
  m.vertices.push_back(m.vertices[0]);
  m.vertices.push_back(m.vertices[7]);
  const GraspObject g = GraspObject::from_mesh(m), ref = GraspObject::from_mesh(cube());
  EXPECT_EQ(g.center(), ref.center());
  EXPECT_EQ(quality(g, kGrasp).q2, quality(ref, kGrasp).q2);
  ObjectOptions o;
  o.rho_auto = true;
  EXPECT_EQ(GraspObject::from_mesh(m, o).rho(), GraspObject::from_mesh(cube(), o).rho());
  const CliRun r = quality_cli(write("unused.off", m), kGraspText);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["quality_squared"], to_string(quality(ref, kGrasp).q2));
}

// --rho auto is the largest distance from c to a vertex of the surface: a stray vertex no face
// uses (a common leftover in exported meshes), far away, changes nothing. Was open finding O1
// (rho = 100 instead of the smallest double >= sqrt(3)). Independent value: the smallest double
// r with r^2 >= 3, found by stepping from sqrt(3.0).
TEST_F(HostileMesh, AutoRhoIgnoresUnreferencedVertices) {
  Mesh m = cube();
  m.vertices.push_back({100, 0, 0});
  ObjectOptions o;
  o.rho_auto = true;
  double r = std::sqrt(3.0);
  while (Exact(r) * Exact(r) < 3) r = std::nextafter(r, 10.0);
  while (Exact(std::nextafter(r, 0.0)) * Exact(std::nextafter(r, 0.0)) >= 3) r = std::nextafter(r, 0.0);
  EXPECT_EQ(GraspObject::from_mesh(m, o).rho(), Exact(r));
  EXPECT_EQ(GraspObject::from_mesh(m, o).rho(), GraspObject::from_mesh(cube(), o).rho());
  const CliRun a = quality_cli(write("stray.off", m), kGraspText, {"--rho", "auto"});
  const CliRun ref = quality_cli(write("cube.off", cube()), kGraspText, {"--rho", "auto"});
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(ref.code, 0) << ref.err;
  EXPECT_EQ(a.json()["rho"], ref.json()["rho"]);
  EXPECT_EQ(a.json()["quality_squared"], ref.json()["quality_squared"]);
}

// Zero-area faces. (a) A face with a repeated index, (0, 0, 1): it has no edges (counted in
// repeated_vertex_faces), the mesh stays closed; unused it changes nothing, used as a contact it
// is refused (zero normal: InputError, CLI exit 2). (b) A sliver with three distinct collinear
// vertices inside a closed, consistent mesh (face 0 split at the midpoint of its edge 0-2):
// the same two outcomes, and the centroid stays exactly 0.
TEST_F(HostileMesh, ZeroAreaFaces) {
  const GraspObject ref = GraspObject::from_mesh(cube());
  {
    Mesh m = cube();
    m.faces.push_back({0, 0, 1});  // face 12
    EXPECT_EQ(mesh_topology(m).repeated_vertex_faces, 1u);
    const GraspObject g = GraspObject::from_mesh(m);
    EXPECT_EQ(g.center(), (V{0, 0, 0}));
    EXPECT_EQ(quality(g, kGrasp).q2, quality(ref, kGrasp).q2);
    EXPECT_THROW(g.contacts<Exact>({8, 10, 12}), InputError);
    const std::string file = write("repeated.off", m);
    EXPECT_EQ(quality_cli(file, kGraspText).code, 0);
    expect_clear_error(quality_cli(file, "8,10,0,2,4,12"), 2, "zero normal");
  }
  {
    Mesh m = cube();
    m.vertices.push_back({-1, 0, -1});  // 8: midpoint of vertices 0 and 2
    m.faces[0] = {0, 8, 6};
    m.faces.push_back({8, 2, 6});  // 12
    m.faces.push_back({0, 2, 8});  // 13: collinear, zero area
    const MeshTopology t = mesh_topology(m);
    EXPECT_TRUE(t.closed());
    EXPECT_TRUE(t.consistently_oriented());
    const GraspObject g = GraspObject::from_mesh(m);
    EXPECT_EQ(g.center(), (V{0, 0, 0}));
    EXPECT_EQ(solid_properties(m).volume, 8);
    const std::vector<int> grasp = {8, 10, 1, 2, 4, 6};  // avoids the split face 0
    EXPECT_EQ(quality(g, grasp).q2, quality(ref, grasp).q2);
    EXPECT_THROW(g.contacts<Exact>({8, 10, 13}), InputError);
    const std::string file = write("sliver.off", m);
    const CliRun ok = quality_cli(file, "8,10,1,2,4,6");
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_EQ(ok.json()["quality_squared"], to_string(quality(ref, grasp).q2));
    expect_clear_error(quality_cli(file, "8,10,1,2,4,13"), 2, "zero normal");
  }
}

// NaN and infinite coordinates in every text format and in binary STL / PLY: FileError in the
// library, exit 2 from the CLI, never a mesh with a non-finite vertex.
TEST_F(HostileMesh, NonFiniteCoordinatesAreRefused) {
  const std::string tet_faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  struct Case {
    std::string name, text;
  };
  std::vector<Case> cases;
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e309", "-1e400", "infinity"}) {
    cases.push_back({std::string("off-") + bad + ".off",
                     "OFF\n4 4 0\n0 0 0\n1 0 0\n0 " + std::string(bad) + " 0\n0 0 1\n" + tet_faces});
    cases.push_back({std::string("obj-") + bad + ".obj",
                     "v 0 0 0\nv 1 0 0\nv 0 1 " + std::string(bad) + "\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"});
    cases.push_back({std::string("ply-") + bad + ".ply",
                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                     "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n" +
                         std::string(bad) + " 0 0\n0 1 0\n0 0 1\n" + tet_faces});
    cases.push_back({std::string("stl-") + bad + ".stl",
                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 " +
                         std::string(bad) + " 0\nendloop\nendfacet\nendsolid t\n"});
  }
  // Binary STL (one facet, a NaN and an infinite corner) and binary PLY (an infinite x).
  for (float bad : {std::nanf(""), HUGE_VALF}) {
    std::string stl(80, ' ');
    const std::uint32_t n = 1;
    stl.append(reinterpret_cast<const char*>(&n), 4);
    const float facet[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, bad, 0};
    stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
    stl.append(2, '\0');
    cases.push_back({std::string("binary-") + (std::isnan(bad) ? "nan" : "inf") + ".stl", stl});
  }
  {
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
        "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const double v[9] = {0, 0, 0, HUGE_VAL, 0, 0, 0, 1, 0};
    ply.append(reinterpret_cast<const char*>(v), sizeof v);
    const unsigned char three = 3;
    const std::int32_t idx[3] = {0, 1, 2};
    ply.append(reinterpret_cast<const char*>(&three), 1);
    ply.append(reinterpret_cast<const char*>(idx), sizeof idx);
    cases.push_back({"binary-inf.ply", ply});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = write(c.name, c.text);
    try {
      const Mesh m = read_mesh(file);
      ADD_FAILURE() << "accepted a non-finite coordinate: " << m.vertices.size() << " vertices";
    } catch (const FileError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception: " << e.what();
    }
    const CliRun r = quality_cli(file, "0");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("certgrasp: error: ", 0), 0u) << r.err;
  }
}

/// Exact value of a double as a decimal integer or p/q string (for --rho).
std::string exact_text(double x) { return to_string(Exact(x)); }

// Huge and tiny coordinates: the cube scaled by s. Everything is exact: the centroid is exactly
// 0, the volume exactly 8 s^3 (about 1e900 for s = 1e300: no overflow). Scale invariance: with
// rho = s the wrenches of the scaled grasp are exactly those of the unit grasp (the generator
// normalises the normal by its largest |component|, exactly), so Q(s mesh, rho = s) ==
// Q(mesh, rho = 1) exactly, for powers of two and for 1e300 alike (library and CLI).
TEST_F(HostileMesh, HugeAndTinyCoordinatesAreExact) {
  const GraspObject unit = GraspObject::from_mesh(cube());
  const Quality qu = quality(unit, kGrasp);
  for (double s : {std::ldexp(1.0, 997), std::ldexp(1.0, -997), 1e300, 1e-300}) {
    SCOPED_TRACE("scale " + format_double(s));
    const Mesh m = cube(s);
    const SolidProperties sp = solid_properties(m);
    EXPECT_EQ(sp.volume, 8 * Exact(s) * Exact(s) * Exact(s));
    EXPECT_EQ(sp.centroid, (V{0, 0, 0}));
    ObjectOptions o;
    o.rho = Exact(s);
    const GraspObject g = GraspObject::from_mesh(m, o);
    const Quality q = quality(g, kGrasp);
    EXPECT_EQ(q.status, qu.status);
    EXPECT_EQ(q.q2, qu.q2);

    // The CLI: exact rho given as the exact value of the double s.
    const std::string file = write("scaled.off", m);
    const CliRun r = quality_cli(file, kGraspText, {"--rho", exact_text(s)});
    ASSERT_EQ(r.code, 0) << r.err;
    const Json j = r.json();
    EXPECT_EQ(j["status"], "interior");
    EXPECT_EQ(j["quality_squared"], to_string(q.q2));
    EXPECT_EQ(j["center"].dump().find("/"), std::string::npos) << j["center"].dump();
    // rho auto: the smallest double >= sqrt(3) s; finite, and the same status.
    const CliRun a = quality_cli(file, kGraspText, {"--rho", "auto"});
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(a.json()["status"], "interior");
    EXPECT_TRUE(std::isfinite(a.json()["quality"].get<double>()));
  }
}

// Scale invariance for any scale, not only powers of two (was open finding O3: the generator
// normalised N by a power of two and rounded q ~ 1/|N| to a double, which does not commute with
// a non-binary scale; Q^2 differed in the last bits, for 1e300 even the facet count). Now k N
// with k = 1 / max |N_i| is the same rational for every scale, hence the same primitives.
// Checked on the primitives themselves too (forces identical, torsion factors scale by 1/s^2).
TEST_F(HostileMesh, ScaleInvarianceIsExactForAnyScale) {
  const GraspObject unit = GraspObject::from_mesh(cube());
  const Quality qu = quality(unit, kGrasp);
  const ContactModel sfl = ContactModel::sfl(rat(1, 2), rat(1, 5), 6);
  for (double s : {1e300, 1e-300, 3.0, 0.1, 1e-7}) {
    SCOPED_TRACE(format_double(s));
    ObjectOptions o;
    o.rho = Exact(s);
    const GraspObject g = GraspObject::from_mesh(cube(s), o);
    EXPECT_EQ(quality(g, kGrasp).q2, qu.q2);
    for (int f : kGrasp) {
      const Vec3<Exact> n = g.contacts<Exact>({f})[0].normal, nu = unit.contacts<Exact>({f})[0].normal;
      const ContactPrimitives<Exact> p = contact_primitives<Exact>(n, sfl), pu = contact_primitives<Exact>(nu, sfl);
      EXPECT_EQ(p.forces, pu.forces);
      ASSERT_EQ(p.torsion.size(), pu.torsion.size());
      for (std::size_t k = 0; k < p.torsion.size(); ++k)
        EXPECT_EQ(p.torsion[k] * Exact(s) * Exact(s), pu.torsion[k]);
    }
  }
}

// Float arithmetic on huge / tiny meshes: doubles overflow (normals ~ s^2 = 1e600) or underflow
// (1e-600). The float path must give a clear error or the exact path's status, never a silently
// different answer.
TEST_F(HostileMesh, FloatPathOnHugeAndTinyMeshes) {
  for (double s : {1e300, 1e-300}) {
    SCOPED_TRACE("scale " + format_double(s));
    const std::string file = write("scaled.off", cube(s));
    const CliRun r = quality_cli(file, kGraspText, {"--rho", exact_text(s), "--arith", "float"});
    if (r.code == 0) {
      EXPECT_EQ(r.json()["status"], "interior") << r.out;
    } else {
      EXPECT_TRUE(r.code == 2 || r.code == 3) << r.code << " " << r.err;
      EXPECT_EQ(r.err.rfind("certgrasp: error: ", 0), 0u) << r.err;
    }
    const CliRun c = quality_cli(file, kGraspText, {"--rho", exact_text(s), "--cross-check"});
    EXPECT_TRUE(c.code == 0 || c.code == 3) << c.code << " " << c.err;
    if (c.code == 0) EXPECT_EQ(c.json()["status"], "interior");
  }
}

// Several components: two disjoint outward cubes (side 2 at 0 and at (10, 0, 0)). The solid is
// their union: volume 16, centroid (5, 0, 0) exactly. Force closure does not depend on the
// reference point ((f, tau) -> (f, tau - d x f) is a bijection), so kGrasp on the first cube is
// still interior; its Q changes with c.
TEST_F(HostileMesh, SeveralComponents) {
  const Mesh m = merged(cube(), cube(1, {10, 0, 0}));
  const SolidProperties sp = solid_properties(m);
  EXPECT_EQ(sp.volume, 16);
  EXPECT_EQ(sp.centroid, (V{5, 0, 0}));
  const GraspObject g = GraspObject::from_mesh(m);
  EXPECT_EQ(g.center(), (V{5, 0, 0}));
  EXPECT_EQ(quality(g, kGrasp).status, ClosureStatus::interior);
  const CliRun r = quality_cli(write("two.off", m), kGraspText);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["status"], "interior");
  EXPECT_EQ(r.json()["center"].dump(), Json::array({"5", "0", "0"}).dump());
  // A component that is open (a loose triangle): the whole is open, refused without a centre.
  Mesh loose = cube();
  loose.vertices.push_back({5, 5, 5});
  loose.vertices.push_back({6, 5, 5});
  loose.vertices.push_back({5, 6, 5});
  loose.faces.push_back({8, 9, 10});
  EXPECT_THROW(GraspObject::from_mesh(loose), GeometryError);
}

// A closed component inside another, inward facing: a cavity (hollow solid). Legitimate: the
// volume is 8 - 1 and the centroid the exact centroid of the hollow solid, (-1/14, 0, 0) for a
// unit cavity centred at (1/2, 0, 0).
TEST_F(HostileMesh, InwardComponentInsideIsACavity) {
  const Mesh m = merged(cube(), reversed(cube(0.5, {0.5, 0, 0})));
  const GraspObject g = GraspObject::from_mesh(m);
  EXPECT_EQ(solid_properties(g.mesh()).volume, 7);
  EXPECT_EQ(g.center(), (V{rat(-1, 14), 0, 0}));
  EXPECT_TRUE(g.notes().empty());
}

// A DISJOINT component that is inward facing is a solid with reversed faces, not a cavity (was
// open finding O2: volume 7 and centroid (-10/7, 0, 0), outside the object, without a note).
// Rule (orient_outward): components nest; outward ones at even depth, inward (cavities) at odd
// depth; a separate part (outermost component and what it contains) that is exactly reversed is
// reoriented with a note. Input: the cube plus a unit cube at (10, 0, 0) with reversed faces.
// Expected: volume 9, centroid of the two outward cubes (8*0 + 1*10)/9, a note; the library's
// solid_properties refuses the mixed mesh instead of returning a silently wrong centroid.
TEST_F(HostileMesh, DisjointInwardComponentIsNotACavity) {
  const Mesh m = merged(cube(), reversed(cube(0.5, {10, 0, 0})));
  EXPECT_THROW(solid_properties(m), GeometryError);
  const GraspObject g = GraspObject::from_mesh(m);
  EXPECT_TRUE(has_note(g, "1 of the mesh's 2 separate closed parts were inward-oriented")) << g.notes().size();
  EXPECT_TRUE(has_note(g, "containing faces 12"));
  EXPECT_EQ(solid_properties(g.mesh()).volume, 9);
  EXPECT_EQ(g.center(), (V{rat(10, 9), 0, 0}));
  // The repaired faces are the file's faces of the first cube unchanged, of the second reversed.
  EXPECT_EQ(g.mesh().faces, merged(cube(), cube(0.5, {10, 0, 0})).faces);
  const CliRun r = quality_cli(write("disjoint.off", m), kGraspText);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json()["center"].dump(), Json::array({"10/9", "0", "0"}).dump());
  EXPECT_NE(r.json()["notes"].dump().find("inward-oriented"), std::string::npos) << r.out;
}

// More nestings, each against the centroid of the intended solid computed from the boxes'
// volumes and centres:
//  - an inward hollow cube (both shells reversed: the outer inward, the cavity outward) is a
//    wholly reversed mesh: all faces reversed, the cavity's centroid (-1/14, 0, 0);
//  - that inward hollow cube next to an outward cube at (10, 0, 0): only its part is reversed,
//    volume 7 + 8, centroid (7 (-1/14) + 8 * 10) / 15 = 53/10;
//  - an island (outward) inside a cavity inside a cube: side 4 (64) - side 2 (8) + side 1 at
//    x = 1/4 (1): volume 57, centroid (1/4) / 57 = 1/228; no note;
//  - two outward cubes touching at a corner (shared vertex): separate components, nesting decided
//    from other vertices; side 2 at 0 and side 1 at (3/2, 3/2, 3/2): centroid 1/6 each; the same
//    with the small one reversed: repaired, same centroid.
TEST_F(HostileMesh, NestedAndTouchingComponents) {
  const Mesh hollow = merged(cube(), reversed(cube(0.5, {0.5, 0, 0})));
  {
    const GraspObject g = GraspObject::from_mesh(reversed(hollow));
    EXPECT_TRUE(has_note(g, "all faces reversed"));
    EXPECT_EQ(solid_properties(g.mesh()).volume, 7);
    EXPECT_EQ(g.center(), (V{rat(-1, 14), 0, 0}));
    EXPECT_EQ(solid_properties(reversed(hollow)).volume, -7);
  }
  {
    const GraspObject g = GraspObject::from_mesh(merged(reversed(hollow), cube(1, {10, 0, 0})));
    EXPECT_TRUE(has_note(g, "1 of the mesh's 2 separate closed parts"));
    EXPECT_EQ(solid_properties(g.mesh()).volume, 15);
    EXPECT_EQ(g.center(), (V{rat(53, 10), 0, 0}));
  }
  {
    const Mesh island = merged(merged(cube(2), reversed(cube())), cube(0.5, {0.25, 0, 0}));
    const GraspObject g = GraspObject::from_mesh(island);
    EXPECT_TRUE(g.notes().empty());
    EXPECT_EQ(solid_properties(island).volume, 57);
    EXPECT_EQ(g.center(), (V{rat(1, 228), 0, 0}));
    const GraspObject r = GraspObject::from_mesh(reversed(island));
    EXPECT_TRUE(has_note(r, "all faces reversed"));
    EXPECT_EQ(r.center(), g.center());
  }
  for (bool flip : {false, true}) {
    SCOPED_TRACE(flip ? "small cube reversed" : "both outward");
    Mesh small = cube(0.5, {1.5, 1.5, 1.5});
    if (flip) small = reversed(small);
    Mesh m = merged(cube(), small);
    // Share the corner vertex (1, 1, 1) = cube vertex 7 = small cube vertex 0 (index 8).
    for (auto& f : m.faces)
      for (int& v : f)
        if (v == 8) v = 7;
    EXPECT_EQ(m.vertices[7], m.vertices[8]);
    const GraspObject g = GraspObject::from_mesh(m);
    EXPECT_EQ(g.center(), (V{rat(1, 6), rat(1, 6), rat(1, 6)}));
    EXPECT_EQ(has_note(g, "separate closed parts"), flip);
  }
}

// Nestings that have no single reading are refused (GeometryError, CLI exit 3), never guessed:
//  - an outward cube inside an outward cube: a cavity with reversed faces, or a second shell
//    overlapping the first (union: the big cube)? The winding number is 2 inside;
//  - an island with reversed faces inside a cavity;
//  - two overlapping outward cubes (a vertex of one inside the other).
TEST_F(HostileMesh, AmbiguousNestingIsRefused) {
  const std::vector<std::pair<std::string, Mesh>> cases = {
      {"shell-in-shell", merged(cube(), cube(0.5, {0.5, 0, 0}))},
      {"reversed-island", merged(merged(cube(2), reversed(cube())), reversed(cube(0.5, {0.25, 0, 0})))},
      {"overlapping", merged(cube(), cube(1, {1, 1, 1}))},
  };
  for (const auto& [name, m] : cases) {
    SCOPED_TRACE(name);
    EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
    EXPECT_THROW(solid_properties(m), GeometryError);
    expect_clear_error(quality_cli(write(name + ".off", m), kGraspText), 3, "component");
    // An explicit centre does not help: the contact normals need the orientation too.
    expect_clear_error(quality_cli(write(name + ".off", m), kGraspText, {"--center", "0,0,0"}), 3, "component");
  }
}

// Debian's *-shuffled meshes: faces with random orientation (inconsistent edges). Refused without
// a centre with the counts in the message; cube4-shuffled has quads: refused by the reader.
TEST_F(HostileMesh, ShuffledMeshesFromDebian) {
  for (const char* name : {"cube-shuffled.off", "tet-shuffled.off", "oblong-shuffled.off", "blobby-shuffled.off"}) {
    SCOPED_TRACE(name);
    const std::string file = real_mesh(name);
    const Mesh m = read_mesh(file);
    const MeshTopology t = mesh_topology(m);
    EXPECT_GT(t.inconsistent_edges, 0u);
    EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
    expect_clear_error(quality_cli(file, "0,1,2"), 3, "inconsistently oriented");
  }
  {
    const std::string file = real_mesh("cube-shuffled.off");
    const CliRun r = quality_cli(file, "0,2,4,6,8,10", {"--center", "0,0,0"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.json()["notes"].dump().find("face order"), std::string::npos);
  }
  // Quads: split into triangles on reading; the shuffled orientation is then what is refused.
  const std::string quads = real_mesh("cube4-shuffled.off");
  const Mesh m = read_mesh(quads);
  EXPECT_EQ(m.source_faces.size(), m.faces.size());
  EXPECT_GT(mesh_topology(m).inconsistent_edges, 0u);
  expect_clear_error(quality_cli(quads, "0"), 3, "inconsistently oriented");
}

}  // namespace
}  // namespace certgrasp
