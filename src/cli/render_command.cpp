// certgrasp render: a PNG of a RESULT.json (regions in colour, starting contacts marked). This
// file validates the result, rebuilds the object with the library (so that point indices mean
// what they meant to `icr`), writes a scene for python/certgrasp_render.py, runs Debian's python3
// (matplotlib's mplot3d) on it in a private temporary directory and moves the PNG into place
// atomically.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/report/result_file.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

extern char** environ;

#ifndef CERTGRASP_RENDER_PYTHON
#define CERTGRASP_RENDER_PYTHON "/usr/bin/python3"
#endif
#ifndef CERTGRASP_RENDER_SCRIPT_INSTALLED
#define CERTGRASP_RENDER_SCRIPT_INSTALLED "../share/certgrasp/certgrasp_render.py"
#endif

namespace certgrasp::cli {

namespace {

namespace fs = std::filesystem;

/// Exit code when python3, matplotlib or the render script is missing (documented in the README).
constexpr int kMissingTool = 5;

struct RenderOptions {
  std::string result;
  std::string png;
  std::string elev, azim;
  std::string size = "800x600";
  std::string regions = "certified";
  std::string views = "auto";
  std::string mesh, cloud;
  std::string title;
  bool no_legend = false;
  std::string python = CERTGRASP_RENDER_PYTHON;
  bool quiet = false;
};

/// The subcommand ends with `code` and the one-line message (after "certgrasp: error: "):
/// python3, matplotlib or the script missing (kMissingTool), or the script's own input error.
struct ToolExit : std::runtime_error {
  ToolExit(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
  int code;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The last non-empty line of a text (the render script's one-line message).
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

/// Removes a directory tree on scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "certgrasp-render-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr)
      throw FileError(tmpl, 0, std::string("cannot create a temporary directory: ") + std::strerror(errno));
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// Defers SIGINT, SIGTERM and SIGHUP for its lifetime (declared before the TempDir, so the
/// directory is removed first): a signal during the run ends the process (interrupt.hpp, exit
/// 128 + signal) only after the temporary directory is gone and the PNG is either whole or not
/// written. Ctrl-C reaches the script too (same process group), which then stops at once.
struct DeferSignals {
  sigset_t old;
  DeferSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &old);
  }
  ~DeferSignals() { pthread_sigmask(SIG_SETMASK, &old, nullptr); }
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;
};

/// The render script next to the executable: build tree (<bin>/python/) or installed
/// (<prefix>/share/certgrasp/).
std::string find_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path() / "python" / "certgrasp_render.py");
    candidates.push_back(exe.parent_path() / CERTGRASP_RENDER_SCRIPT_INSTALLED);
  }
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
  std::string where;
  for (const auto& c : candidates) where += (where.empty() ? "" : ", ") + c.lexically_normal().string();
  throw ToolExit(kMissingTool, "the render script certgrasp_render.py is not installed (looked in " + where + ")");
}

/// Runs argv[0] with the arguments, stdout and stderr into files; returns the exit status.
int run_program(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child starts with no signal blocked (the parent defers them, see DeferSignals).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const bool has_slash = args[0].find('/') != std::string::npos;
  const int rc = has_slash ? posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ)
                           : posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw ToolExit(kMissingTool, "cannot run " + args[0] + ": " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw InternalError(std::string("waitpid: ") + std::strerror(errno));
  if (WIFSIGNALED(status))
    throw InternalError(args[0] + " was killed by signal " + std::to_string(WTERMSIG(status)));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double parse_degrees(const std::string& text, const std::string& field, double limit) {
  const Exact q = parse_rational(text, field);
  if (q < -limit || q > limit)
    throw InputError(field, text, "must be between " + format_double(-limit) + " and " + format_double(limit) +
                                      " degrees");
  return to_double(q);
}

std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) throw InputError("size", text, "expected WIDTHxHEIGHT in pixels, e.g. 800x600");
  return {parse_int(text.substr(0, x), "size", 64, 8000), parse_int(text.substr(x + 1), "size", 64, 8000)};
}

Json vec_json(const Vec3<double>& v, double scale = 1) {
  return Json::array({v[0] * scale, v[1] * scale, v[2] * scale});
}

