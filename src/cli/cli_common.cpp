#include "cli_common.hpp"

#include <iostream>
#include <map>
#include <sstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp::cli {

void ModelOptions::add_to(CLI::App& app, bool object_required) {
  this->app = &app;
  auto* m = app.add_option("--mesh", mesh, "object mesh (OFF, OBJ, PLY, STL)");
  auto* c = app.add_option("--cloud", cloud, "object as a point cloud with normals (PLY with nx ny nz, or x y z nx ny nz text)");
  m->excludes(c);
  (void)object_required;  // checked when the object is built: --mesh or --cloud
  app.add_option("--neighbours", neighbours, "point clouds: k nearest neighbours")->capture_default_str();
  app.add_option("--cloud-normals", cloud_normals, "point clouds: the file's normals point inward or outward")
      ->capture_default_str();
  app.add_option("--points", points, "contact points: faces (centroids, exact normals) or vertices")
      ->capture_default_str();
  app.add_option("--model", model, "contact model: hard, sfl, sfe or frictionless")->capture_default_str();
  app.add_option("--mu", mu, "friction coefficient (decimal or p/q, exact)");
  app.add_option("--edges,-m", edges, "cone edges m (hard, sfl)")->capture_default_str();
  app.add_option("--mu-torsion", mu_torsion, "torsional coefficient: mu_l (sfl) or mu_e (sfe)");
  app.add_option("--j,--J", J, "SFE: points per latitude, J (--J: the paper's name)")->capture_default_str();
  app.add_option("--k,--K", K, "SFE: latitudes per hemisphere, K (--K: the paper's name)")->capture_default_str();
  app.add_option("--linearisation", linearisation,
                 "inner (inscribed: certifies force closure), outer (circumscribed: certifies only its absence)"
                 " or, for quality, sandwich (both)")
      ->capture_default_str();
  app.add_option("--rho", rho, "torque scale (length unit of the mesh) or 'auto'")->capture_default_str();
  app.add_option("--center", center, "reference point x,y,z (default: exact solid centroid)");
}

const std::vector<std::string>& ModelOptions::option_names() {
  static const std::vector<std::string> names{
      "--mesh",  "--cloud",      "--neighbours", "--cloud-normals", "--points",         "--model", "--mu",
      "--edges", "--mu-torsion", "--j",          "--k",             "--linearisation", "--rho",   "--center"};
  return names;
}

void ModelOptions::refuse_options_that_do_not_apply() const {
  if (cloud.empty()) {
    refuse_if_given(*app, "--neighbours", "it is an option of point clouds (--cloud)");
    refuse_if_given(*app, "--cloud-normals", "it is an option of point clouds (--cloud)");
  } else {
    refuse_if_given(*app, "--points", "the contact points of a point cloud are its points");
  }
  switch (parse_contact_type(model)) {
    case ContactType::hard:
      refuse_if_given(*app, "--mu-torsion", "the hard model has no torsional friction (sfl and sfe have)");
      refuse_if_given(*app, "--j", "J is a parameter of the sfe model");
      refuse_if_given(*app, "--k", "K is a parameter of the sfe model");
      break;
    case ContactType::sfl:
      refuse_if_given(*app, "--j", "J is a parameter of the sfe model");
      refuse_if_given(*app, "--k", "K is a parameter of the sfe model");
      break;
    case ContactType::sfe:
      refuse_if_given(*app, "--edges", "the sfe model's primitives are set by --j and --k");
      break;
    case ContactType::frictionless:
      refuse_if_given(*app, "--mu", "the frictionless model has no friction");
      refuse_if_given(*app, "--mu-torsion", "the frictionless model has no torsional friction");
      refuse_if_given(*app, "--edges", "the frictionless model has one primitive per contact, the normal");
      refuse_if_given(*app, "--j", "J is a parameter of the sfe model");
      refuse_if_given(*app, "--k", "K is a parameter of the sfe model");
      break;
  }
}

