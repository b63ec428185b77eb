#include "certgrasp/mesh/mass_properties.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

// Integer sums over faces with vertices A, B, C (integer coordinates, scale 2^e):
//   s  = sum det(A, B, C)                 (6 volume / 2^(3e))
//   sp = sum det(A, B, C) (A + B + C)     (24 first moment / 2^(4e))
struct IntegerMoments {
  mpz_class s;
  Vec3<mpz_class> sp;
  long exponent = 0;
};

IntegerMoments integer_moments(const Mesh& mesh) {
  ScaledIntegerVertices iv = scaled_integer_vertices(mesh);
  IntegerMoments out;
  out.exponent = iv.exponent;
  mpz_class c0, c1, c2, det, sum;
  const auto nv = static_cast<long long>(iv.coords.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InputError("mesh", std::to_string(t[k]),
                         "face " + std::to_string(f) + " has a vertex index out of range");
    const Vec3<mpz_class>& a = iv.coords[static_cast<std::size_t>(t[0])];
    const Vec3<mpz_class>& b = iv.coords[static_cast<std::size_t>(t[1])];
    const Vec3<mpz_class>& c = iv.coords[static_cast<std::size_t>(t[2])];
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
    if (sgn(det) == 0) continue;
    mpz_add(out.s.get_mpz_t(), out.s.get_mpz_t(), det.get_mpz_t());
    for (int i = 0; i < 3; ++i) {
      mpz_add(sum.get_mpz_t(), a[i].get_mpz_t(), b[i].get_mpz_t());
      mpz_add(sum.get_mpz_t(), sum.get_mpz_t(), c[i].get_mpz_t());
      mpz_addmul(out.sp[i].get_mpz_t(), det.get_mpz_t(), sum.get_mpz_t());
    }
  }
  return out;
}

void require_closed_oriented(const Mesh& mesh, const char* what) {
  MeshTopology topo = mesh_topology(mesh);
  if (topo.closed() && topo.consistently_oriented()) return;
  std::string msg = std::string(what) + ": the mesh is not a closed, consistently oriented surface (" +
                    std::to_string(topo.boundary_edges) + " boundary edges, " +
                    std::to_string(topo.non_manifold_edges) + " non-manifold edges, " +
                    std::to_string(topo.inconsistent_edges) + " inconsistently oriented edges";
  if (topo.repeated_vertex_faces > 0)
    msg += ", " + std::to_string(topo.repeated_vertex_faces) + " faces with a repeated vertex";
  msg += "); give the reference point explicitly (--center) or repair the mesh";
  throw GeometryError(msg);
}

}  // namespace

SolidProperties solid_properties(const Mesh& mesh) {
  require_closed_oriented(mesh, "solid volume and centroid");
  IntegerMoments m = integer_moments(mesh);
  if (sgn(m.s) == 0) throw GeometryError("solid volume and centroid: the mesh encloses zero volume");
  SolidProperties out;
  // volume = s 2^(3e) / 6
  out.volume = times_power_of_two(m.s, 3 * m.exponent) / Exact(6);
  // centroid = (sp 2^(4e) / 24) / (s 2^(3e) / 6) = sp 2^e / (4 s)
  for (int i = 0; i < 3; ++i) {
    Exact c(m.sp[i], m.s);
    c.canonicalize();
    out.centroid[i] = times_power_of_two(1, m.exponent) * c / Exact(4);
  }
  return out;
}

void orient_outward(Mesh& mesh) {
  require_closed_oriented(mesh, "outward orientation");
  IntegerMoments m = integer_moments(mesh);
  if (sgn(m.s) == 0) throw GeometryError("outward orientation: the mesh encloses zero volume");
  if (sgn(m.s) > 0) return;
  for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  mesh.notes.push_back("faces were inward-oriented (negative volume); all faces reversed");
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
  mpz_class best = 0, d, n;
  for (const auto& x : iv.coords) {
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
