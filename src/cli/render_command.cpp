// certgrasp render: a PNG of a RESULT.json (regions in colour, starting contacts marked). This
// file checks the options and that the interpreter imports the package (check_helper), then
// replaces the process by Debian's python3 running the renderer of the Python package (`python3 -m certgrasp.render`, python/certgrasp/render.py), which reads
// RESULT.json through the library's reader, rebuilds the object and writes the PNG atomically.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/output_path.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

#ifndef CERTGRASP_RENDER_PYTHON
#define CERTGRASP_RENDER_PYTHON "/usr/bin/python3"
#endif
#ifndef CERTGRASP_PYTHON_PACKAGE_INSTALLED
#define CERTGRASP_PYTHON_PACKAGE_INSTALLED "../lib/python3/dist-packages"
#endif

namespace certgrasp::cli {

namespace {

namespace fs = std::filesystem;

/// Exit code when python3, matplotlib or the Python package is missing (documented in the README).
constexpr int kMissingTool = 5;

/// The longest title in characters (Unicode code points): longer ones do not fit a picture of at
/// most 8000 pixels, and matplotlib fails to draw the title's bitmap from about 2,000 characters on.
/// The limit of python/certgrasp/render.py's MAX_TITLE_CHARACTERS.
constexpr std::size_t kMaxTitleCharacters = 500;

/// How long the helper's check (check_helper) may take.
constexpr int kHelperCheckSeconds = 60;

struct RenderOptions {
  std::string result;
  std::string png, pdf, svg, out;
  std::string elev, azim;
  std::string size = "800x600";
  std::string regions = "certified";
  std::string views = "auto";
  std::string mesh, cloud;
  std::string title;
  std::string outline, outline_regions, outline_label;
  bool no_legend = false;
  std::string python = CERTGRASP_RENDER_PYTHON;
  bool quiet = false;
  const CLI::App* app = nullptr;  ///< the subcommand, for the options the user gave
};

/// The subcommand ends with `code` and the one-line message (after "certgrasp: error: ").
struct ToolExit : std::runtime_error {
  ToolExit(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
  int code;
};

/// The directory holding the Python package certgrasp next to the executable: build tree
/// (<bin>/python/) or installed (<bin>/../<python install dir>/).
std::string find_package_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path() / "python");
    candidates.push_back(exe.parent_path() / CERTGRASP_PYTHON_PACKAGE_INSTALLED);
  }
  // The package imports its compiled extension: without _certgrasp*.so next to __init__.py (a
  // build with CERTGRASP_BUILD_PYTHON=OFF) it is not usable.
  const auto has_extension = [&ec](const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with("_certgrasp") && e.path().extension() == ".so") return true;
    }
    return false;
  };
  for (const auto& c : candidates)
    if (fs::is_regular_file(c / "certgrasp" / "render.py", ec) && has_extension(c / "certgrasp"))
      return fs::weakly_canonical(c, ec).string();
  std::string where;
  for (const auto& c : candidates) where += (where.empty() ? "" : ", ") + c.lexically_normal().string();
  throw ToolExit(kMissingTool,
                 "the Python package certgrasp (certgrasp/render.py with its extension _certgrasp) is not installed "
                 "(looked in " + where + ")");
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

/// The number of Unicode code points of UTF-8 text (bytes that do not continue a sequence).
std::size_t code_points(const std::string& text) {
  std::size_t n = 0;
  for (unsigned char c : text) n += (c & 0xC0) != 0x80;
  return n;
}

/// One line of at most 200 characters of what a program printed: its last non-empty line.
std::string last_line(const std::string& output) {
  std::string line, last;
  for (char c : output + "\n") {
    if (c == '\n') {
      if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
      line.clear();
    } else {
      line += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    }
  }
  return last.size() > 200 ? last.substr(0, 200) + "..." : last;
}

