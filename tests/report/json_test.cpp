// The JSON documents of results: every exact field parses back to the exact value of the result
// it came from, and the closed forms where one exists (cross-polytope: Q^2 = 1/6).
#include "certgrasp/report/json.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp::report {
namespace {

/// The 12 wrenches +-e_i of R^6: the cross-polytope, whose facets x . s = 1 (s in {-1, 1}^6) lie
/// at distance 1 / sqrt(6) from the origin, so Q^2 = 1/6.
WrenchSet<Exact> cross_polytope() {
  WrenchSet<Exact> w;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> x;
      for (int k = 0; k < 6; ++k) x[k] = 0;
      x[i] = s;
      w.add(x, 0);
    }
  return w;
}

TEST(ReportJson, ClosureFieldsAreTheResultsFields) {
  ClosureResult<Exact> r;
  r.status = ClosureStatus::interior;
  r.rank = 6;
  r.quality_squared = Exact(1, 6);
  r.quality = 0.4;
  r.num_facets = 64;
  const Json j = closure_json(r);
  EXPECT_EQ(j.dump(), R"({"status":"interior","force_closure":true,"rank":6,"quality":0.4,"quality_squared":"1/6","facets":64})");
  ClosureResult<Float> f;
  EXPECT_FALSE(closure_json(f).contains("quality_squared"));  // a double has no exact square
  EXPECT_EQ(closure_json(f)["status"], "degenerate");
}

TEST(ReportJson, ForceClosureFollowsTheCertifiesRule) {
  // docs/design.md section 6: inner interior proves closure, outer non-interior proves its absence.
  EXPECT_EQ(force_closure_json(ClosureStatus::interior, Linearisation::inner), Json(true));
  EXPECT_EQ(force_closure_json(ClosureStatus::boundary, Linearisation::inner), Json(nullptr));
  EXPECT_EQ(force_closure_json(ClosureStatus::interior, Linearisation::outer), Json(nullptr));
  EXPECT_EQ(force_closure_json(ClosureStatus::outside, Linearisation::outer), Json(false));
  EXPECT_EQ(force_closure_json(ClosureStatus::interior, std::nullopt), Json(true));
  EXPECT_EQ(force_closure_json(ClosureStatus::degenerate, std::nullopt), Json(false));
}

TEST(ReportJson, FilterReasonOnlyWhenAHullFellBack) {
  FilterStats s;
  s.filtered = 5;
  EXPECT_FALSE(filter_json(s).contains("hull_fallback_reason"));
  s.hull_fallback_reason = "degenerate";
  EXPECT_EQ(filter_json(s)["hull_fallback_reason"], "degenerate");
  EXPECT_EQ(filter_json(s)["filtered_decisions"], 5);
}

TEST(ReportJson, WrenchSetQualityOfTheCrossPolytope) {
  for (Arithmetic a : {Arithmetic::filtered, Arithmetic::exact, Arithmetic::floating}) {
    const WrenchSetQuality q = wrench_set_quality(cross_polytope(), a);
    const Json j = wrench_set_quality_json(q);
    EXPECT_EQ(j["wrenches"], 12);
    EXPECT_EQ(j["status"], "interior");
    EXPECT_EQ(j["force_closure"], true);
    EXPECT_EQ(j["facets"], 64);
    EXPECT_NEAR(j["quality"].get<double>(), 1 / std::sqrt(6.0), 1e-12);
    EXPECT_EQ(j.contains("filter"), a == Arithmetic::filtered);
    // The 64 simplicial facets are proved in interval form; all 64 tie at Q, so all get planes.
    if (a == Arithmetic::filtered) EXPECT_EQ(j["filter"]["interval_facets"], 64);
    if (is_certified(a)) {
      EXPECT_EQ(j["quality_squared"], "1/6");
      EXPECT_EQ(j["certifies"], "force_closure");
    } else {
      EXPECT_EQ(j["certifies"], "nothing");
    }
  }
}

