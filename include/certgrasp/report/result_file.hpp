#pragma once
/// @file
/// Reading a RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`) back into a
/// typed record: the object it was computed on, the starting contacts and the region families,
/// validated field by field, so that its regions can be drawn or re-checked on the same points.

#include <optional>
#include <string>
#include <vector>

#include "certgrasp/grasp_object.hpp"
#include "certgrasp/report/json.hpp"

namespace certgrasp::report {

/// The fields of a result document needed to rebuild its object and its regions.
struct ResultFile {
  std::string path;                      ///< the file it was read from ("" for a parsed document)
  std::string command;                   ///< "icr" or "grasp"
  bool cloud = false;                    ///< the object is a point cloud (key "cloud", not "mesh")
  std::string object_path;               ///< the mesh or cloud path as written
  Json settings = Json::object();        ///< the options of the computation, as written
  std::optional<Vec3<Exact>> center;     ///< the reference point used
  std::optional<long> num_points;        ///< the number of contact points of the object
  std::vector<int> contacts;             ///< icr: the starting grasp; grasp: the best grasp
  std::optional<double> q_s, q_r;        ///< icr: the starting and the required quality
  std::string regions_kind;              ///< icr: the kind of `regions` (nominal or minimal)
  std::optional<bool> certified;         ///< icr: whether `regions` are certified
  std::vector<std::vector<int>> regions; ///< icr: the certified regions, one list per contact
  std::optional<std::vector<std::vector<int>>> nominal_regions;  ///< under uncertainty
  std::optional<std::vector<std::vector<int>>> maximal_regions;  ///< under normal uncertainty
  std::optional<Json> best_grasp;        ///< grasp: the first entry of `grasps`, as written

  /// The regions of family `which`: "certified", "nominal" (the certified ones when computed
  /// without uncertainty) or "maximal". Throws InputError when `which` is none of these or the
  /// family was not computed.
  const std::vector<std::vector<int>>& regions_named(const std::string& which) const;

  /// The object path: `object_path`, or, when it is relative and does not exist from the working
  /// directory, the same path beside the result file if it exists there.
  std::string resolved_object_path() const;

  /// The object as the computation built it (settings points, neighbours, cloud normals and the
  /// reference point), read from `object_file` (default: resolved_object_path(); `cloud` selects
  /// the reader). Throws FileError/InputError from the readers and InputError when the object
  /// has another number of points than num_points or a contact or region point is not one of
  /// its points.
  GraspObject object(const std::string& object_file = "") const;
  GraspObject object(const std::string& object_file, bool is_cloud) const;
};

/// Validates a parsed document; `path` names it in errors. Throws FileError (path, reason
/// naming the field) for a document that is not a result of icr or grasp or holds a field of
/// the wrong type.
ResultFile parse_result_file(const Json& document, const std::string& path);

/// Reads and validates `path`. Throws FileError when it cannot be read, is not JSON, or
/// parse_result_file refuses it.
ResultFile read_result_file(const std::string& path);

/// The fields of `r` under their names in the result document, in its order (the inverse of
/// parse_result_file on those fields).
Json to_json(const ResultFile& r);

}  // namespace certgrasp::report