int run(const RenderOptions& o) {
  if (o.png.empty()) throw InputError("png", "", "--png OUT.png is required");
  const auto [width, height] = parse_size(o.size);
  std::optional<double> elev, azim;
  if (!o.elev.empty()) elev = parse_degrees(o.elev, "elev", 90);
  if (!o.azim.empty()) azim = parse_degrees(o.azim, "azim", 360);
  if (o.views != "auto" && o.views != "1" && o.views != "2")
    throw InputError("views", o.views, "must be auto, 1 or 2");
  if (o.regions != "certified" && o.regions != "nominal" && o.regions != "maximal")
    throw InputError("regions", o.regions, "must be certified, nominal or maximal");
  {
    std::error_code ec;
    const fs::path dir = fs::absolute(o.png).parent_path();
    if (!fs::is_directory(dir, ec)) throw FileError(o.png, 0, "the output directory does not exist");
  }

  const report::ResultFile r = report::read_result_file(o.result);
  const std::vector<int>& contacts = r.contacts;
  std::vector<std::vector<int>> regions;
  if (r.command == "icr") regions = r.regions_named(o.regions);

  // The object, as icr built it.
  const bool is_cloud = o.mesh.empty() && o.cloud.empty() ? r.cloud : o.mesh.empty();
  if (o.mesh.empty() && o.cloud.empty() && r.object_path.empty())
    throw FileError(o.result, 0, "has no 'mesh' or 'cloud' path (give --mesh FILE or --cloud FILE)");
  const std::string path = !o.mesh.empty() ? o.mesh : !o.cloud.empty() ? o.cloud : r.resolved_object_path();
  const GraspObject object = r.object(path, is_cloud);

  // The scene for the script (format: python/certgrasp_render.py).
  const Mesh& mesh = object.mesh();
  const auto& fp = object.float_points();
  Json scene;
  scene["kind"] = to_string(object.point_kind());
  Json vertices = Json::array();
  for (const auto& v : mesh.vertices) vertices.push_back(vec_json(v));
  scene["vertices"] = std::move(vertices);
  Json faces = Json::array();
  if (!is_cloud)
    for (const auto& f : mesh.faces) faces.push_back(Json::array({f[0], f[1], f[2]}));
  scene["faces"] = std::move(faces);
  scene["oriented"] = !is_cloud && object.topology().closed() && object.topology().consistently_oriented();
  if (is_cloud) {
    Json normals = Json::array();
    for (const auto& v : fp.normals) normals.push_back(vec_json(v, -1));
    scene["point_normals"] = std::move(normals);
  }
  scene["regions"] = regions;
  scene["contacts"] = contacts;
  Json cp = Json::array(), cn = Json::array();
  for (int c : contacts) {
    cp.push_back(vec_json(fp.points[c]));
    cn.push_back(vec_json(fp.normals[c]));
  }
  scene["contact_points"] = std::move(cp);
  scene["contact_normals"] = std::move(cn);
  Json summary = {{"command", r.command}, {"settings", r.settings}, {"region_set", o.regions}};
  if (!r.object_path.empty()) summary[r.cloud ? "cloud" : "mesh"] = r.object_path;
  if (r.q_s) summary["q_s"] = *r.q_s;
  if (r.q_r) summary["q_r"] = *r.q_r;
  if (!r.regions_kind.empty()) summary["regions_kind"] = r.regions_kind;
  if (r.best_grasp) summary["grasps"] = Json::array({*r.best_grasp});
  scene["result"] = std::move(summary);

  const std::string python = o.python;
  const std::string script = find_script();
  const DeferSignals defer;
  TempDir tmp;
  const std::string scene_path = tmp.path + "/scene.json";
  const std::string png_path = tmp.path + "/out.png";
  {
    std::ofstream out(scene_path);
    out << scene.dump();
    if (!out.flush()) throw FileError(scene_path, 0, "cannot write the scene");
  }
  std::vector<std::string> args{python, script, "--scene", scene_path, "--png", png_path,
                                "--size", std::to_string(width) + "x" + std::to_string(height)};
  auto degrees = [](double d) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    return std::string(buf);
  };
  if (elev) args.insert(args.end(), {"--elev", degrees(*elev)});
  if (azim) args.insert(args.end(), {"--azim", degrees(*azim)});
  if (!o.title.empty()) args.insert(args.end(), {"--title", o.title});
  if (o.no_legend) args.push_back("--no-legend");
  args.insert(args.end(), {"--views", o.views});
  const int code = run_program(args, tmp.path + "/stdout", tmp.path + "/stderr");
  const std::string err = read_text(tmp.path + "/stderr");
  if (code == kMissingTool || code == kInput) {
    // The script's own one-line message ("certgrasp: error: render: ...").
    const std::string line = last_line(err);
    const std::string prefix = "certgrasp: error: ";
    throw ToolExit(code, line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : line);
  }
  if (code != 0)
    throw InternalError(script + " failed with exit code " + std::to_string(code) + ": " + last_line(err));

  // A complete PNG of the requested size, or nothing.
  const std::string png = read_text(png_path);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  if (png.size() < 33 || std::memcmp(png.data(), kSignature, 8) != 0 || png.compare(12, 4, "IHDR") != 0 ||
      png.compare(png.size() - 8, 4, "IEND") != 0)
    throw InternalError(script + " wrote no complete PNG");
  if (be32(16) != static_cast<unsigned>(width) || be32(20) != static_cast<unsigned>(height))
    throw InternalError(script + " wrote a PNG of " + std::to_string(be32(16)) + "x" + std::to_string(be32(20)) +
                        " pixels instead of " + o.size);
  write_file_atomically(o.png, [&](std::ostream& out) { out.write(png.data(), static_cast<std::streamsize>(png.size())); });

  if (!o.quiet) {
    Json view;
    try {
      view = Json::parse(last_line(read_text(tmp.path + "/stdout")));
    } catch (const Json::exception&) {
      view = Json::object();
    }
    std::cerr << "certgrasp render: wrote " << o.png << " (" << width << "x" << height << " pixels, "
              << regions.size() << " regions, " << contacts.size() << " contacts";
    if (view.contains("views") && view["views"].is_array())
      for (const auto& v : view["views"])
        if (v.contains("elev") && v.contains("azim") && v["elev"].is_number() && v["azim"].is_number())
          std::cerr << ", view --elev " << v["elev"].get<double>() << " --azim " << v["azim"].get<double>();
    std::cerr << ")\n";
  }
  return kOk;
}

}  // namespace