TEST(ReportJson, CrossCheckOfTheCrossPolytopeAgrees) {
  const Json j = cross_check_json(cross_check(cross_polytope().wrenches));
  EXPECT_EQ(j["agree"], true);
  EXPECT_EQ(j["exact"]["quality_squared"], "1/6");
  EXPECT_EQ(j["float"]["status"], "interior");
  EXPECT_TRUE(j["disagreements"].empty());
}

class ReportIcr : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    object_ = new GraspObject(GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off")));
    settings_ = new IcrSettings{ContactModel::hard(Exact(1, 2), 8, Linearisation::inner), {2140, 2212, 2408, 2646},
                                Exact(1, 2), std::nullopt, InclusionRule::primitive, {}};
    settings_->uncertainty.kappa = Exact(5, 4);
    result_ = new IcrResult<Exact>(independent_contact_regions<Exact>(*object_, *settings_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete settings_;
    delete object_;
  }
  static GraspObject* object_;
  static IcrSettings* settings_;
  static IcrResult<Exact>* result_;
};
GraspObject* ReportIcr::object_ = nullptr;
IcrSettings* ReportIcr::settings_ = nullptr;
IcrResult<Exact>* ReportIcr::result_ = nullptr;

std::vector<std::vector<int>> lists(const Json& j) { return j.get<std::vector<std::vector<int>>>(); }

TEST_F(ReportIcr, ResultFieldsParseBackToTheResult) {
  const IcrResult<Exact>& r = *result_;
  const Json j = icr_result_json(*object_, *settings_, r, {0.5, 1.5});
  EXPECT_EQ(j["num_points"], object_->num_points());
  EXPECT_EQ(parse_rational(j["q_s_squared"].get<std::string>(), "q_s"), r.qs_squared);
  EXPECT_EQ(parse_rational(j["q_r_squared"].get<std::string>(), "q_r"), r.qr_squared);
  EXPECT_EQ(parse_rational(j["mu_min"].get<std::string>(), "mu_min"), Exact(2, 5));  // mu / kappa
  ASSERT_TRUE(r.minimal);
  EXPECT_EQ(j["regions_kind"], "minimal");
  EXPECT_EQ(lists(j["regions"]), r.minimal->regions);
  EXPECT_EQ(lists(j["nominal_regions"]), r.nominal.regions);
  EXPECT_FALSE(j.contains("maximal_regions"));  // friction uncertainty only
  for (std::size_t i = 0; i < r.minimal->regions.size(); ++i)
    EXPECT_EQ(j["region_sizes"][i], r.minimal->regions[i].size());
  ASSERT_EQ(j["region_sets"].size(), 2u);
  EXPECT_EQ(j["region_sets"][1]["kind"], "minimal");
  EXPECT_EQ(j["timings"]["setup_seconds"], 0.5);
  EXPECT_EQ(j["timings"]["total_seconds"], 1.5);
  // Every zone hyperplane is the exact facet of the search zones.
  const SearchZones<Exact>& z = *r.minimal->zones;
  ASSERT_EQ(j["zones"].size(), z.contacts.size());
  for (std::size_t c = 0; c < z.contacts.size(); ++c) {
    ASSERT_EQ(j["zones"][c]["facets"].size(), z.contacts[c].facets.size());
    for (std::size_t k = 0; k < z.contacts[c].facets.size(); ++k) {
      const auto& f = z.facets[z.contacts[c].facets[k]];
      const Json& jf = j["zones"][c]["facets"][k];
      for (int i = 0; i < 6; ++i) EXPECT_EQ(parse_rational(jf["normal"][i].get<std::string>(), "n"), f.normal[i]);
      EXPECT_EQ(parse_rational(jf["offset"].get<std::string>(), "b"), f.offset);
    }
  }
}

TEST_F(ReportIcr, SettingsNameTheComputation) {
  const Json j = icr_settings_json(*settings_);
  EXPECT_EQ(j.dump(), R"({"rule":"primitive","alpha":"1/2","kappa":"5/4","normal_uncertainty_degrees":"0",)"
                      R"("position_uncertainty":"0","arith":"filtered"})");
}

}  // namespace
}  // namespace certgrasp::report
