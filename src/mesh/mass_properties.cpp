#include "certgrasp/mesh/mass_properties.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "certgrasp/errors.hpp"
#include "mesh/scaled_integer.hpp"

namespace certgrasp {

namespace {

// Integer sums over the faces of one component, vertices A, B, C (integer coordinates, scale 2^e):
//   s  = sum det(A, B, C)                 (6 volume / 2^(3e))
//   sp = sum det(A, B, C) (A + B + C)     (24 first moment / 2^(4e))
struct IntegerMoments {
  mpz_class s;
  Vec3<mpz_class> sp;
};

void add_face_moments(const Vec3<mpz_class>& a, const Vec3<mpz_class>& b, const Vec3<mpz_class>& c,
                      IntegerMoments& out) {
  mpz_class c0, c1, c2, det, sum;
  // (b x c), then a . (b x c); raw mpz calls avoid temporaries.
  mpz_mul(c0.get_mpz_t(), b[1].get_mpz_t(), c[2].get_mpz_t());
  mpz_submul(c0.get_mpz_t(), b[2].get_mpz_t(), c[1].get_mpz_t());
  mpz_mul(c1.get_mpz_t(), b[2].get_mpz_t(), c[0].get_mpz_t());
  mpz_submul(c1.get_mpz_t(), b[0].get_mpz_t(), c[2].get_mpz_t());
  mpz_mul(c2.get_mpz_t(), b[0].get_mpz_t(), c[1].get_mpz_t());
  mpz_submul(c2.get_mpz_t(), b[1].get_mpz_t(), c[0].get_mpz_t());
  mpz_mul(det.get_mpz_t(), a[0].get_mpz_t(), c0.get_mpz_t());
  mpz_addmul(det.get_mpz_t(), a[1].get_mpz_t(), c1.get_mpz_t());
  mpz_addmul(det.get_mpz_t(), a[2].get_mpz_t(), c2.get_mpz_t());
  if (sgn(det) == 0) return;
  mpz_add(out.s.get_mpz_t(), out.s.get_mpz_t(), det.get_mpz_t());
  for (int i = 0; i < 3; ++i) {
    mpz_add(sum.get_mpz_t(), a[i].get_mpz_t(), b[i].get_mpz_t());
    mpz_add(sum.get_mpz_t(), sum.get_mpz_t(), c[i].get_mpz_t());
    mpz_addmul(out.sp[i].get_mpz_t(), det.get_mpz_t(), sum.get_mpz_t());
  }
}

// Checks `topo` (mesh_topology(mesh)) for a closed, consistently oriented surface.
void require_closed_oriented(const Mesh& mesh, const MeshTopology& topo, const char* what) {
  if (topo.face_neighbour_offsets.size() != mesh.faces.size() + 1)
    throw InputError("topology", std::to_string(topo.face_neighbour_offsets.size()),
                     "the topology was not computed from this mesh");
  if (topo.closed() && topo.consistently_oriented()) return;
  std::string msg = std::string(what) + ": the mesh is not a closed, consistently oriented surface (" +
                    std::to_string(topo.boundary_edges) + " boundary edges, " +
                    std::to_string(topo.non_manifold_edges) + " non-manifold edges, " +
                    std::to_string(topo.inconsistent_edges) + " inconsistently oriented edges";
  if (topo.repeated_vertex_faces > 0)
    msg += ", " + std::to_string(topo.repeated_vertex_faces) + " faces with a repeated vertex";
  msg += "); give the reference point c explicitly (the object option `center`) or repair the mesh";
  throw GeometryError(msg);
}

long det3_sign(const Vec3<mpz_class>& u, const Vec3<mpz_class>& v, const Vec3<mpz_class>& w) {
  mpz_class t, d;
  mpz_mul(t.get_mpz_t(), v[1].get_mpz_t(), w[2].get_mpz_t());
  mpz_submul(t.get_mpz_t(), v[2].get_mpz_t(), w[1].get_mpz_t());
  mpz_mul(d.get_mpz_t(), u[0].get_mpz_t(), t.get_mpz_t());
  mpz_mul(t.get_mpz_t(), v[2].get_mpz_t(), w[0].get_mpz_t());
  mpz_submul(t.get_mpz_t(), v[0].get_mpz_t(), w[2].get_mpz_t());
  mpz_addmul(d.get_mpz_t(), u[1].get_mpz_t(), t.get_mpz_t());
  mpz_mul(t.get_mpz_t(), v[0].get_mpz_t(), w[1].get_mpz_t());
  mpz_submul(t.get_mpz_t(), v[1].get_mpz_t(), w[0].get_mpz_t());
  mpz_addmul(d.get_mpz_t(), u[2].get_mpz_t(), t.get_mpz_t());
  return sgn(d);
}

// A connected component of the surface: faces connected through shared edges. Faces with a
// repeated vertex index have no edges; each is a component of its own without volume, ignored.
struct Component {
  std::vector<int> faces;  // ascending
  IntegerMoments moments;
  int sign = 0;                        // sign of the signed volume: +1 outward, -1 inward
  Vec3<double> lo, hi;                 // bounding box of its vertices (exact: file doubles)
  std::vector<int> containers;         // components whose inside contains this one
  int root = -1;                       // the outermost container (itself if none)
};

std::string component_name(const Component& c) {
  return "the component containing face " + std::to_string(c.faces.front()) + " (" +
         std::to_string(c.faces.size()) + " faces)";
}

enum class Winding { ok, on_surface, undecided };

// Winding number of the closed, consistently oriented component `d` around the point p, exact:
// the signed number of crossings of a ray from p with d's faces (+1 leaving through an outward
// face). A ray that touches an edge or a vertex is replaced by the next of a few fixed
// directions; `undecided` if all of them touch one, `on_surface` if p lies on a face of d.
Winding winding_number(const std::vector<Vec3<mpz_class>>& x, const Mesh& mesh, const Component& d,
                       const Vec3<mpz_class>& p, long& winding) {
  static const long kDirections[][3] = {{1000003, 999983, 1000033},   {-999979, 1000037, 999961},
                                        {1000039, -999953, 1000081},  {999931, 1000099, -999917},
                                        {-1000117, -999907, 1000121}, {2000003, 1000151, 3999971},
                                        {-3000017, 1999993, -999883}, {1000193, -2999999, -1999957}};
  Vec3<mpz_class> a, b, c, ba, ca, n;
  for (const auto& dir : kDirections) {
    const Vec3<mpz_class> r{mpz_class(dir[0]), mpz_class(dir[1]), mpz_class(dir[2])};
    long total = 0;
    bool touches = false;
    for (int f : d.faces) {
      const auto& t = mesh.faces[static_cast<std::size_t>(f)];
      for (int i = 0; i < 3; ++i) {
        a[i] = x[static_cast<std::size_t>(t[0])][i] - p[i];
        b[i] = x[static_cast<std::size_t>(t[1])][i] - p[i];
        c[i] = x[static_cast<std::size_t>(t[2])][i] - p[i];
      }
      const long s1 = det3_sign(r, a, b), s2 = det3_sign(r, b, c), s3 = det3_sign(r, c, a);
      const bool pos = s1 > 0 || s2 > 0 || s3 > 0, neg = s1 < 0 || s2 < 0 || s3 < 0;
      if (pos && neg) continue;  // the line misses the triangle
      for (int i = 0; i < 3; ++i) {
        ba[i] = b[i] - a[i];
        ca[i] = c[i] - a[i];
      }
      n = cross(ba, ca);
      if (sgn(n[0]) == 0 && sgn(n[1]) == 0 && sgn(n[2]) == 0) continue;  // zero area: no solid angle
      if (!pos && !neg) {  // the line lies in the triangle's plane
        touches = true;
        break;
      }
      if (s1 == 0 || s2 == 0 || s3 == 0) {  // through an edge or a vertex
        touches = true;
        break;
      }
      const int along = sgn(dot(n, r));  // nonzero: the line crosses the interior
      const int side = -sgn(dot(n, a));  // sign of n . (p - a)
      if (side == 0) return Winding::on_surface;
      if (side != along) total += along;  // the crossing is at a positive ray parameter
    }
    if (!touches) {
      winding = total;
      return Winding::ok;
    }
  }
  return Winding::undecided;
}

bool in_box(const Vec3<double>& v, const Component& d) {
  for (int i = 0; i < 3; ++i)
    if (v[i] < d.lo[i] || v[i] > d.hi[i]) return false;
  return true;
}

// Decides which components contain which: the winding number of each other component around a
// vertex of this one. Assumes components do not intersect each other (as a single closed surface
// is assumed not to intersect itself; neither is checked), so one point per component decides.
void nest(const Mesh& mesh, const std::vector<Vec3<mpz_class>>& x, std::vector<Component>& comps, const char* what) {
  for (std::size_t ci = 0; ci < comps.size(); ++ci) {
    Component& c = comps[ci];
    // Candidate points: the first few distinct vertices of c.
    std::vector<int> candidates;
    for (int f : c.faces) {
      for (int k = 0; k < 3 && candidates.size() < 6; ++k) {
        const int v = mesh.faces[static_cast<std::size_t>(f)][k];
        if (std::find(candidates.begin(), candidates.end(), v) == candidates.end()) candidates.push_back(v);
      }
      if (candidates.size() >= 6) break;
    }
    for (std::size_t di = 0; di < comps.size(); ++di) {
      if (di == ci) continue;
      const Component& d = comps[di];
      bool decided = false;
      long w = 0;
      for (int v : candidates) {
        const Vec3<double>& pv = mesh.vertices[static_cast<std::size_t>(v)];
        if (!in_box(pv, d)) {
          decided = true;
          w = 0;
          break;
        }
        bool shared = false;
        for (int f : d.faces)
          for (int k = 0; k < 3; ++k) shared |= mesh.vertices[static_cast<std::size_t>(mesh.faces[static_cast<std::size_t>(f)][k])] == pv;
        if (shared) continue;
        if (winding_number(x, mesh, d, x[static_cast<std::size_t>(v)], w) == Winding::ok) {
          decided = true;
          break;
        }
      }
      if (!decided)
        throw GeometryError(std::string(what) + ": " + component_name(c) + " touches " + component_name(d) +
                            "; cannot decide whether one lies inside the other");
      if (w == 0) continue;
      if (w != d.sign)
        throw GeometryError(std::string(what) + ": " + component_name(d) + " winds " + std::to_string(w) +
                            " times around " + component_name(c) +
                            "; the surface intersects itself (not a solid boundary)");
      c.containers.push_back(static_cast<int>(di));
    }
  }
  // Non-intersecting closed surfaces nest: the containers of a component form a chain, the
  // outermost (with no container) is its root.
  for (Component& c : comps) {
    c.root = -1;
    std::vector<std::size_t> depths;
    for (int di : c.containers) {
      depths.push_back(comps[static_cast<std::size_t>(di)].containers.size());
      if (comps[static_cast<std::size_t>(di)].containers.empty()) c.root = di;
    }
    std::sort(depths.begin(), depths.end());
    for (std::size_t k = 0; k < depths.size(); ++k)
      if (depths[k] != k)
        throw GeometryError(std::string(what) + ": " + component_name(c) +
                            " lies inside components that do not nest (they intersect or overlap)");
  }
  for (std::size_t ci = 0; ci < comps.size(); ++ci)
    if (comps[ci].root < 0) comps[ci].root = static_cast<int>(ci);
}

// The solid described by a closed, consistently oriented mesh, per connected component.
// Rule: components nest (one lies inside another, or outside every other); a solid has outward
// components at even nesting depth and inward ones (cavities) at odd depth. Each outermost
// component with everything nested in it (a "tree") must follow this rule (kept) or its exact
// opposite (`reversed`: the tree's faces are all inward, repaired by orient_outward). Anything
// else is refused: a component oriented like its container cannot be told apart between a
// cavity with reversed faces and a second shell overlapping the first.
struct Solid {
  std::vector<Component> components;
  std::vector<int> roots;          // indices of the outermost components
  std::vector<bool> reversed;      // per component: its tree is inward
  IntegerMoments total;            // of the mesh as given
  long exponent = 0;
};

Solid analyse_solid(const Mesh& mesh, const MeshTopology* given, const char* what) {
  std::optional<MeshTopology> own;
  if (!given) own = mesh_topology(mesh);
  const MeshTopology& topo = given ? *given : *own;
  require_closed_oriented(mesh, topo, what);
  const ScaledIntegerVertices iv = scaled_integer_vertices(mesh);
  Solid s;
  s.exponent = iv.exponent;
  const std::size_t nf = mesh.faces.size();
  std::vector<int> label(nf, -1);
  std::vector<int> stack;
  for (std::size_t f0 = 0; f0 < nf; ++f0) {
    if (label[f0] >= 0) continue;
    const auto& t0 = mesh.faces[f0];
    if (t0[0] == t0[1] || t0[1] == t0[2] || t0[0] == t0[2]) continue;
    const int id = static_cast<int>(s.components.size());
    Component comp;
    stack.assign(1, static_cast<int>(f0));
    label[f0] = id;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      comp.faces.push_back(f);
      for (int k = topo.face_neighbour_offsets[static_cast<std::size_t>(f)];
           k < topo.face_neighbour_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
        const int g = topo.face_neighbours[static_cast<std::size_t>(k)];
        if (label[static_cast<std::size_t>(g)] < 0) {
          label[static_cast<std::size_t>(g)] = id;
          stack.push_back(g);
        }
      }
    }
    std::sort(comp.faces.begin(), comp.faces.end());
    s.components.push_back(std::move(comp));
  }
  if (s.components.empty()) throw GeometryError(std::string(what) + ": the mesh encloses zero volume");
  for (Component& c : s.components) {
    c.lo = c.hi = mesh.vertices[static_cast<std::size_t>(mesh.faces[static_cast<std::size_t>(c.faces[0])][0])];
    for (int f : c.faces) {
      const auto& t = mesh.faces[static_cast<std::size_t>(f)];
      add_face_moments(iv.coords[static_cast<std::size_t>(t[0])], iv.coords[static_cast<std::size_t>(t[1])],
                       iv.coords[static_cast<std::size_t>(t[2])], c.moments);
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
          const double v = mesh.vertices[static_cast<std::size_t>(t[k])][i];
          c.lo[i] = std::min(c.lo[i], v);
          c.hi[i] = std::max(c.hi[i], v);
        }
    }
    c.sign = sgn(c.moments.s);
    if (c.sign == 0)
      throw GeometryError(std::string(what) + ": " +
                          (s.components.size() == 1 ? std::string("the mesh") : component_name(c)) +
                          " encloses zero volume");
    s.total.s += c.moments.s;
    for (int i = 0; i < 3; ++i) s.total.sp[i] += c.moments.sp[i];
  }
  if (s.components.size() > 1) nest(mesh, iv.coords, s.components, what);
  else s.components[0].root = 0;
  s.reversed.assign(s.components.size(), false);
  for (std::size_t ci = 0; ci < s.components.size(); ++ci) {
    const Component& c = s.components[ci];
    const Component& root = s.components[static_cast<std::size_t>(c.root)];
    if (c.root == static_cast<int>(ci)) s.roots.push_back(c.root);
    const int expected = (c.containers.size() % 2 == 0 ? 1 : -1) * root.sign;
    if (c.sign != expected)
      throw GeometryError(std::string(what) + ": " + component_name(c) + " lies inside " +
                          std::to_string(c.containers.size()) + " other component(s) and is oriented " +
                          (c.containers.size() % 2 == 0 ? "against" : "like") +
                          " its container: a cavity with reversed faces and an overlapping shell cannot be "
                          "told apart; repair the mesh");
    s.reversed[ci] = root.sign < 0;
  }
  return s;
}

