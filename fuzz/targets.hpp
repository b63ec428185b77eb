#pragma once
// The bodies of certgrasp's fuzz targets, shared by the libFuzzer entry points
// (fuzz/fuzz_entry.cpp, built with clang by fuzz/CMakeLists.txt) and the deterministic smoke
// test of the default suite (tests/robustness/fuzz_smoke_test.cpp, built with any compiler).
//
// Contract of every target: given arbitrary bytes, the code under test either returns a result
// that satisfies its documented postconditions or throws a certgrasp::Error that is not an
// InternalError. Anything else is a finding:
//   - a crash, hang or sanitizer report (seen by libFuzzer / the sanitizer build),
//   - a certgrasp::InternalError (an invariant failed: a bug by the library's own definition),
//   - any other exception (std::bad_alloc, std::out_of_range, ...),
//   - a violated postcondition or round trip, reported as fuzz::Finding.
// run_guarded() classifies an exception; the callers decide what to do with a finding
// (libFuzzer: abort, so it saves the input; the smoke test: a test failure with the input).
//
// Targets:
//   wrench_file        parse_wrenches from a stream, then write_wrenches and parse again
//                      (identical), and for small sets the exact hull and closure status.
//   mesh_off/obj/ply/stl  read_mesh from a stream in that format, the documented
//                      postconditions, mesh_topology, GraspObject::from_mesh (exact centroid)
//                      and a write_ply / read_mesh round trip through a stream (identical
//                      vertices and faces).
//   cloud_xyz/cloud_ply read_point_cloud from a stream, its postconditions, cloud_contact_points.
//   rational           parse_rational (every numeric option), canonical form, round trip
//                      through to_string, nearest-double agreement with strtod on decimals,
//                      round_up/round_down/sqrt_nearest brackets; and the keyword option
//                      parsers (arith, model, linearisation, points, cloud normals).
//
// Every reader target reads the input a second time as a pipe or a device gives it (PipeBuf: no
// seeking, no size, a few bytes per read) under tight limits derived from the input
// (tight_limits): it must refuse with a certgrasp::Error or read exactly what the first read
// gave (a limit only ever refuses, it never changes what is read).
//
// No target writes files: the readers take the input bytes as a stream.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <istream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/mesh/contact_points.hpp"
#include "certgrasp/mesh/mass_properties.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#if __has_include("certgrasp/mesh/point_cloud.hpp")
#include "certgrasp/mesh/point_cloud.hpp"
#define CERTGRASP_FUZZ_HAVE_POINT_CLOUD 1
#else
#define CERTGRASP_FUZZ_HAVE_POINT_CLOUD 0
#endif

