// Tests of include/certgrasp/contact/contact_model.hpp: validation, primitive counts, the
// rational sphere points (exactly on the unit sphere, close to the angles of eqs. 1, 6-7), and
// the outer growth factor Lambda.
//
// Outer containment in normalised local coordinates (X = f_t / mu, Z = tau_n / mu_t at unit
// normal force) is decided EXACTLY, without sampling: the scaled points Lambda * sphere_points
// (plus the origin) are embedded in R^6 and padded with +-e_k for the unused coordinates k. With
// the origin among the points, the slice {x_k = 0 for the padded k} of that 6D hull is exactly
// the low-dimensional hull P (a point (y, 0) = sum l_i (p_i, 0) + a e_k - b e_k + ... forces a = b,
// so y = sum l_i p_i with sum l_i <= 1, which is in P because 0 is in P). Every facet a.x <= b of
// the 6D hull restricted to the slice gives P = {y : a'.y <= b}, so
//   ideal set S subset of P  <=>  support_S(a') <= b for every facet,
// and the support functions of the normalised ideal sets are closed forms:
//   hard (disc |X| <= 1):                 |a'|
//   SFL  (double cone |X| + |Z| <= 1):    max(|a'_XY|, |a'_Z|)
//   SFE  (ball |X|^2 + Z^2 <= 1):         |a'|
// all compared squared (b >= 0 because the origin is a hull point). The 6D hull is the library's
// exact engine (tested against the brute-force oracle in tests/hull/).

#include "certgrasp/contact/contact_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"