// volume = s 2^(3e) / 6; centroid = (sp 2^(4e) / 24) / (s 2^(3e) / 6) = sp 2^e / (4 s).
SolidProperties properties_of(const IntegerMoments& m, long exponent) {
  if (sgn(m.s) == 0) throw GeometryError("solid volume and centroid: the mesh encloses zero volume");
  SolidProperties out;
  out.volume = times_power_of_two(m.s, 3 * exponent) / Exact(6);
  for (int i = 0; i < 3; ++i) {
    Exact c(m.sp[i], m.s);
    c.canonicalize();
    out.centroid[i] = times_power_of_two(1, exponent) * c / Exact(4);
  }
  return out;
}

}  // namespace

SolidProperties solid_properties(const Mesh& mesh, const MeshTopology* topology) {
  const Solid solid = analyse_solid(mesh, topology, "solid volume and centroid");
  const bool any_reversed = std::find(solid.reversed.begin(), solid.reversed.end(), true) != solid.reversed.end();
  const bool all_reversed = std::find(solid.reversed.begin(), solid.reversed.end(), false) == solid.reversed.end();
  if (any_reversed && !all_reversed)
    throw GeometryError(
        "solid volume and centroid: some components are inward-oriented and others outward (disjoint "
        "inward components are not cavities); orient each component outward first (orient_outward)");
  return properties_of(solid.total, solid.exponent);
}

