// libFuzzer entry point of one certgrasp fuzz target; fuzz/CMakeLists.txt compiles this file once
// per target with CERTGRASP_FUZZ_TARGET set to its name (see fuzz/targets.hpp for the bodies
// and the contract). A finding prints what happened and aborts, so libFuzzer saves the input as
// crash-<sha1>; a certgrasp::Error (other than InternalError) is the documented clear error.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "targets.hpp"

#ifndef CERTGRASP_FUZZ_TARGET
#error "define CERTGRASP_FUZZ_TARGET to the target name, e.g. -DCERTGRASP_FUZZ_TARGET=\"mesh_off\""
#endif

namespace {
const certgrasp::fuzz::Target& the_target() {
  static const certgrasp::fuzz::Target* t = certgrasp::fuzz::find_target(CERTGRASP_FUZZ_TARGET);
  if (!t) {
    std::fprintf(stderr, "unknown fuzz target '%s'\n", CERTGRASP_FUZZ_TARGET);
    std::abort();
  }
  return *t;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)the_target();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string message;
  if (certgrasp::fuzz::run_guarded(the_target(), data, size, &message) ==
      certgrasp::fuzz::Outcome::finding) {
    std::fprintf(stderr, "\ncertgrasp fuzz finding in target %s: %s\n", CERTGRASP_FUZZ_TARGET,
                 message.c_str());
    std::abort();
  }
  return 0;
}