void refuse_if_given(const CLI::App& app, const std::string& option, const std::string& why) {
  if (app.count(option) > 0) throw CLI::ValidationError(option + " does not apply: " + why);
}

int parse_int(const std::string& text, const std::string& field, long lo, long hi) {
  Exact q = parse_rational(text, field);
  if (q.get_den() != 1) throw InputError(field, text, "must be an integer");
  if (q < lo || q > hi)
    throw InputError(field, text, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<int>(q.get_num().get_si());
}

std::vector<int> parse_index_list(const std::string& text, const std::string& field) {
  std::vector<int> out;
  if (!text.empty() && text.back() == ',') throw InputError(field, text, "trailing comma");
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    out.push_back(parse_int(item, field, 0, 2000000000));
  if (out.empty()) throw InputError(field, text, "empty list");
  return out;
}

std::vector<int> parse_contacts(const std::string& text, const ContactModel& model) {
  std::vector<int> out = parse_index_list(text, "contacts");
  check_grasp_size(out.size(), static_cast<std::size_t>(model.primitives_per_contact()));
  return out;
}

Vec3<Exact> parse_point(const std::string& text, const std::string& field) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() != 3) throw InputError(field, text, "expected three numbers x,y,z");
  return {parse_rational(parts[0], field), parse_rational(parts[1], field), parse_rational(parts[2], field)};
}

ContactModel ModelOptions::contact_model(bool allow_sandwich) const {
  const ContactType type = parse_contact_type(model);
  // "sandwich" (quality only) builds both linearisations from the inner model.
  const Linearisation lin = allow_sandwich && linearisation == "sandwich" ? Linearisation::inner
                                                                          : parse_linearisation(linearisation);
  if (type == ContactType::frictionless) return ContactModel::frictionless(lin);
  if (mu.empty()) throw InputError("mu", "", "the friction coefficient --mu is required");
  const Exact m = parse_rational(mu, "mu");
  auto torsion = [&]() {
    if (mu_torsion.empty())
      throw InputError("mu-torsion", "", "soft-finger models need --mu-torsion");
    return parse_rational(mu_torsion, "mu-torsion");
  };
  switch (type) {
    case ContactType::hard:
      return ContactModel::hard(m, parse_int(edges, "edges", 3, 4096), lin);
    case ContactType::sfl:
      return ContactModel::sfl(m, torsion(), parse_int(edges, "edges", 3, 4096), lin);
    case ContactType::sfe: {
      const int j = parse_int(J, "J", 3, 4096), k = parse_int(K, "K", 1, 512);
      check_grasp_size(0, static_cast<std::size_t>((2L * k - 1) * j + 2));
      return ContactModel::sfe(m, torsion(), j, k, lin);
    }
    case ContactType::frictionless:
      break;
  }
  throw InternalError("unknown contact type");
}

GraspObject ModelOptions::object() const {
  ObjectOptions o;
  o.points = parse_point_kind(points);
  if (!center.empty()) o.center = parse_point(center, "center");
  if (rho == "auto") {
    o.rho_auto = true;
  } else {
    o.rho = parse_rational(rho, "rho");
    if (sgn(*o.rho) <= 0) throw InputError("rho", rho, "must be > 0");
  }
  if (!cloud.empty()) {
    CloudOptions co;
    co.neighbours = parse_int(neighbours, "neighbours", 1, 64);
    co.given = parse_cloud_normals(cloud_normals);
    return GraspObject::from_cloud(read_point_cloud(cloud), co, o);
  }
  if (mesh.empty()) throw InputError("mesh", "", "give --mesh FILE or --cloud FILE");
  if (o.points == PointKind::cloud)
    throw InputError("points", points, "'cloud' points come from --cloud FILE, not from a mesh");
  return GraspObject::from_mesh(read_mesh(mesh), o);
}

