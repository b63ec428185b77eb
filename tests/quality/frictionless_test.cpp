// Frictionless contacts (docs/design.md section 2.3, P2.4, P2.5): force closure of grasps of
// seven contacts decided by the library (filtered, exact, inner, outer, sandwich) against the
// brute-force oracle (tests/oracle/brute_force_hull.hpp) run on wrenches built here from the
// exact normals N without normalisation, (N, (p - c) x N / rho): by P2.4 force closure does not
// depend on the length of each wrench, so the oracle's status on these must be the library's
// status and its certificate, both ways. Also: a 7-vector property (rank 6 and a null vector of
// one strict sign iff force closure), and fewer than seven contacts (degenerate, certified not
// force closure with the reason; synthesis and ICRs refuse).

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/hull_checks.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;
using test_support::from_oracle;

/// Seven contacts on the 2 x 1 x 0.5 box: the faces nearest to these surface points. The first
/// two sets are force closure by a hand search on the ideal box (the oracle decides for the mesh).
const std::vector<std::vector<std::array<double, 3>>> kBoxSets = {
    {{1.0, -0.25, -0.125}, {-1.0, -0.375, 0.125}, {-0.75, 0.5, -0.125}, {-0.5, -0.5, -0.0625},
     {-0.5, -0.375, 0.25}, {0.25, 0.375, -0.25}, {0.5, 0.5, 0.0625}},
    {{1.0, -0.375, 0.0625}, {-1.0, 0.25, -0.0625}, {-0.75, 0.5, 0.125}, {0.75, -0.5, -0.0625},
     {0.75, -0.125, 0.25}, {0.25, -0.125, -0.25}, {0.75, -0.5, 0.1875}},
    // all forces along x: rank of the wrenches at most 3
    {{1.0, 0.1, 0.1}, {1.0, -0.3, 0.2}, {1.0, 0.4, -0.2}, {-1.0, 0.2, 0.1}, {-1.0, -0.1, -0.2},
     {-1.0, 0.3, 0.15}, {1.0, -0.2, -0.1}},
    // no contact on the top face: nothing pushes down
    {{1.0, -0.25, -0.125}, {-1.0, -0.375, 0.125}, {-0.75, 0.5, -0.125}, {-0.5, -0.5, -0.0625},
     {0.5, -0.375, -0.25}, {0.25, 0.375, -0.25}, {0.5, 0.5, 0.0625}},
};

/// (N, (p - c) x N / rho) for each contact, with the exact (unnormalised) normal N.
std::vector<Wrench<Exact>> unnormalised_wrenches(const GraspObject& object, const std::vector<int>& grasp) {
  const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
  std::vector<Wrench<Exact>> out;
  for (const auto& c : object.contacts<Exact>(grasp)) {
    const Vec3<Exact> r = c.point - frame.center;
    const Vec3<Exact>& N = c.normal;
    const Vec3<Exact> t{r[1] * N[2] - r[2] * N[1], r[2] * N[0] - r[0] * N[2], r[0] * N[1] - r[1] * N[0]};
    out.push_back({N[0], N[1], N[2], t[0] / frame.rho, t[1] / frame.rho, t[2] / frame.rho});
  }
  return out;
}

/// Seven vectors in R^6 positively span R^6 iff they have rank 6 and the (one-dimensional) null
/// space of the 6 x 7 matrix is spanned by a vector with all entries of one strict sign.
/// Returns nullopt when the rank is below 6.
std::optional<bool> seven_vectors_span_positively(const std::vector<Wrench<Exact>>& v) {
  std::vector<std::array<Exact, 7>> m(6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 7; ++j) m[i][j] = v[j][i];
  std::vector<int> pivot_col;
  int row = 0;
  for (int col = 0; col < 7 && row < 6; ++col) {
    int p = row;
    while (p < 6 && sgn(m[p][col]) == 0) ++p;
    if (p == 6) continue;
    std::swap(m[p], m[row]);
    const Exact d = m[row][col];
    for (auto& x : m[row]) x /= d;
    for (int i = 0; i < 6; ++i) {
      if (i == row || sgn(m[i][col]) == 0) continue;
      const Exact f = m[i][col];
      for (int j = 0; j < 7; ++j) m[i][j] -= f * m[row][j];
    }
    pivot_col.push_back(col);
    ++row;
  }
  if (row < 6) return std::nullopt;
  int free_col = 0;
  while (std::find(pivot_col.begin(), pivot_col.end(), free_col) != pivot_col.end()) ++free_col;
  std::array<Exact, 7> x;
  x[free_col] = 1;
  for (int i = 0; i < 6; ++i) x[pivot_col[i]] = -m[i][free_col];
  bool pos = true, neg = true;
  for (const auto& e : x) {
    pos = pos && sgn(e) > 0;
    neg = neg && sgn(e) < 0;
  }
  return pos || neg;
}

GraspQuality quality(const GraspObject& object, const std::vector<int>& grasp, QualityLinearisation lin,
                     Arithmetic mode) {
  GraspQualitySettings s{.model = ContactModel::frictionless(), .linearisation = lin, .arithmetic = mode};
  return grasp_quality(object, grasp, s);
}

