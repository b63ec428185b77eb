#include "certgrasp/report/result_file.hpp"

#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"

namespace certgrasp::report {

namespace {

namespace fs = std::filesystem;

std::vector<int> int_list(const Json& j, const std::string& file, const std::string& what) {
  if (!j.is_array()) throw FileError(file, 0, what + " is not a list of point indices");
  std::vector<int> out;
  for (const auto& v : j) {
    if (!v.is_number_integer()) throw FileError(file, 0, what + " holds a value that is not an integer");
    // get<int> would wrap 4294967304 to 8: an index outside int is no point of any object.
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > INT_MAX
                               : v.get<std::int64_t>() < INT_MIN || v.get<std::int64_t>() > INT_MAX)
      throw FileError(file, 0, what + " holds " + v.dump() + ", which is no point index");
    out.push_back(v.get<int>());
  }
  return out;
}

std::vector<std::vector<int>> region_lists(const Json& r, const std::string& key, const std::string& file) {
  if (!r[key].is_array()) throw FileError(file, 0, key + " is not a list");
  std::vector<std::vector<int>> out;
  for (std::size_t i = 0; i < r[key].size(); ++i)
    out.push_back(int_list(r[key][i], file, key + "[" + std::to_string(i) + "]"));
  return out;
}

std::optional<double> optional_number(const Json& r, const char* key, const std::string& file) {
  if (!r.contains(key)) return std::nullopt;
  if (!r[key].is_number()) throw FileError(file, 0, std::string(key) + " is not a number");
  return r[key].get<double>();
}

std::string setting(const Json& settings, const char* key, const char* fallback, const std::string& file) {
  if (!settings.contains(key)) return fallback;
  if (!settings[key].is_string()) throw FileError(file, 0, std::string("settings.") + key + " is not a string");
  return settings[key].get<std::string>();
}

}  // namespace

ResultFile parse_result_file(const Json& r, const std::string& path) {
  if (!r.is_object()) throw FileError(path, 0, "not a JSON object");
  ResultFile out;
  out.path = path;
  if (r.contains("command") && !r["command"].is_string()) throw FileError(path, 0, "command is not a string");
  out.command = r.value("command", std::string(r.contains("regions") ? "icr" : ""));
  if (out.command != "icr" && out.command != "grasp")
    throw FileError(path, 0, "not a result of `certgrasp icr` or `certgrasp grasp --json`");
  out.cloud = !r.contains("mesh") && r.contains("cloud");
  const char* key = out.cloud ? "cloud" : "mesh";
  if (r.contains(key)) {
    if (!r[key].is_string()) throw FileError(path, 0, std::string(key) + " is not a path");
    out.object_path = r[key].get<std::string>();
  }
  if (r.contains("settings")) {
    if (!r["settings"].is_object()) throw FileError(path, 0, "settings is not an object");
    out.settings = r["settings"];
  }
  if (r.contains("center")) {
    if (!r["center"].is_array() || r["center"].size() != 3)
      throw FileError(path, 0, "center is not three exact numbers");
    Vec3<Exact> c;
    for (int k = 0; k < 3; ++k) {
      if (!r["center"][k].is_string()) throw FileError(path, 0, "center is not three exact numbers");
      c[k] = parse_rational(r["center"][k].get<std::string>(), "center");
    }
    out.center = c;
  }
  if (r.contains("num_points")) {
    // (beyond INT64_MAX, get<int64_t> is negative)
    if (!r["num_points"].is_number_integer() || r["num_points"].get<std::int64_t>() < 0)
      throw FileError(path, 0, "num_points is not a number of points");
    out.num_points = r["num_points"].get<long>();
  }
  if (out.command == "grasp") {
    if (!r.contains("grasps") || !r["grasps"].is_array() || r["grasps"].empty())
      throw FileError(path, 0, "holds no grasp");
    if (!r["grasps"][0].is_object()) throw FileError(path, 0, "grasps[0] is not an object");
    out.best_grasp = r["grasps"][0];
    out.contacts = int_list(r["grasps"][0].value("contacts", Json()), path, "grasps[0].contacts");
    return out;
  }
  out.contacts = int_list(r.value("contacts", Json()), path, "contacts");
  out.q_s = optional_number(r, "q_s", path);
  out.q_r = optional_number(r, "q_r", path);
  if (r.contains("regions_kind")) {
    if (!r["regions_kind"].is_string()) throw FileError(path, 0, "regions_kind is not a string");
    out.regions_kind = r["regions_kind"].get<std::string>();
  }
  if (r.contains("certified")) {
    if (!r["certified"].is_boolean()) throw FileError(path, 0, "certified is not true or false");
    out.certified = r["certified"].get<bool>();
  }
  if (!r.contains("regions")) throw FileError(path, 0, "has no 'regions'");
  out.regions = region_lists(r, "regions", path);
  if (r.contains("nominal_regions")) out.nominal_regions = region_lists(r, "nominal_regions", path);
  if (r.contains("maximal_regions")) out.maximal_regions = region_lists(r, "maximal_regions", path);
  return out;
}