SolidProperties orient_outward(Mesh& mesh, const MeshTopology* topology) {
  const Solid solid = analyse_solid(mesh, topology, "outward orientation");
  // Reversing a face negates its moments: the oriented solid's are the components' with the
  // reversed ones negated.
  IntegerMoments outward;
  for (std::size_t ci = 0; ci < solid.components.size(); ++ci) {
    const IntegerMoments& m = solid.components[ci].moments;
    const int sign = solid.reversed[ci] ? -1 : 1;
    outward.s += sign * m.s;
    for (int i = 0; i < 3; ++i) outward.sp[i] += sign * m.sp[i];
  }
  const SolidProperties properties = properties_of(outward, solid.exponent);
  std::size_t reversed_roots = 0;
  for (int r : solid.roots) reversed_roots += solid.reversed[static_cast<std::size_t>(r)] ? 1 : 0;
  if (reversed_roots == 0) return properties;
  for (std::size_t ci = 0; ci < solid.components.size(); ++ci)
    if (solid.reversed[ci])
      for (int f : solid.components[ci].faces) std::swap(mesh.faces[static_cast<std::size_t>(f)][1], mesh.faces[static_cast<std::size_t>(f)][2]);
  if (reversed_roots == solid.roots.size()) {
    mesh.notes.push_back("faces were inward-oriented (negative volume); all faces reversed");
    return properties;
  }
  std::string list;
  for (std::size_t k = 0, shown = 0; k < solid.roots.size(); ++k) {
    const Component& root = solid.components[static_cast<std::size_t>(solid.roots[k])];
    if (root.sign > 0) continue;
    if (++shown > 5) {
      list += ", ...";
      break;
    }
    list += (list.empty() ? "" : ", ") + std::to_string(root.faces.front());
  }
  mesh.notes.push_back(std::to_string(reversed_roots) + " of the mesh's " + std::to_string(solid.roots.size()) +
                       " separate closed parts were inward-oriented (negative volume, inside no other part, "
                       "hence not cavities); their faces were reversed (the parts containing faces " + list + ")");
  return properties;
}