namespace certgrasp {
namespace {

using std::numbers::pi;

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

// ------------------------------------------------------------------ counts and validation

TEST(ContactModel, PrimitiveCounts) {
  for (int m : {3, 4, 5, 8, 13, 40}) {
    EXPECT_EQ(ContactModel::hard(rat(1, 2), m).primitives_per_contact(), m);
    EXPECT_EQ(ContactModel::hard(rat(1, 2), m, Linearisation::outer).primitives_per_contact(), m);
    EXPECT_EQ(ContactModel::sfl(rat(1, 2), rat(1, 10), m).primitives_per_contact(), m + 2);
    EXPECT_EQ(ContactModel::sfl(rat(1, 2), rat(1, 10), m, Linearisation::outer).primitives_per_contact(),
              m + 2);
  }
  for (int J : {3, 4, 8, 11})
    for (int K : {1, 2, 3, 5}) {
      const auto in = ContactModel::sfe(rat(3, 10), rat(1, 10), J, K);
      const auto out = ContactModel::sfe(rat(3, 10), rat(1, 10), J, K, Linearisation::outer);
      EXPECT_EQ(in.primitives_per_contact(), (2 * K - 1) * J + 2) << J << "," << K;
      EXPECT_EQ(out.primitives_per_contact(), (2 * K - 1) * J + 2) << J << "," << K;
      EXPECT_EQ(static_cast<int>(in.sphere_points().size()), in.primitives_per_contact());
    }
}

TEST(ContactModel, Accessors) {
  const auto h = ContactModel::hard(rat(1, 2), 7);
  EXPECT_EQ(h.type(), ContactType::hard);
  EXPECT_EQ(h.linearisation(), Linearisation::inner);
  EXPECT_EQ(h.mu(), rat(1, 2));
  EXPECT_EQ(h.mu_torsion(), 0);
  EXPECT_EQ(h.edges(), 7);
  EXPECT_EQ(h.latitudes(), 0);
  EXPECT_EQ(h.outer_scale(), 1);  // inner: no growth
  const auto e = ContactModel::sfe(rat(3, 10), rat(1, 20), 6, 4, Linearisation::outer);
  EXPECT_EQ(e.type(), ContactType::sfe);
  EXPECT_EQ(e.linearisation(), Linearisation::outer);
  EXPECT_EQ(e.mu_torsion(), rat(1, 20));
  EXPECT_EQ(e.edges(), 6);
  EXPECT_EQ(e.latitudes(), 4);
  const auto w = h.with_mu(rat(1, 5));
  EXPECT_EQ(w.mu(), rat(1, 5));
  EXPECT_EQ(w.edges(), 7);
  EXPECT_EQ(w.sphere_points(), h.sphere_points());
  EXPECT_THROW(h.with_mu(0), InputError);
  EXPECT_THROW(h.with_mu(-1), InputError);
}

TEST(ContactModel, Frictionless) {
  for (Linearisation lin : {Linearisation::inner, Linearisation::outer}) {
    const auto f = ContactModel::frictionless(lin);
    EXPECT_EQ(f.type(), ContactType::frictionless);
    EXPECT_EQ(f.linearisation(), lin);
    EXPECT_EQ(f.mu(), 0);
    EXPECT_EQ(f.mu_torsion(), 0);
    EXPECT_EQ(f.primitives_per_contact(), 1);
    EXPECT_EQ(f.outer_scale(), 1);  // no cone: nothing to grow
    EXPECT_EQ(f.min_contacts_for_closure(), 7);
    EXPECT_EQ(f.with_linearisation(Linearisation::inner).primitives_per_contact(), 1);
    EXPECT_THROW(f.with_mu(rat(1, 2)), InputError);
  }
  const auto f = ContactModel::frictionless();
  EXPECT_EQ(f.force_only().type(), ContactType::frictionless);
  EXPECT_FALSE(f.force_only().torsion_dropped());
  EXPECT_EQ(ContactModel::hard(rat(1, 2), 4).min_contacts_for_closure(), 2);
}

TEST(ContactModel, NamesRoundTrip) {
  for (auto t : {ContactType::hard, ContactType::sfl, ContactType::sfe, ContactType::frictionless})
    EXPECT_EQ(parse_contact_type(to_string(t)), t);
  for (auto l : {Linearisation::inner, Linearisation::outer})
    EXPECT_EQ(parse_linearisation(to_string(l)), l);
  EXPECT_THROW(parse_contact_type("soft"), InputError);
  EXPECT_THROW(parse_linearisation("middle"), InputError);
}

TEST(ContactModel, RejectsNonPositiveFriction) {
  for (const Exact& bad : {Exact(0), Exact(-1), rat(-1, 1000000)}) {
    EXPECT_THROW(ContactModel::hard(bad, 8), InputError);
    EXPECT_THROW(ContactModel::sfl(bad, rat(1, 10), 8), InputError);
    EXPECT_THROW(ContactModel::sfe(bad, rat(1, 10), 8, 3), InputError);
    EXPECT_THROW(ContactModel::sfl(rat(1, 2), bad, 8), InputError);   // mu_l
    EXPECT_THROW(ContactModel::sfe(rat(1, 2), bad, 8, 3), InputError);  // mu_e
  }
}

TEST(ContactModel, RejectsTooFewEdgesOrLatitudes) {
  for (int m : {2, 1, 0, -3}) {
    EXPECT_THROW(ContactModel::hard(rat(1, 2), m), InputError) << m;
    EXPECT_THROW(ContactModel::hard(rat(1, 2), m, Linearisation::outer), InputError) << m;
    EXPECT_THROW(ContactModel::sfl(rat(1, 2), rat(1, 10), m), InputError) << m;
    EXPECT_THROW(ContactModel::sfe(rat(1, 2), rat(1, 10), m, 2), InputError) << "J=" << m;
  }
  for (int K : {0, -1})
    EXPECT_THROW(ContactModel::sfe(rat(1, 2), rat(1, 10), 8, K), InputError) << "K=" << K;
  // The smallest legal values work.
  EXPECT_NO_THROW(ContactModel::hard(rat(1, 2), 3));
  EXPECT_NO_THROW(ContactModel::sfe(rat(1, 2), rat(1, 10), 3, 1));
}

// ------------------------------------------------------------------ sphere points

TEST(ContactModel, SpherePointsExactlyOnUnitSphere) {
  std::vector<ContactModel> models;
  for (auto lin : {Linearisation::inner, Linearisation::outer}) {
    for (int m : {3, 4, 5, 6, 7, 8, 12, 16, 40, 101}) {
      models.push_back(ContactModel::hard(rat(1, 2), m, lin));
      models.push_back(ContactModel::sfl(rat(1, 2), rat(1, 7), m, lin));
    }
    for (int J : {3, 5, 8, 16})
      for (int K : {1, 2, 3, 4, 7}) models.push_back(ContactModel::sfe(rat(1, 3), rat(1, 9), J, K, lin));
  }
  for (const auto& model : models)
    for (const auto& p : model.sphere_points()) ASSERT_EQ(p[0] * p[0] + p[1] * p[1] + p[2] * p[2], 1);
}

TEST(ContactModel, HardAndSflPointsFollowEq1Angles) {
  for (int m : {3, 4, 5, 6, 8, 12, 17, 40}) {
    const auto h = ContactModel::hard(rat(1, 2), m);
    const auto s = ContactModel::sfl(rat(1, 2), rat(1, 10), m);
    for (int j = 0; j < m; ++j) {
      const double th = 2 * pi * j / m;
      const auto& p = h.sphere_points()[j];
      EXPECT_NEAR(to_double(p[0]), std::cos(th), 1e-15) << m << " " << j;
      EXPECT_NEAR(to_double(p[1]), std::sin(th), 1e-15) << m << " " << j;
      EXPECT_EQ(p[2], 0);
      EXPECT_EQ(s.sphere_points()[j], p);  // SFL: the same m cone edges first
    }
    // Multiples of pi/2 are hit exactly.
    if (m % 4 == 0) {
      EXPECT_EQ(h.sphere_points()[m / 4][0], 0);
      EXPECT_EQ(h.sphere_points()[m / 4][1], 1);
      EXPECT_EQ(h.sphere_points()[m / 2][0], -1);
    }
    EXPECT_EQ(h.sphere_points()[0][0], 1);
    // SFL: then the two torsion primitives (normal force, torsion +-mu_l; eq. 7).
    const auto& t1 = s.sphere_points()[m];
    const auto& t2 = s.sphere_points()[m + 1];
    EXPECT_TRUE(t1[0] == 0 && t1[1] == 0 && t2[0] == 0 && t2[1] == 0);
    EXPECT_TRUE((t1[2] == 1 && t2[2] == -1) || (t1[2] == -1 && t2[2] == 1));
  }
}

TEST(ContactModel, SfePointsFollowEq6) {
  for (int J : {3, 5, 8})
    for (int K : {1, 2, 3, 4}) {
      const auto e = ContactModel::sfe(rat(1, 2), rat(1, 10), J, K);
      const auto& pts = e.sphere_points();
      // Latitudes k = -(K-1)..K-1 each carry the J ring angles; then the two poles.
      std::size_t i = 0;
      for (int k = -(K - 1); k <= K - 1; ++k) {
        const double phi = pi * k / (2 * K);
        for (int j = 0; j < J; ++j, ++i) {
          const double th = 2 * pi * j / J;
          EXPECT_NEAR(to_double(pts[i][0]), std::cos(phi) * std::cos(th), 1e-15);
          EXPECT_NEAR(to_double(pts[i][1]), std::cos(phi) * std::sin(th), 1e-15);
          EXPECT_NEAR(to_double(pts[i][2]), std::sin(phi), 1e-15);
        }
      }
      ASSERT_EQ(i + 2, pts.size());
      int north = 0, south = 0;
      for (std::size_t t = i; t < pts.size(); ++t) {
        EXPECT_TRUE(pts[t][0] == 0 && pts[t][1] == 0);
        north += pts[t][2] == 1;
        south += pts[t][2] == -1;
      }
      EXPECT_EQ(north, 1);
      EXPECT_EQ(south, 1);
    }
}

// ------------------------------------------------------------------ outer scale

/// cos(pi/m) >= 1/L decided exactly for the m with a closed form of cos^2(pi/m):
/// m = 3: 1/4, 4: 1/2, 6: 3/4, 5: (3+sqrt5)/8, 8: (2+sqrt2)/4, 12: (2+sqrt3)/4.
/// Returns L^2 cos^2(pi/m) >= 1 decided without rounding.
bool covers_circumscribed(int m, const Exact& L) {
  const Exact L2 = L * L;
  auto root_at_least = [](const Exact& r, int d) {  // sqrt(d) >= r
    return sgn(r) <= 0 || r * r <= d;
  };
  switch (m) {
    case 3: return L2 >= 4;
    case 4: return L2 >= 2;
    case 6: return 3 * L2 >= 4;
    case 5: return root_at_least(8 / L2 - 3, 5);   // (3 + sqrt5)/8 >= 1/L^2
    case 8: return root_at_least(4 / L2 - 2, 2);   // (2 + sqrt2)/4 >= 1/L^2
    case 12: return root_at_least(4 / L2 - 2, 3);  // (2 + sqrt3)/4 >= 1/L^2
  }
  ADD_FAILURE() << "no closed form for m = " << m;
  return false;
}

TEST(ContactModelOuter, HardScaleIsTheCircumscribedPolygonExactly) {
  for (int m : {3, 4, 5, 6, 8, 12}) {
    const Exact L = ContactModel::hard(rat(1, 2), m, Linearisation::outer).outer_scale();
    EXPECT_TRUE(covers_circumscribed(m, L)) << "m = " << m << ", Lambda = " << to_string(L);
    EXPECT_NEAR(to_double(L), 1 / std::cos(pi / m), 1e-12) << m;
    // The same factor for SFL (its cone ring is the hard ring).
    EXPECT_EQ(ContactModel::sfl(rat(1, 2), rat(1, 10), m, Linearisation::outer).outer_scale(), L);
  }
}

TEST(ContactModelOuter, HardScaleCloseToSecant) {
  for (int m = 3; m <= 64; ++m) {
    const Exact L = ContactModel::hard(rat(7, 10), m, Linearisation::outer).outer_scale();
    const double sec = 1 / std::cos(pi / m);
    EXPECT_GE(to_double(L), sec * (1 - 1e-15)) << m;
    EXPECT_NEAR(to_double(L), sec, 1e-12) << m;
  }
}

TEST(ContactModelOuter, SfeScaleAtLeastOneAndModest) {
  for (int J : {3, 4, 6, 8, 12})
    for (int K : {1, 2, 3, 5}) {
      const Exact L = ContactModel::sfe(rat(1, 2), rat(1, 10), J, K, Linearisation::outer).outer_scale();
      EXPECT_GE(L, 1);
      // The equator ring alone has to reach the unit circle.
      EXPECT_GE(to_double(L), (1 / std::cos(pi / J)) * (1 - 1e-15)) << J << "," << K;
      // Not absurdly large: the meridian polygon's inradius is at least cos(pi/J) cos(pi/(4K)).
      EXPECT_LE(to_double(L), 1 / (std::cos(pi / J) * std::cos(pi / (4 * K))) * (1 + 1e-12))
          << J << "," << K;
    }
}

/// Points y in R^dim (dim <= 3) -> 6D hull of {(y_i, 0)} + origin + {+-e_k : k >= dim}.
ConvexHull<Exact> padded_hull(const std::vector<std::array<Exact, 3>>& pts, int dim) {
  std::vector<Wrench<Exact>> w;
  auto zero = [] {
    Wrench<Exact> z;
    for (auto& x : z) x = 0;
    return z;
  };
  w.push_back(zero());
  for (const auto& p : pts) {
    Wrench<Exact> x = zero();
    for (int i = 0; i < dim; ++i) x[i] = p[i];
    for (int i = dim; i < 3; ++i) EXPECT_EQ(p[i], 0);
    w.push_back(x);
  }
  for (int k = dim; k < 6; ++k)
    for (int s : {1, -1}) {
      Wrench<Exact> x = zero();
      x[k] = s;
      w.push_back(x);
    }
  return convex_hull<Exact>(w);
}

/// Exact: does conv(scale * sphere_points) contain the model's normalised ideal set?
bool outer_contains_ideal(const ContactModel& model, const Exact& scale) {
  const int dim = model.type() == ContactType::hard ? 2 : 3;
  std::vector<std::array<Exact, 3>> pts;
  for (const auto& p : model.sphere_points()) pts.push_back({scale * p[0], scale * p[1], scale * p[2]});
  const ConvexHull<Exact> hull = padded_hull(pts, dim);
  EXPECT_EQ(hull.affine_rank, 6);
  for (const auto& f : hull.facets) {
    const Exact& b = f.offset;
    if (sgn(b) < 0) return false;
    const Exact xy = f.normal[0] * f.normal[0] + f.normal[1] * f.normal[1];
    const Exact z = dim == 3 ? Exact(f.normal[2] * f.normal[2]) : Exact(0);
    const Exact b2 = b * b;
    switch (model.type()) {
      case ContactType::hard:
        if (xy > b2) return false;
        break;
      case ContactType::sfl:  // support max(|a_xy|, |a_z|)
        if (xy > b2 || z > b2) return false;
        break;
      case ContactType::sfe:  // support |a|
        if (xy + z > b2) return false;
        break;
      case ContactType::frictionless:  // no tangential section
        break;
    }
  }
  return true;
}

TEST(ContactModelOuter, ScaledPrimitivesContainNormalisedIdealSetExactly) {
  std::vector<ContactModel> models;
  for (int m : {3, 4, 5, 8, 13}) {
    models.push_back(ContactModel::hard(rat(1, 2), m, Linearisation::outer));
    models.push_back(ContactModel::sfl(rat(1, 2), rat(1, 5), m, Linearisation::outer));
  }
  for (int J : {3, 4, 7})
    for (int K : {1, 2, 3}) models.push_back(ContactModel::sfe(rat(1, 2), rat(1, 5), J, K, Linearisation::outer));
  for (const auto& model : models) {
    SCOPED_TRACE(to_string(model.type()) + " m/J=" + std::to_string(model.edges()) +
                 " K=" + std::to_string(model.latitudes()));
    EXPECT_TRUE(outer_contains_ideal(model, model.outer_scale()));
    // Control (the check can fail): without the growth factor the inscribed polytope misses
    // part of the ideal set, and slightly less growth than 1/cos(pi/m) misses it as well.
    EXPECT_FALSE(outer_contains_ideal(model, Exact(1)));
    const Exact less = model.outer_scale() * (1 - Exact(1) / 1000000);
    EXPECT_FALSE(outer_contains_ideal(model, less));
  }
}

}  // namespace
}  // namespace certgrasp
