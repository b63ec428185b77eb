// certgrasp: certified grasp analysis from the command line. The only place (with the Python
// bindings) that talks to a person: library errors become one-line messages and exit codes.
#include <CLI/CLI.hpp>

#include <iostream>

#include "certgrasp/errors.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "interrupt.hpp"

#ifndef CERTGRASP_VERSION
#define CERTGRASP_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace certgrasp;
  cli::install_interrupt_handlers();
  CLI::App app{"certgrasp: certified force closure, Ferrari-Canny quality and independent contact "
               "regions in exact arithmetic"};
  app.set_version_flag("--version", "certgrasp " CERTGRASP_VERSION);
  app.footer(
      "Run `certgrasp SUBCOMMAND --help` for its options and examples, e.g.\n"
      "  certgrasp quality --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2\n"
      "  certgrasp icr --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2 --alpha 1/2 --out result.json\n"
      "  certgrasp render result.json --png regions.png\n"
      "Numbers are exact: 0.3 is 3/10, 1/3 is 1/3. Results go to stdout or the named files;\n"
      "progress and summaries of icr, grasp and render go to stderr (--quiet silences them).\n"
      "Exit codes:\n"
      "  0  success (also \"not force closure\" from quality: that is an answer)\n"
      "  1  bad command line (unknown option, missing value)\n"
      "  2  bad input value or file\n"
      "  3  the geometry does not allow the computation (open mesh without --center, starting\n"
      "     grasp not force closure for icr, no grasp found, hull engine failure in float mode)\n"
      "  4  internal error (a bug; please report)\n"
      "  5  a helper program is missing (render: python3 or matplotlib)\n"
      "  128 + signal: ended by SIGINT (130), SIGTERM (143) or SIGHUP (129); outputs are then\n"
      "     whole or absent\n"
      "Errors are one line on stderr starting with `certgrasp: error:`.");
  app.require_subcommand(1);
  int result = cli::kOk;
  cli::register_quality(app, result);
  cli::register_icr(app, result);
  cli::register_grasp(app, result);
  cli::register_render(app, result);
  cli::name_option_types(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::cerr << "certgrasp: error: " << msg << " (run with --help for usage)\n";
    return cli::kUsage;
  } catch (const InputError& e) {
    std::cerr << "certgrasp: error: " << e.what() << "\n";
    return cli::kInput;
  } catch (const FileError& e) {
    std::cerr << "certgrasp: error: " << e.what() << "\n";
    return cli::kInput;
  } catch (const GeometryError& e) {
    std::cerr << "certgrasp: error: " << e.what() << "\n";
    return cli::kGeometry;
  } catch (const HullError& e) {
    std::cerr << "certgrasp: error: hull engine failed: " << e.what() << "\n";
    return cli::kGeometry;
  } catch (const InternalError& e) {
    std::cerr << "certgrasp: internal error (please report): " << e.what() << "\n";
    return cli::kInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << "certgrasp: error: out of memory\n";
    return cli::kInput;
  } catch (const std::exception& e) {
    std::cerr << "certgrasp: error: " << e.what() << "\n";
    return cli::kInternal;
  }
  return result;
}