Exact auto_rho(const Mesh& mesh, const Vec3<Exact>& center) {
  if (mesh.vertices.empty()) throw GeometryError("auto rho: the mesh has no vertices");
  ScaledIntegerVertices iv = scaled_integer_vertices(mesh);
  const long e = iv.exponent;
  // Common denominator: v_i - c_i = num_i / den with den = L 2^s, L = lcm of c's denominators.
  mpz_class l = 1;
  for (int i = 0; i < 3; ++i) {
    Exact ci = center[i];
    ci.canonicalize();
    mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), ci.get_den().get_mpz_t());
  }
  const long s = e < 0 ? -e : 0;
  Vec3<mpz_class> cnum;  // c_i * den
  for (int i = 0; i < 3; ++i) {
    Exact ci = center[i];
    ci.canonicalize();
    cnum[i] = ci.get_num() * (l / ci.get_den());
    mpz_mul_2exp(cnum[i].get_mpz_t(), cnum[i].get_mpz_t(), static_cast<unsigned long>(s));
  }
  mpz_class vscale = l;  // v_i * den = X_i * 2^(e+s) * L
  mpz_mul_2exp(vscale.get_mpz_t(), vscale.get_mpz_t(), static_cast<unsigned long>(e + s));
  // Only the surface counts: vertices no face uses (leftovers of an export) are skipped. A mesh
  // without faces (a point cloud's points) uses all its vertices.
  std::vector<bool> used(iv.coords.size(), mesh.faces.empty());
  for (const auto& f : mesh.faces)
    for (int v : f)
      if (v >= 0 && static_cast<std::size_t>(v) < used.size()) used[static_cast<std::size_t>(v)] = true;
  mpz_class best = 0, d, n;
  for (std::size_t vi = 0; vi < iv.coords.size(); ++vi) {
    if (!used[vi]) continue;
    const auto& x = iv.coords[vi];
    n = 0;
    for (int i = 0; i < 3; ++i) {
      mpz_mul(d.get_mpz_t(), x[i].get_mpz_t(), vscale.get_mpz_t());
      mpz_sub(d.get_mpz_t(), d.get_mpz_t(), cnum[i].get_mpz_t());
      mpz_addmul(n.get_mpz_t(), d.get_mpz_t(), d.get_mpz_t());
    }
    if (n > best) best = n;
  }
  if (sgn(best) == 0) throw GeometryError("auto rho: every vertex coincides with the centre");
  mpz_class den = l;
  mpz_mul_2exp(den.get_mpz_t(), den.get_mpz_t(), static_cast<unsigned long>(s));
  Exact d2(best, den * den);
  d2.canonicalize();

  // Estimate sqrt(best)/den to ~70 bits: t = floor(sqrt(best 4^k)).
  long bits = static_cast<long>(mpz_sizeinbase(best.get_mpz_t(), 2));
  long k = bits >= 140 ? 0 : (140 - bits + 1) / 2;
  mpz_class scaled = best, t;
  mpz_mul_2exp(scaled.get_mpz_t(), scaled.get_mpz_t(), static_cast<unsigned long>(2 * k));
  mpz_sqrt(t.get_mpz_t(), scaled.get_mpz_t());
  mpz_class est_den = den;
  mpz_mul_2exp(est_den.get_mpz_t(), est_den.get_mpz_t(), static_cast<unsigned long>(k));
  double r = to_double(Exact(t, est_den));
  const double inf = std::numeric_limits<double>::infinity();
  auto covers = [&](double x) {
    Exact ex(x);
    return ex * ex >= d2;
  };
  while (std::isfinite(r) && !covers(r)) r = std::nextafter(r, inf);
  if (!std::isfinite(r))
    throw GeometryError("auto rho: the largest vertex distance is not representable as a double");
  while (r > 0) {
    double p = std::nextafter(r, 0.0);
    if (!covers(p)) break;
    r = p;
  }
  return Exact(r);
}

}  // namespace certgrasp
