#pragma once
// Shared pieces of the certgrasp subcommands: option sets, parsing of exact numbers and lists,
// and the construction of models and objects from options.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/report/json.hpp"

namespace certgrasp::cli {

using report::Json;

/// Exit codes (documented in the README).
enum ExitCode : int {
  kOk = 0,
  kUsage = 1,     ///< bad command line (unknown option, missing value)
  kInput = 2,     ///< bad input value or file
  kGeometry = 3,  ///< the geometry does not allow the computation (open mesh, not force closure)
  kInternal = 4   ///< a bug: an internal invariant failed
};

/// Options that describe the object and the contact model (shared by quality, icr, grasp).
struct ModelOptions {
  std::string mesh;
  std::string cloud;
  std::string neighbours = "8";
  std::string cloud_normals = "outward";
  std::string points = "faces";
  std::string model = "hard";
  std::string mu;
  std::string edges = "8";
  std::string mu_torsion;
  std::string J = "8";
  std::string K = "3";
  std::string linearisation = "inner";
  std::string rho = "1";
  std::string center;

  CLI::App* app = nullptr;  ///< the subcommand add_to added the options to

  void add_to(CLI::App& app, bool object_required);
  /// Throws CLI::ValidationError (exit 1) for an option given that the object or the model does
  /// not use: cloud options with --mesh, --points with --cloud, --edges with sfe, --mu-torsion
  /// with hard, --J / --K with hard or sfl.
  void refuse_options_that_do_not_apply() const;
  /// The names of the options add_to declares (for a command that builds no model or object).
  static const std::vector<std::string>& option_names();
  bool has_object() const { return !mesh.empty() || !cloud.empty(); }
  std::string object_path() const { return mesh.empty() ? cloud : mesh; }
  /// The model; `allow_sandwich` accepts --linearisation sandwich (quality) as the inner model.
  ContactModel contact_model(bool allow_sandwich = false) const;
  GraspObject object() const;
  Json to_json() const;
};

/// Throws CLI::ValidationError (exit 1, a bad command line) "OPTION does not apply: WHY" when the
/// user gave `option` to `app` (whatever its value: an option left out keeps its default).
void refuse_if_given(const CLI::App& app, const std::string& option, const std::string& why);

/// Gives every option of `app` and of its subcommands the type word its --help shows (FILE,
/// NUMBER, INT, LIST, X,Y,Z or the choices), by its long name; an option without an entry keeps
/// CLI11's TEXT (the tests require none).
void name_option_types(CLI::App& app);

int parse_int(const std::string& text, const std::string& field, long lo, long hi);
std::vector<int> parse_index_list(const std::string& text, const std::string& field);
/// The contact indices of a grasp, within the input limits of its hull size (check_grasp_size).
std::vector<int> parse_contacts(const std::string& text, const ContactModel& model);
Vec3<Exact> parse_point(const std::string& text, const std::string& field);
/// A time budget in seconds (exact decimal or p/q, >= 0; 0 = no limit), as a double.
double parse_seconds(const std::string& text);

/// Writes JSON to `path` atomically (or to stdout when path is "-").
void write_json(const std::string& path, const Json& j);

/// Where a subcommand's machine result goes, the same for quality, grasp and icr: `--json` prints
/// it on stdout, `--out FILE` writes it atomically ('-': stdout). They exclude each other.
struct ResultOutput {
  bool json = false;
  std::string out;
  /// The JSON goes to stdout (then no human summary is printed there).
  bool to_stdout() const { return json || out == "-"; }
  bool given() const { return json || !out.empty(); }
  /// The output file to check against the inputs (check_output_paths); empty for stdout.
  std::string file() const { return to_stdout() ? "" : out; }
  void write(const Json& j) const;
};
/// Adds --json and --out FILE (excluding each other) to `app`.
void add_result_options(CLI::App& app, ResultOutput& r, const std::string& what);

}  // namespace certgrasp::cli