ResultFile read_result_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  Json r;
  try {
    r = Json::parse(ss.str());
  } catch (const Json::parse_error& e) {
    throw FileError(path, 0, std::string("not a JSON file: ") + e.what());
  }
  return parse_result_file(r, path);
}

const std::vector<std::vector<int>>& ResultFile::regions_named(const std::string& which) const {
  if (which != "certified" && which != "nominal" && which != "maximal")
    throw InputError("regions", which, "must be certified, nominal or maximal");
  if (command != "icr") throw InputError("regions", which, path + " is not a result of icr");
  if (which == "certified") return regions;
  // Without uncertainty the nominal regions are the certified ones.
  if (which == "nominal") return nominal_regions ? *nominal_regions : regions;
  if (!maximal_regions)
    throw InputError("regions", which, path + " has no 'maximal_regions' (computed without that uncertainty)");
  return *maximal_regions;
}

std::string ResultFile::resolved_object_path() const {
  if (object_path.empty())
    throw FileError(path, 0, "has no 'mesh' or 'cloud' path (give the object file)");
  const fs::path p = object_path;
  std::error_code ec;
  if (p.is_relative() && !fs::exists(p, ec)) {
    const fs::path beside = fs::path(path).parent_path() / p;
    if (fs::exists(beside, ec)) return beside.string();
  }
  return p.string();
}

GraspObject ResultFile::object(const std::string& object_file) const {
  return object(object_file.empty() ? resolved_object_path() : object_file, cloud);
}

GraspObject ResultFile::object(const std::string& object_file, bool is_cloud) const {
  ObjectOptions oo;
  oo.center = center;
  GraspObject object = [&]() {
    if (is_cloud) {
      CloudOptions co;
      const std::string k = setting(settings, "neighbours", "8", path);
      const Exact q = parse_rational(k, "neighbours");
      if (q.get_den() != 1 || q < 1 || q > 64) throw InputError("neighbours", k, "must be between 1 and 64");
      co.neighbours = static_cast<int>(q.get_num().get_si());
      co.given = parse_cloud_normals(setting(settings, "cloud_normals", "outward", path));
      return GraspObject::from_cloud(read_point_cloud(object_file), co, oo);
    }
    oo.points = parse_point_kind(setting(settings, "points", "faces", path));
    return GraspObject::from_mesh(read_mesh(object_file), oo);
  }();
  const auto n = static_cast<long>(object.num_points());
  if (num_points && *num_points != n)
    throw InputError("mesh", object_file, "has " + std::to_string(n) + " " + to_string(object.point_kind()) +
                                              " points but " + path + " was computed on " +
                                              std::to_string(*num_points));
  auto check = [&](int i, const std::string& what) {
    if (i < 0 || i >= n)
      throw FileError(path, 0, what + " " + std::to_string(i) + " is not a point of " + object_file + " (" +
                                   std::to_string(n) + " points)");
  };
  for (int c : contacts) check(c, "contact");
  for (const auto* family : {&regions, nominal_regions ? &*nominal_regions : nullptr,
                             maximal_regions ? &*maximal_regions : nullptr})
    if (family)
      for (const auto& reg : *family)
        for (int p : reg) check(p, "region point");
  return object;
}

Json to_json(const ResultFile& r) {
  Json j;
  j["command"] = r.command;
  if (!r.object_path.empty()) j[r.cloud ? "cloud" : "mesh"] = r.object_path;
  j["settings"] = r.settings;
  if (r.command == "grasp") {
    Json g = r.best_grasp ? *r.best_grasp : Json::object();
    g["contacts"] = r.contacts;
    j["grasps"] = Json::array({g});
  } else {
    j["contacts"] = r.contacts;
  }
  if (r.num_points) j["num_points"] = *r.num_points;
  if (r.center) j["center"] = vec3_json(*r.center);
  if (r.q_s) j["q_s"] = *r.q_s;
  if (r.q_r) j["q_r"] = *r.q_r;
  if (r.command == "icr") {
    if (!r.regions_kind.empty()) j["regions_kind"] = r.regions_kind;
    if (r.certified) j["certified"] = *r.certified;
    j["regions"] = r.regions;
    if (r.nominal_regions) j["nominal_regions"] = *r.nominal_regions;
    if (r.maximal_regions) j["maximal_regions"] = *r.maximal_regions;
  }
  return j;
}

}  // namespace certgrasp::report