/// Every way of computing the grasp's quality against the oracle; returns the oracle's answer.
bool check_against_oracle(const GraspObject& object, const std::vector<int>& grasp) {
  const std::vector<Wrench<Exact>> v = unnormalised_wrenches(object, grasp);
  const bool interior = oracle::oracle_status(v) == oracle::Status::interior;
  const std::optional<bool> spans = seven_vectors_span_positively(v);
  EXPECT_EQ(spans.value_or(false), interior) << "the oracle and the null-vector property disagree";
  // The library's own wrenches (length h <= 1 or >= 1) against the oracle: the same Q^2.
  const WrenchSet<Exact> inner = primitive_wrenches(object.contacts<Exact>(grasp), ContactModel::frictionless(),
                                                    object.torque_frame<Exact>());
  const Exact q2 = oracle::oracle_quality_squared(inner.wrenches);
  const oracle::Status inner_status = oracle::oracle_status(inner.wrenches);
  for (Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact}) {
    for (QualityLinearisation lin :
         {QualityLinearisation::inner, QualityLinearisation::outer, QualityLinearisation::sandwich}) {
      SCOPED_TRACE(to_string(mode) + " " + to_string(lin));
      const GraspQuality g = quality(object, grasp, lin, mode);
      EXPECT_EQ(g.certifies, interior ? Certifies::force_closure : Certifies::not_force_closure);
      if (g.inner) {
        EXPECT_EQ(g.inner->exact.status == ClosureStatus::interior, interior);
        EXPECT_EQ(g.inner->exact.status, from_oracle(inner_status));
        EXPECT_EQ(g.inner->exact.quality_squared, q2);
      }
      if (g.outer) EXPECT_EQ(g.outer->exact.status == ClosureStatus::interior, interior);
      if (lin == QualityLinearisation::sandwich) {
        EXPECT_LE(*g.quality_lower_squared, *g.quality_upper_squared);
        // The two lengths differ by the directed rounding of 1/|N| only.
        if (interior) EXPECT_NEAR(g.quality_lower / g.quality_upper, 1.0, 1e-14);
      }
    }
  }
  return interior;
}

TEST(FrictionlessClosure, SevenContactsOnTheBoxAgreeWithTheOracle) {
  int closure = 0, not_closure = 0;
  for (const auto& targets : kBoxSets) {
    std::vector<int> grasp;
    for (const auto& t : targets) grasp.push_back(nearest_point(box(), t));
    ASSERT_EQ(std::set<int>(grasp.begin(), grasp.end()).size(), 7u);
    (check_against_oracle(box(), grasp) ? closure : not_closure)++;
  }
  EXPECT_EQ(closure, 2);
  EXPECT_EQ(not_closure, 2);
}

// Seven-contact grasps on a curved object (normals not axis-aligned, so inner and outer lengths
// differ): random ones (fixed seed; mostly not force closure) and the synthesized ones with their
// single-contact neighbour moves (mostly force closure).
TEST(FrictionlessClosure, SevenContactGraspsOnTheEllipsoidAgreeWithTheOracle) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<int>> grasps;
  while (grasps.size() < 10) {
    std::vector<int> grasp;
    for (int i = 0; i < 7; ++i) grasp.push_back(extreme_point(ellipsoid(), {g(rng), g(rng), g(rng)}));
    if (std::set<int>(grasp.begin(), grasp.end()).size() == 7) grasps.push_back(grasp);
  }
  SynthesisSettings s{.model = ContactModel::frictionless(), .fingers = 7, .restarts = 16, .best = 2};
  for (const auto& found : synthesize(ellipsoid(), s).grasps) {
    grasps.push_back(found.contacts);
    for (int i = 0; i < 7; i += 3) {
      std::vector<int> moved = found.contacts;
      moved[i] = ellipsoid().neighbours(moved[i]).front();
      if (std::set<int>(moved.begin(), moved.end()).size() == 7) grasps.push_back(moved);
    }
  }
  int closure = 0;
  for (const auto& grasp : grasps) closure += check_against_oracle(ellipsoid(), grasp) ? 1 : 0;
  EXPECT_GE(closure, 2);
  EXPECT_LT(closure, static_cast<int>(grasps.size()));
}

TEST(FrictionlessClosure, FewerThanSevenContactsAreCertifiedNotForceClosureWithTheReason) {
  std::vector<int> grasp;
  for (const auto& t : kBoxSets[0]) grasp.push_back(nearest_point(box(), t));
  for (std::size_t drop = 0; drop < grasp.size(); ++drop) {
    std::vector<int> six = grasp;
    six.erase(six.begin() + static_cast<long>(drop));
    // P2.5: six vectors never span R^6 positively; the oracle sees rank <= 5.
    EXPECT_LE(oracle::oracle_affine_rank(unnormalised_wrenches(box(), six)), 5);
    const GraspQuality q = quality(box(), six, QualityLinearisation::inner, Arithmetic::filtered);
    EXPECT_EQ(q.inner->exact.status, ClosureStatus::degenerate);
    EXPECT_EQ(q.certifies, Certifies::not_force_closure);
    EXPECT_NE(q.note.find("at least 7"), std::string::npos) << q.note;
  }
  EXPECT_TRUE(quality(box(), grasp, QualityLinearisation::inner, Arithmetic::filtered).note.empty());
  // Synthesis and ICRs name the reason instead of searching in vain.
  SynthesisSettings s{.model = ContactModel::frictionless(), .fingers = 6};
  try {
    synthesize(box(), s);
    ADD_FAILURE() << "six frictionless fingers were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "fingers");
    EXPECT_NE(std::string(e.what()).find("at least 7"), std::string::npos) << e.what();
  }
  IcrSettings icr{.model = ContactModel::frictionless(), .contacts = {grasp.begin(), grasp.end() - 1},
                  .alpha = rat(1, 2)};
  try {
    independent_contact_regions<Exact>(box(), icr);
    ADD_FAILURE() << "six frictionless contacts were accepted as a start";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace certgrasp