namespace certgrasp::fuzz {

/// A violated postcondition: always a finding.
class Finding : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

inline void expect(bool condition, const std::string& what) {
  if (!condition) throw Finding(what);
}

// Sizes above which the expensive follow-up checks are skipped (the parser itself always runs).
inline constexpr std::size_t kMaxHullWrenches = 14;
inline constexpr std::size_t kMaxHullComponentBits = 256;
inline constexpr std::size_t kMaxObjectFaces = 4000;
inline constexpr std::size_t kMaxCloudPoints = 2000;

/// The input bytes as a stream, for the readers.
inline std::istringstream input_stream(const std::uint8_t* data, std::size_t size) {
  return std::istringstream(std::string(reinterpret_cast<const char*>(data), size));
}

/// The bytes as a pipe or a device delivers them: no seeking, no size, at most 7 bytes per read.
class PipeBuf : public std::streambuf {
public:
  PipeBuf(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

protected:
  int_type underflow() override {
    if (pos_ >= size_) return traits_type::eof();
    const std::size_t n = std::min<std::size_t>(sizeof buf_, size_ - pos_);
    std::memcpy(buf_, data_ + pos_, n);
    pos_ += n;
    setg(buf_, buf_, buf_ + n);
    return traits_type::to_int_type(buf_[0]);
  }

private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
  char buf_[7];
};

/// Small limits, varied with the input, so that every refusal is reached: one byte under the
/// input's size for a third of the inputs, short lines, few digits, few records.
inline InputLimits tight_limits(std::size_t size) {
  InputLimits l;
  l.file_bytes = l.stream_bytes = size > 0 && size % 3 == 0 ? size - 1 : size + 1;
  l.line_bytes = 16 + size % 97;
  l.number_digits = 4 + size % 13;
  l.mesh_vertices = 4 + size % 5;
  l.mesh_faces = 4 + size % 7;
  l.cloud_points = 2 + size % 5;
  l.wrenches = 6 + size % 9;
  return l;
}

/// Reads the input again through PipeBuf under tight_limits with `read(stream, limits)`: a
/// certgrasp::Error (a refusal) or `same(result)` must hold.
template <class Read, class Same>
void expect_limits_only_refuse(const std::uint8_t* data, std::size_t size, Read read, Same same) {
  PipeBuf buf(data, size);
  std::istream pipe(&buf);
  try {
    expect(same(read(pipe, tight_limits(size))), "a read under tight limits or from a pipe gave another result");
  } catch (const InternalError&) {
    throw;
  } catch (const Error&) {
    // Refused: the documented outcome of an input beyond a limit.
  }
}

// ---------------------------------------------------------------------------------------------
// Target bodies (exceptions propagate; see run_guarded)

/// parse_wrenches from a stream.
inline void wrench_file_target(const std::uint8_t* data, std::size_t size) {
  std::istringstream in = input_stream(data, size);
  const WrenchSet<Exact> w = parse_wrenches(in, "fuzz-input");
  expect(w.size() > 0, "parse_wrenches returned an empty set without throwing");
  expect(w.contact_of.size() == w.size(), "contact_of and wrenches differ in size");
  int max_contact = -1;
  for (int c : w.contact_of) {
    expect(c >= 0, "negative contact index");
    max_contact = std::max(max_contact, c);
  }
  expect(w.num_contacts == max_contact + 1, "num_contacts is not 1 + the largest contact index");
  expect_limits_only_refuse(
      data, size, [](std::istream& s, const InputLimits& l) { return parse_wrenches(s, "fuzz-pipe", l); },
      [&](const WrenchSet<Exact>& v) { return v.wrenches == w.wrenches && v.contact_of == w.contact_of; });
  std::size_t max_bits = 0;
  for (const auto& x : w.wrenches)
    for (const Exact& v : x) {
      expect(v.get_den() > 0 && gcd(v.get_num(), v.get_den()) == 1, "a component is not canonical");
      max_bits = std::max({max_bits, mpz_sizeinbase(v.get_num_mpz_t(), 2), mpz_sizeinbase(v.get_den_mpz_t(), 2)});
    }

  // Round trip: what write_wrenches writes, parse_wrenches reads back identically.
  std::stringstream again;
  write_wrenches(again, w);
  const WrenchSet<Exact> w2 = parse_wrenches(again, "fuzz-roundtrip");
  expect(w2.size() == w.size() && w2.contact_of == w.contact_of && w2.wrenches == w.wrenches,
         "write_wrenches / parse_wrenches round trip changed the wrenches");

  // Small sets: the exact hull and the closure status must be consistent.
  if (w.size() <= kMaxHullWrenches && max_bits <= kMaxHullComponentBits) {
    const ConvexHull<Exact> hull = convex_hull(w.wrenches);
    expect(hull.affine_rank == affine_rank<Exact>(w.wrenches), "hull rank differs from affine_rank");
    expect(hull.affine_rank >= 0 && hull.affine_rank <= 6, "affine rank out of [0, 6]");
    expect((hull.affine_rank == 6) == !hull.facets.empty(), "facets present iff rank 6 violated");
    for (const auto& f : hull.facets)
      for (const auto& x : w.wrenches) expect(dot6(f.normal, x) <= f.offset, "an input wrench lies outside a facet");
    const ClosureResult<Exact> r = evaluate_closure(hull);
    expect((r.status == ClosureStatus::degenerate) == (hull.affine_rank < 6), "degenerate iff rank < 6 violated");
    expect(sgn(r.quality_squared) >= 0, "negative Q^2");
    expect((sgn(r.quality_squared) > 0) == (r.status == ClosureStatus::interior), "Q^2 > 0 iff interior violated");
  }
}

inline void check_mesh_postconditions(const Mesh& m) {
  expect(!m.faces.empty(), "read_mesh returned a mesh without faces");
  for (const auto& v : m.vertices)
    for (double x : v) expect(std::isfinite(x), "read_mesh returned a non-finite coordinate");
  for (const auto& f : m.faces)
    for (int k : f) expect(k >= 0 && static_cast<std::size_t>(k) < m.vertices.size(), "face index out of range");
}

/// read_mesh from a stream in `format`.
inline void mesh_target(const std::uint8_t* data, std::size_t size, MeshFormat format) {
  std::istringstream in = input_stream(data, size);
  const Mesh m = read_mesh(in, format, "fuzz-input");
  check_mesh_postconditions(m);
  expect_limits_only_refuse(
      data, size, [&](std::istream& s, const InputLimits& l) { return read_mesh(s, format, "fuzz-pipe", l); },
      [&](const Mesh& v) { return v.vertices == m.vertices && v.faces == m.faces; });

  const MeshTopology t = mesh_topology(m);
  expect(t.face_neighbour_offsets.size() == m.faces.size() + 1, "face CSR offsets have the wrong size");
  expect(t.vertex_neighbour_offsets.size() == m.vertices.size() + 1, "vertex CSR offsets have the wrong size");
  expect(t.boundary_edges + t.non_manifold_edges <= t.num_edges, "more special edges than edges");

  if (m.faces.size() > kMaxObjectFaces) return;

  // Round trip through write_ply: identical vertices (17 digits read back exactly) and faces.
  std::stringstream rt;
  write_ply(rt, m);
  const Mesh back = read_mesh(rt, MeshFormat::ply, "fuzz-roundtrip");
  expect(back.vertices == m.vertices, "write_ply / read_mesh round trip changed the vertices");
  expect(back.faces == m.faces, "write_ply / read_mesh round trip changed the faces");

  // The object model: either a clear error or an exact, positive-volume solid.
  try {
    const GraspObject g = GraspObject::from_mesh(m);
    expect(g.num_points() == m.faces.size(), "one contact point per face expected");
    const SolidProperties sp = solid_properties(g.mesh());
    expect(sgn(sp.volume) > 0, "from_mesh left a mesh with non-positive volume");
    expect(sp.centroid == g.center(), "the object's centre is not the solid centroid");
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const Vec3<Exact> normal = g.contact<Exact>(static_cast<int>(f)).normal;
      const auto& a = g.mesh().vertices[static_cast<std::size_t>(g.mesh().faces[f][0])];
      const Vec3<Exact> ea{Exact(a[0]), Exact(a[1]), Exact(a[2])};
      // The normal is perpendicular to the face: n . (b - a) = 0 and n . (c - a) = 0.
      for (int k = 1; k < 3; ++k) {
        const auto& b = g.mesh().vertices[static_cast<std::size_t>(g.mesh().faces[f][k])];
        const Vec3<Exact> eb{Exact(b[0]), Exact(b[1]), Exact(b[2])};
        expect(sgn(dot(normal, eb - ea)) == 0, "a face normal is not perpendicular to its face");
      }
    }
  } catch (const GeometryError&) {
    // Open, inconsistent or zero-volume meshes: a clear error is the documented outcome.
  }
}

#if CERTGRASP_FUZZ_HAVE_POINT_CLOUD
/// read_point_cloud from a stream in `format`.
inline void point_cloud_target(const std::uint8_t* data, std::size_t size, CloudFormat format) {
  std::istringstream in = input_stream(data, size);
  const PointCloud c = read_point_cloud(in, format, "fuzz-input");
  expect(c.size() > 0, "read_point_cloud returned no points without throwing");
  expect(c.normals.size() == c.points.size(), "points and normals differ in size");
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      expect(std::isfinite(c.points[i][k]) && std::isfinite(c.normals[i][k]), "non-finite point or normal");
    expect(!(c.normals[i][0] == 0 && c.normals[i][1] == 0 && c.normals[i][2] == 0), "zero normal returned");
  }
  expect_limits_only_refuse(
      data, size, [&](std::istream& s, const InputLimits& l) { return read_point_cloud(s, format, "fuzz-pipe", l); },
      [&](const PointCloud& v) { return v.points == c.points && v.normals == c.normals; });
  if (c.size() < 2 || c.size() > kMaxCloudPoints) return;
  CloudOptions o;
  o.neighbours = static_cast<int>(std::min<std::size_t>(8, c.size() - 1));
  try {
    const ContactPointSet<Float> pts = cloud_contact_points<Float>(c, o, nullptr);
    expect(pts.size() == c.size(), "one contact point per cloud point expected");
    for (std::size_t i = 0; i < pts.size(); ++i)
      expect(pts.num_neighbours(static_cast<int>(i)) >= o.neighbours, "a point has fewer than k neighbours");
  } catch (const GeometryError&) {
    // Normals pointing away from the centroid for most points: the documented refusal.
  }
}
#endif