void register_render(CLI::App& app, int& result) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "draw a RESULT.json (regions in colour, starting contacts marked) into a PNG with matplotlib");
  sub->footer(
      "Draws the object of RESULT.json (its `mesh` or `cloud`) with each finger's region in its own\n"
      "colour (the colours of `icr --ply`), the starting contacts as black dots with the finger's\n"
      "direction, and a legend; a JSON of `grasp --json` gives the contacts of its best grasp. The\n"
      "default view is the one from which the largest share of every region faces the camera; when\n"
      "it shows some region poorly, a second view of the other side is drawn beside it (--views).\n"
      "Runs Debian's python3 with matplotlib (package python3-matplotlib) on certgrasp_render.py;\n"
      "exit code 5 when python3, matplotlib or the script is missing. The PNG is written whole or\n"
      "not at all.\n"
      "Examples:\n"
      "  certgrasp icr --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2 --alpha 1/2 --out result.json\n"
      "  certgrasp render result.json --png regions.png\n"
      "  certgrasp render result.json --png regions.png --elev 30 --azim -60 --size 1200x900 --title 'box, mu 1/2'\n"
      "  certgrasp render result.json --regions maximal --png maximal.png --quiet");
  sub->add_option("result", opts->result, "RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`)")
      ->required();
  sub->add_option("--png", opts->png, "output PNG file")->required();
  sub->add_option("--elev", opts->elev, "camera elevation of the first view in degrees, -90..90 (default: chosen from the regions)");
  sub->add_option("--azim", opts->azim, "camera azimuth of the first view in degrees about z (default: chosen from the regions)");
  sub->add_option("--size", opts->size, "picture size WIDTHxHEIGHT in pixels")->capture_default_str();
  sub->add_option("--views", opts->views,
                  "pictures side by side: 1, 2 (the second from the other side) or auto")
      ->capture_default_str();
  sub->add_option("--regions", opts->regions, "which regions: certified (the `regions` key), nominal or maximal")
      ->capture_default_str();
  auto* m = sub->add_option("--mesh", opts->mesh, "the object mesh (default: the path in RESULT.json)");
  auto* c = sub->add_option("--cloud", opts->cloud, "the object point cloud (default: the path in RESULT.json)");
  m->excludes(c);
  sub->add_option("--title", opts->title, "title line (default: object, model, mu, Q_s and Q_r)");
  sub->add_flag("--no-legend", opts->no_legend, "no legend");
  sub->add_option("--python", opts->python, "the Python interpreter with matplotlib")->capture_default_str();
  sub->add_flag("--quiet,-q", opts->quiet, "no summary on stderr");
  sub->callback([opts, &result]() {
    try {
      result = run(*opts);
    } catch (const ToolExit& e) {
      std::cerr << "certgrasp: error: " << e.what() << "\n";
      result = e.code;
    }
  });
}

}  // namespace certgrasp::cli
