# libFuzzer targets. Added by the top-level CMakeLists.txt when CERTGRASP_FUZZ=ON and
# the compiler is clang; scripts/fuzz.sh configures such a build (clang-14, ASan + UBSan) in
# build-fuzz/ and runs the targets. The same target bodies (targets.hpp) run as a deterministic
# smoke test in the default suite (tests/robustness/fuzz_smoke_test.cpp), with any compiler.
#
# Coverage instrumentation: the library and every fuzz binary get -fsanitize=fuzzer-no-link;
# the binaries link libFuzzer's main with -fsanitize=fuzzer. Combine with
# -DCERTGRASP_SANITIZE=address,undefined (scripts/fuzz.sh does) to catch memory errors.

set(CERTGRASP_FUZZ_TARGETS wrench_file mesh_off mesh_obj mesh_ply mesh_stl rational)
if(EXISTS ${PROJECT_SOURCE_DIR}/include/certgrasp/mesh/point_cloud.hpp)
  list(APPEND CERTGRASP_FUZZ_TARGETS cloud_xyz cloud_ply)
endif()

target_compile_options(certgrasp PRIVATE -fsanitize=fuzzer-no-link)

foreach(t IN LISTS CERTGRASP_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_entry.cpp)
  target_compile_definitions(fuzz_${t} PRIVATE CERTGRASP_FUZZ_TARGET="${t}")
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE certgrasp)
endforeach()
# The list, for scripts/fuzz.sh.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${CERTGRASP_FUZZ_TARGETS}\n")