/// True when s is [+-]digits[.digits][(e|E)[+-]digits] with at least one mantissa digit.
inline bool plain_decimal(std::string_view s) {
  std::size_t i = 0, digits = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t e = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++e;
    if (e == 0) return false;
  }
  return i == s.size();
}

/// parse_rational and the keyword option parsers.
inline void rational_target(const std::uint8_t* data, std::size_t size) {
  const std::string s(reinterpret_cast<const char*>(data), size);

  // Keyword options: each returns a value that prints back as the input, or throws InputError.
  auto keyword = [&](auto parse) {
    try {
      const auto v = parse(s);
      expect(to_string(v) == s, "a keyword parser accepted '" + s.substr(0, 40) + "' but prints '" + to_string(v) + "'");
    } catch (const InputError&) {
    }
  };
  keyword([](const std::string& t) { return parse_arithmetic(t); });
  keyword([](const std::string& t) { return parse_contact_type(t); });
  keyword([](const std::string& t) { return parse_linearisation(t); });
  keyword([](const std::string& t) { return parse_point_kind(t); });
#if CERTGRASP_FUZZ_HAVE_POINT_CLOUD
  keyword([](const std::string& t) { return parse_cloud_normals(t); });
#endif

  const Exact q = parse_rational(s, "fuzz");
  expect(q.get_den() > 0 && gcd(q.get_num(), q.get_den()) == 1, "parse_rational returned a non-canonical rational");
  expect(parse_rational(to_string(q), "fuzz") == q, "to_string / parse_rational round trip changed the value");
  try {
    expect(parse_rational(s, "fuzz", tight_limits(size)) == q, "parse_rational under tight limits gave another value");
  } catch (const InputError&) {
    // Beyond number_digits.
  }

  // Trimmed decimal literal: the nearest double must agree with glibc's correctly rounded strtod.
  std::string_view t = s;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.remove_prefix(1);
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.remove_suffix(1);
  const double d = to_double(q);
  if (plain_decimal(t) && t.size() < 400) {
    const std::string copy(t);
    const double ref = std::strtod(copy.c_str(), nullptr);
    expect(d == ref || (std::isinf(d) && std::isinf(ref) && (d > 0) == (ref > 0)),
           "to_double(parse_rational(\"" + copy + "\")) differs from strtod");
  }
  if (std::isfinite(d)) {
    // Above DBL_MAX (below the rounding boundary) round_up is +inf, below -DBL_MAX round_down
    // is -inf: no double is on that side. Exact(inf) would raise SIGFPE inside GMP.
    const double lo = round_down(q), hi = round_up(q);
    expect(!std::isnan(lo) && !std::isnan(hi), "round_down / round_up gave NaN");
    expect((!std::isfinite(lo) || Exact(lo) <= q) && (!std::isfinite(hi) || q <= Exact(hi)),
           "round_down / round_up do not bracket the value");
    expect(std::isfinite(lo) || std::isfinite(hi), "both roundings infinite for a finite nearest double");
    expect(d == lo || d == hi, "to_double is neither the lower nor the upper rounding");
    expect(std::nextafter(lo, std::numeric_limits<double>::infinity()) >= hi, "the bracket is wider than one ulp");
  }
  // sqrt_nearest over the whole range of q (was SIGFPE above ~1e308, a hang below ~1e-323).
  if (sgn(q) > 0) {
    // sqrt_nearest(q) = r is correctly rounded: q lies between the squares of the midpoints
    // to its neighbours; +inf only from (DBL_MAX + half an ulp)^2 on.
    const double r = sqrt_nearest(q);
    expect(!std::isnan(r) && r >= 0, "sqrt_nearest gave NaN or a negative value");
    if (std::isinf(r)) {
      const Exact boundary = Exact(std::numeric_limits<double>::max()) + Exact(std::ldexp(1.0, 970));
      expect(q >= boundary * boundary, "sqrt_nearest is inf below the overflow boundary");
      return;
    }
    const Exact er(r);
    const Exact below = (Exact(std::nextafter(r, 0.0)) + er) / 2, above = (Exact(std::nextafter(r, INFINITY)) + er) / 2;
    expect(below * below <= q && q <= above * above, "sqrt_nearest is not the nearest double to sqrt(q)");
  }
}