Json ModelOptions::to_json() const {
  Json j;
  j["model"] = model;
  if (model != "frictionless") {
    j["mu"] = mu;
    if (model != "sfe") j["edges"] = edges;
    if (model != "hard") j["mu_torsion"] = mu_torsion;
    if (model == "sfe") {
      j["J"] = J;
      j["K"] = K;
    }
  }
  j["linearisation"] = linearisation;
  j["points"] = cloud.empty() ? points : std::string("cloud");
  if (!cloud.empty()) {
    j["neighbours"] = neighbours;
    j["cloud_normals"] = cloud_normals;
  }
  return j;
}

void write_json(const std::string& path, const Json& j) {
  if (path == "-") {
    std::cout << j.dump(2) << '\n';
    return;
  }
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

double parse_seconds(const std::string& text) {
  const Exact q = parse_rational(text, "time-budget");
  if (sgn(q) < 0) throw InputError("time-budget", text, "must be >= 0 (0 = no limit)");
  return to_double(q);
}

void ResultOutput::write(const Json& j) const {
  if (json)
    write_json("-", j);
  else if (!out.empty())
    write_json(out, j);
}

void add_result_options(CLI::App& app, ResultOutput& r, const std::string& what) {
  CLI::Option* json = app.add_flag("--json", r.json, "print " + what + " as one JSON object on stdout");
  CLI::Option* out = app.add_option("--out", r.out, "write " + what + " as JSON to FILE ('-' for stdout)");
  json->excludes(out);
}

void name_option_types(CLI::App& app) {
  static const std::map<std::string, std::string> types = {
      {"mesh", "FILE"}, {"cloud", "FILE"}, {"out", "FILE"}, {"ply", "FILE"}, {"png", "FILE"}, {"pdf", "FILE"}, {"svg", "FILE"},
      {"dump-wrenches", "FILE"}, {"wrenches", "FILE"}, {"task-wrenches", "FILE"}, {"python", "FILE"}, {"result", "FILE"},
      {"mu", "NUMBER"}, {"mu-torsion", "NUMBER"}, {"alpha", "NUMBER"}, {"qr", "NUMBER"}, {"kappa", "NUMBER"},
      {"normal-uncertainty", "DEGREES"}, {"position-uncertainty", "NUMBER"}, {"rho", "NUMBER|auto"},
      {"azim", "DEGREES"}, {"elev", "DEGREES"}, {"time-budget", "SECONDS"},
      {"j", "INT"}, {"k", "INT"}, {"best", "INT"}, {"candidates", "INT"}, {"icr-alpha", "NUMBER"}, {"icr-qr", "NUMBER"},
      {"objective", "quality|icr-total|icr-min"}, {"start-objective", "quality|icr-total|icr-min"}, {"fingers", "INT"}, {"iterations", "INT"}, {"min-spacing", "INT"},
      {"move-radius", "INT"}, {"neighbours", "INT"}, {"restarts", "INT"}, {"seed", "INT"}, {"threads", "INT"},
      {"edges", "INT"},
      {"contacts", "LIST"}, {"initial", "LIST"}, {"center", "X,Y,Z"}, {"size", "WxH"}, {"title", "WORDS"},
      {"outline", "FILE"}, {"outline-regions", "certified|nominal|maximal"}, {"outline-label", "WORDS"},
      {"arith", "filtered|exact|float"}, {"cloud-normals", "inward|outward"},
      {"linearisation", "inner|outer|sandwich"}, {"model", "hard|sfl|sfe|frictionless"}, {"points", "faces|vertices"},
      {"regions", "certified|nominal|maximal"}, {"rule", "primitive|paper|lp"}, {"views", "auto|1|2"}};
  for (CLI::Option* o : app.get_options()) {
    const auto it = types.find(o->get_single_name());
    if (it != types.end() && o->get_type_size() != 0) o->type_name(it->second);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) name_option_types(*sub);
}

}  // namespace certgrasp::cli