/// Runs `python -c "import certgrasp.render; print(...)"` (PYTHONPATH already set) and throws
/// ToolExit(kMissingTool) unless it prints the expected line and exits 0: a program that is not
/// a Python able to import the package (a wrong --python, a Python without the extension) is
/// reported here as a missing helper instead of ending `certgrasp render` with its own exit code
/// after the exec.
void check_helper(const std::string& python) {
  static const std::string kAnswer = "certgrasp.render importable";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw ToolExit(kMissingTool, std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<std::string> args{python, "-c", "import certgrasp.render; print('" + kAnswer + "')"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    throw ToolExit(kMissingTool, "cannot run " + python + ": " + std::strerror(spawned));
  }
  // Read what it prints (at most 64 KiB) until it closes its output or the time is up.
  std::string output;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kHelperCheckSeconds);
  for (char buf[4096];;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fds[0], POLLIN, 0};
    const int ready = left.count() > 0 ? ::poll(&p, 1, static_cast<int>(left.count())) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0 || output.size() > 65536) {
      timed_out = ready == 0;
      ::kill(pid, SIGKILL);
      break;
    }
    const ssize_t got = ::read(fds[0], buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    output.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && output.find(kAnswer + "\n") != std::string::npos) return;
  std::string how = timed_out ? "did not answer within " + std::to_string(kHelperCheckSeconds) + " s"
                    : WIFSIGNALED(status) ? "was ended by signal " + std::to_string(WTERMSIG(status))
                    : WEXITSTATUS(status) != 0 ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                               : "did not print what a Python would";
  const std::string said = last_line(output);
  throw ToolExit(kMissingTool, python + " is not a Python that can import the package certgrasp (the check `" +
                                   python + " -c 'import certgrasp.render'` " + how +
                                   (said.empty() ? "" : ": " + said) + ")");
}

std::string degrees_text(double d) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}

int run(const RenderOptions& o) {
  const auto [width, height] = parse_size(o.size);
  std::optional<double> elev, azim;
  if (!o.elev.empty()) elev = parse_degrees(o.elev, "elev", 90);
  if (!o.azim.empty()) azim = parse_degrees(o.azim, "azim", 360);
  if (code_points(o.title) > kMaxTitleCharacters)
    throw InputError("title", std::to_string(code_points(o.title)) + " characters",
                     "at most " + std::to_string(kMaxTitleCharacters) + " characters fit a picture");
  if (o.views != "auto" && o.views != "1" && o.views != "2")
    throw InputError("views", o.views, "must be auto, 1 or 2");
  if (o.regions != "certified" && o.regions != "nominal" && o.regions != "maximal")
    throw InputError("regions", o.regions, "must be certified, nominal or maximal");
  if (!o.outline_regions.empty() && o.outline_regions != "certified" && o.outline_regions != "nominal" &&
      o.outline_regions != "maximal")
    throw InputError("outline regions", o.outline_regions, "must be certified, nominal or maximal");
  if (o.outline.empty() && (!o.outline_regions.empty() || !o.outline_label.empty()))
    throw InputError("outline", "", "the outline's regions and label need a second result file to outline");
  // The object named inside RESULT.json is checked by the renderer, which reads it.
  check_output_paths({o.result, o.mesh, o.cloud, o.outline}, {o.png, o.pdf, o.svg, o.out});
  // Values as --option=VALUE and the result after "--": any text (a leading '-' included) is data.
  const std::string output = !o.png.empty() ? "--png=" + o.png
                             : !o.pdf.empty() ? "--pdf=" + o.pdf
                             : !o.svg.empty() ? "--svg=" + o.svg
                                              : "--out=" + o.out;
  std::vector<std::string> args{o.python, "-m", "certgrasp.render", output,
                                "--size=" + std::to_string(width) + "x" + std::to_string(height),
                                "--views=" + o.views};
  // Only when given: the renderer refuses it for a result that has no regions (grasp).
  if (o.app->count("--regions") > 0) args.push_back("--regions=" + o.regions);
  if (elev) args.push_back("--elev=" + degrees_text(*elev));
  if (azim) args.push_back("--azim=" + degrees_text(*azim));
  if (!o.mesh.empty()) args.push_back("--mesh=" + o.mesh);
  if (!o.cloud.empty()) args.push_back("--cloud=" + o.cloud);
  if (!o.title.empty()) args.push_back("--title=" + o.title);
  if (!o.outline.empty()) args.push_back("--outline=" + o.outline);
  if (!o.outline_regions.empty()) args.push_back("--outline-regions=" + o.outline_regions);
  if (!o.outline_label.empty()) args.push_back("--outline-label=" + o.outline_label);
  if (o.no_legend) args.push_back("--no-legend");
  if (o.quiet) args.push_back("--quiet");
  args.insert(args.end(), {"--", o.result});

  const std::string package_dir = find_package_dir();
  const char* old_path = std::getenv("PYTHONPATH");
  const std::string python_path = package_dir + (old_path && *old_path ? ":" + std::string(old_path) : "");
  if (::setenv("PYTHONPATH", python_path.c_str(), 1) != 0)
    throw InternalError(std::string("setenv PYTHONPATH: ") + std::strerror(errno));
  check_helper(o.python);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  // The signals wait, blocked across the exec, until the renderer's handlers are in place (its
  // main unblocks them): a Ctrl-C while the interpreter starts and imports the package is then
  // handled like a later one (exit 130, no file), not a traceback.
  sigset_t signals;
  sigemptyset(&signals);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, sig);
  ::sigprocmask(SIG_BLOCK, &signals, nullptr);
  ::execvp(argv[0], argv.data());  // returns only on failure
  const int exec_error = errno;
  ::sigprocmask(SIG_UNBLOCK, &signals, nullptr);
  throw ToolExit(kMissingTool, "cannot run " + o.python + ": " + std::strerror(exec_error));
}

}  // namespace