// ---------------------------------------------------------------------------------------------
// The registry: one entry per target (the libFuzzer binaries and the smoke test use the same).

struct Target {
  const char* name;    ///< fuzz_<name> binary, fuzz/corpus/<name>/ seed directory
  std::function<void(const std::uint8_t*, std::size_t)> run;
};

inline const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"wrench_file", wrench_file_target},
      {"mesh_off", [](const std::uint8_t* d, std::size_t n) { mesh_target(d, n, MeshFormat::off); }},
      {"mesh_obj", [](const std::uint8_t* d, std::size_t n) { mesh_target(d, n, MeshFormat::obj); }},
      {"mesh_ply", [](const std::uint8_t* d, std::size_t n) { mesh_target(d, n, MeshFormat::ply); }},
      {"mesh_stl", [](const std::uint8_t* d, std::size_t n) { mesh_target(d, n, MeshFormat::stl); }},
#if CERTGRASP_FUZZ_HAVE_POINT_CLOUD
      {"cloud_xyz", [](const std::uint8_t* d, std::size_t n) { point_cloud_target(d, n, CloudFormat::xyz); }},
      {"cloud_ply", [](const std::uint8_t* d, std::size_t n) { point_cloud_target(d, n, CloudFormat::ply); }},
#endif
      {"rational", rational_target},
  };
  return all;
}

