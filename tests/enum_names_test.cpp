// Tests of include/certgrasp/enum_names.hpp: every name table of the library round-trips, names
// each enumerator exactly once, and parse errors carry the field, the offending text and the
// allowed names, worded as the messages the CLI and the Python module have always shown (written
// out here, not generated from the tables).

#include "certgrasp/enum_names.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/icr/search_zones.hpp"
#include "certgrasp/mesh/contact_points.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

namespace certgrasp {
namespace {

/// The table of E names the enumerators 0 .. n-1 (all the library's enumerations are numbered
/// from 0 without gaps) once each, with distinct non-empty names, and parse_enum inverts to_string.
template <class E>
void expect_complete_table(std::size_t enumerators) {
  const auto& names = EnumNames<E>::names;
  EXPECT_EQ(names.size(), enumerators);
  std::set<int> values;
  std::set<std::string_view> texts;
  for (const auto& entry : names) {
    values.insert(static_cast<int>(entry.value));
    texts.insert(entry.name);
    EXPECT_FALSE(entry.name.empty());
    EXPECT_EQ(to_string(entry.value), entry.name);
    EXPECT_EQ(parse_enum<E>(entry.name), entry.value);
  }
  EXPECT_EQ(values.size(), enumerators);
  EXPECT_EQ(texts.size(), enumerators);
  if (!values.empty()) {
    EXPECT_EQ(*values.begin(), 0);
    EXPECT_EQ(*values.rbegin(), static_cast<int>(enumerators) - 1);
  }
  EXPECT_EQ(to_string(static_cast<E>(enumerators)), "?");
}

/// parse_enum<E>(text) throws InputError with this field, value and message.
template <class E>
void expect_refused(const std::string& text, const std::string& field, const std::string& message) {
  try {
    parse_enum<E>(text);
    ADD_FAILURE() << "accepted '" << text << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(e.value(), text);
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(EnumNames, EveryTableIsComplete) {
  expect_complete_table<Arithmetic>(3);
  expect_complete_table<ContactType>(4);
  expect_complete_table<Linearisation>(2);
  expect_complete_table<QualityLinearisation>(3);
  expect_complete_table<ClosureStatus>(4);
  expect_complete_table<Certifies>(3);
  expect_complete_table<InclusionRule>(3);
  expect_complete_table<PointKind>(3);
  expect_complete_table<CloudNormals>(2);
  expect_complete_table<SynthesisObjective>(3);
}

TEST(EnumNames, TheNamesOfResultsAndSettings) {
  EXPECT_EQ(to_string(Arithmetic::floating), "float");
  EXPECT_EQ(to_string(ContactType::sfe), "sfe");
  EXPECT_EQ(to_string(ContactType::frictionless), "frictionless");
  EXPECT_EQ(to_string(Linearisation::outer), "outer");
  EXPECT_EQ(to_string(QualityLinearisation::sandwich), "sandwich");
  EXPECT_EQ(to_string(ClosureStatus::degenerate), "degenerate");
  EXPECT_EQ(to_string(Certifies::not_force_closure), "not_force_closure");
  EXPECT_EQ(to_string(InclusionRule::paper), "paper");
  EXPECT_EQ(to_string(PointKind::vertices), "vertices");
  EXPECT_EQ(to_string(CloudNormals::inward), "inward");
}

TEST(EnumNames, ParseErrorsNameTheFieldAndTheAllowedValues) {
  expect_refused<Arithmetic>("double", "arith", "arith: expected 'exact', 'filtered' or 'float' (got 'double')");
  expect_refused<ContactType>("soft", "model", "model: expected 'hard', 'sfl', 'sfe' or 'frictionless' (got 'soft')");
  expect_refused<Linearisation>("sandwich", "linearisation",
                                "linearisation: expected 'inner' or 'outer' (got 'sandwich')");
  expect_refused<QualityLinearisation>("both", "linearisation",
                                       "linearisation: expected 'inner', 'outer' or 'sandwich' (got 'both')");
  expect_refused<InclusionRule>("Paper", "rule", "rule: expected 'primitive', 'paper' or 'lp' (got 'Paper')");
  expect_refused<PointKind>("edges", "points", "points: expected 'faces' or 'vertices' (or 'cloud') (got 'edges')");
  expect_refused<CloudNormals>("in", "cloud-normals", "cloud-normals: expected 'inward' or 'outward' (got 'in')");
  // An empty text is refused too (InputError then omits the "(got ...)" part).
  expect_refused<Arithmetic>("", "arith", "arith: expected 'exact', 'filtered' or 'float'");
}

TEST(EnumNames, TheNamedParsersAreTheGenericOne) {
  EXPECT_EQ(parse_arithmetic("filtered"), Arithmetic::filtered);
  EXPECT_EQ(parse_contact_type("sfl"), ContactType::sfl);
  EXPECT_EQ(parse_linearisation("inner"), Linearisation::inner);
  EXPECT_EQ(parse_quality_linearisation("outer"), QualityLinearisation::outer);
  EXPECT_EQ(parse_inclusion_rule("primitive"), InclusionRule::primitive);
  EXPECT_EQ(parse_point_kind("cloud"), PointKind::cloud);
  EXPECT_EQ(parse_cloud_normals("outward"), CloudNormals::outward);
  // Another field name for the same table.
  try {
    parse_enum<Arithmetic>("fast", "certification");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "certification");
  }
}

}  // namespace
}  // namespace certgrasp
