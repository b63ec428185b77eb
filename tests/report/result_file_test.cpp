// Reading RESULT.json back: write -> read -> write is byte-identical, every field read equals the
// field written, and malformed documents are refused with the path and the field.
#include "certgrasp/report/result_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp::report {
namespace {

namespace fs = std::filesystem;

const std::string kBox = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";

/// A RESULT.json as `certgrasp icr` writes it (normal uncertainty: three region families).
Json icr_document() {
  const GraspObject object = GraspObject::from_mesh(read_mesh(kBox));
  IcrSettings s{ContactModel::hard(Exact(1, 2), 8, Linearisation::inner), {2140, 2212, 2408, 2646},
                Exact(1, 2), std::nullopt, InclusionRule::primitive, {}};
  s.uncertainty.theta_degrees = 2;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(object, s);
  Json j;
  j["command"] = "icr";
  j["mesh"] = kBox;
  Json settings = {{"model", "hard"}, {"mu", "1/2"}, {"points", "faces"}};
  settings.update(icr_settings_json(s));
  j["settings"] = settings;
  j["contacts"] = s.contacts;
  j.update(icr_result_json(object, s, r, {}));
  return j;
}

const Json& document() {
  static const Json doc = icr_document();
  return doc;
}

TEST(ResultFile, RoundTripIsByteIdenticalAndKeepsEveryField) {
  const ResultFile once = parse_result_file(document(), "r.json");
  const std::string written = to_json(once).dump(2);
  const std::string again = to_json(parse_result_file(Json::parse(written), "r.json")).dump(2);
  EXPECT_EQ(written, again);
  const Json w = Json::parse(written);
  for (const auto& [key, value] : w.items()) EXPECT_EQ(value, document()[key]) << key;
  EXPECT_TRUE(once.nominal_regions && once.maximal_regions);
  EXPECT_EQ(once.regions_named("maximal"), document()["maximal_regions"].get<std::vector<std::vector<int>>>());
}

TEST(ResultFile, GraspDocumentGivesTheBestGrasp) {
  const Json doc = {{"command", "grasp"}, {"mesh", "m.off"}, {"grasps", {{{"contacts", {3, 1, 2}}, {"quality", 0.5}}}}};
  const ResultFile r = parse_result_file(doc, "g.json");
  EXPECT_EQ(r.contacts, (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(to_json(parse_result_file(to_json(r), "g.json")).dump(), to_json(r).dump());
  EXPECT_THROW(r.regions_named("certified"), InputError);
}

TEST(ResultFile, RegionFamilies) {
  Json doc = {{"command", "icr"}, {"contacts", {0, 1}}, {"regions", {{0}, {1, 2}}}};
  const ResultFile r = parse_result_file(doc, "r.json");
  EXPECT_EQ(&r.regions_named("nominal"), &r.regions);  // no uncertainty: nominal = certified
  EXPECT_THROW(r.regions_named("maximal"), InputError);
  EXPECT_THROW(r.regions_named("optimistic"), InputError);
  doc.erase("command");  // older files: a document with regions is an icr result
  EXPECT_EQ(parse_result_file(doc, "r.json").command, "icr");
}

/// The reader refuses `doc` with a FileError naming path and `field`.
void expect_refused(const Json& doc, const std::string& field) {
  try {
    parse_result_file(doc, "bad.json");
    ADD_FAILURE() << "accepted " << doc.dump();
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), "bad.json");
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ResultFile, MalformedFieldsAreRefused) {
  auto with = [](const char* key, Json value) {
    Json d = document();
    d[key] = std::move(value);
    return d;
  };
  expect_refused(Json::array(), "not a JSON object");
  expect_refused(with("command", "quality"), "certgrasp icr");
  expect_refused(with("command", 3), "command");
  expect_refused(with("mesh", 7), "mesh");
  expect_refused(with("settings", "x"), "settings");
  expect_refused(with("center", {"0", 1, "0"}), "center");
  expect_refused(with("num_points", "many"), "num_points");
  expect_refused(with("contacts", "0,1"), "contacts");
  expect_refused(with("contacts", {0, 1.5}), "contacts");
  expect_refused(with("q_s", "big"), "q_s");
  expect_refused(with("regions_kind", 1), "regions_kind");
  expect_refused(with("certified", "yes"), "certified");
  expect_refused(with("regions", {{0}, {"x"}}), "regions[1]");
  expect_refused(with("maximal_regions", 5), "maximal_regions");
  Json no_regions = document();
  no_regions.erase("regions");
  expect_refused(no_regions, "regions");
  expect_refused({{"command", "grasp"}, {"grasps", Json::array()}}, "no grasp");
  expect_refused({{"command", "grasp"}, {"grasps", {{{"contacts", "1"}}}}}, "grasps[0].contacts");
}

using ResultFileOnDisk = test_support::TempDirTest;

TEST_F(ResultFileOnDisk, UnreadableOrNotJson) {
  EXPECT_THROW(read_result_file(path("missing.json")), FileError);
  const std::string p = write("garbage.json", "{\"command\": ");
  try {
    read_result_file(p);
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), p);
    EXPECT_NE(std::string(e.what()).find("not a JSON file"), std::string::npos);
  }
}

TEST_F(ResultFileOnDisk, ObjectIsRebuiltAsComputedAndChecked) {
  const std::string p = write("r.json", document().dump(2));
  const ResultFile r = read_result_file(p);
  const GraspObject object = r.object();
  EXPECT_EQ(static_cast<long>(object.num_points()), *r.num_points);
  EXPECT_EQ(object.center(), *r.center);

  // A relative object path is found beside the result file.
  fs::copy_file(kBox, path("box.off"));
  Json relative = document();
  relative["mesh"] = "box.off";
  EXPECT_EQ(read_result_file(write("rel.json", relative.dump())).resolved_object_path(), path("box.off"));

  Json wrong_size = document();
  wrong_size["num_points"] = 5;
  EXPECT_THROW(read_result_file(write("n.json", wrong_size.dump())).object(), InputError);
  Json outside = document();
  outside["regions"][0].push_back(*r.num_points);
  EXPECT_THROW(read_result_file(write("o.json", outside.dump())).object(), FileError);
  Json no_path = document();
  no_path.erase("mesh");
  EXPECT_THROW(read_result_file(write("p.json", no_path.dump())).resolved_object_path(), FileError);
}

}  // namespace
}  // namespace certgrasp::report