inline const Target* find_target(std::string_view name) {
  for (const Target& t : targets())
    if (name == t.name) return &t;
  return nullptr;
}

/// What one input did.
enum class Outcome {
  accepted,  ///< parsed, every postcondition held
  rejected,  ///< a certgrasp::Error other than InternalError: the documented clear error
  finding    ///< anything else (message in *message)
};

/// Runs `target` on one input and classifies what happened. Crashes are not caught (they are
/// findings for libFuzzer and the sanitizers).
inline Outcome run_guarded(const Target& target, const std::uint8_t* data, std::size_t size,
                           std::string* message = nullptr) {
  auto note = [&](const std::string& m) {
    if (message) *message = m;
  };
  try {
    target.run(data, size);
    return Outcome::accepted;
  } catch (const InternalError& e) {
    note(std::string("InternalError: ") + e.what());
  } catch (const Error& e) {
    note(e.what());
    return Outcome::rejected;
  } catch (const Finding& e) {
    note(std::string("postcondition: ") + e.what());
  } catch (const std::bad_alloc&) {
    note("std::bad_alloc (the input should have been refused with a clear error)");
  } catch (const std::exception& e) {
    note(std::string("non-certgrasp exception: ") + e.what());
  } catch (...) {
    note("unknown exception");
  }
  return Outcome::finding;
}

}  // namespace certgrasp::fuzz