void register_render(CLI::App& app, int& result) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "draw a RESULT.json (regions in colour, starting contacts marked) into a PNG, PDF or SVG with matplotlib");
  sub->footer(
      "Draws the object of RESULT.json (its `mesh` or `cloud`) with each finger's region in its own\n"
      "colour (the colours of `icr --ply`), the starting contacts as black dots with the finger's\n"
      "direction, and a legend; a JSON of `grasp --json` gives the contacts of its best grasp. The\n"
      "default view is the one from which the largest share of every region faces the camera; when\n"
      "it shows some region poorly, a second view of the other side is drawn beside it (--views).\n"
      "Runs Debian's python3 with matplotlib (package python3-matplotlib): python3 -m certgrasp.render;\n"
      "exit code 5 when python3, matplotlib or the Python package is missing. The picture is written\n"
      "whole or not at all.\n"
      "Examples:\n"
      "  certgrasp icr --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2 --alpha 1/2 --out result.json\n"
      "  certgrasp render result.json --png regions.png\n"
      "  certgrasp render result.json --png regions.png --elev 30 --azim -60 --size 1200x900 --title 'box, mu 1/2'\n"
      "  certgrasp render result.json --regions maximal --png maximal.png --quiet\n"
      "  certgrasp render soft.json --outline hard.json --outline-label 'hard finger' --pdf soft.pdf");
  sub->add_option("result", opts->result, "RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`)")
      ->required();
  // Exactly one of --png / --pdf / --svg / --out (a usage error otherwise, exit 1).
  CLI::Option_group* output = sub->add_option_group("output", "the picture (one of them)");
  output->add_option("--png", opts->png, "output PNG file (whatever its name)");
  output->add_option("--pdf", opts->pdf, "output PDF file, vector (whatever its name)");
  output->add_option("--svg", opts->svg, "output SVG file, vector (whatever its name)");
  output->add_option("--out", opts->out, "output picture: PNG, PDF or SVG by the file name's extension");
  output->require_option(1);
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
  sub->add_option("--title", opts->title,
                  "title line, at most " + std::to_string(kMaxTitleCharacters) +
                      " characters (default: object, model, mu, Q_s and Q_r)");
  sub->add_option("--outline", opts->outline,
                  "a second RESULT.json of the same object (e.g. the hard finger's): its regions drawn as black outlines");
  sub->add_option("--outline-regions", opts->outline_regions,
                  "which regions of --outline: certified (default), nominal or maximal");
  sub->add_option("--outline-label", opts->outline_label, "legend text of the outlines");
  sub->add_flag("--no-legend", opts->no_legend, "no legend");
  sub->add_option("--python", opts->python, "the Python interpreter with matplotlib")->capture_default_str();
  sub->add_flag("--quiet,-q", opts->quiet, "no summary on stderr");
  opts->app = sub;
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
