// certgrasp: certified grasp analysis from the command line. The only place (with the Python
// bindings) that talks to a person: library errors become one-line messages and exit codes.
#include <CLI/CLI.hpp>

#include <iostream>

#include "certgrasp/errors.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace certgrasp;
  CLI::App app{"certgrasp: certified force closure, Ferrari-Canny quality and independent contact "
               "regions in exact arithmetic"};
  app.set_version_flag("--version", "certgrasp 0.1.0");
  app.require_subcommand(1);
  int result = cli::kOk;
  cli::register_quality(app, result);
  cli::register_icr(app, result);
  cli::register_grasp(app, result);
  cli::register_render(app, result);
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
