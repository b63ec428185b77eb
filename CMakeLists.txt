cmake_minimum_required(VERSION 3.25)
project(certgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Release by default when certgrasp is the top-level project of a single-configuration build and
# no build type was given; a project that adds certgrasp as a subdirectory keeps its own (possibly
# empty) build type.
get_property(_certgrasp_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PROJECT_IS_TOP_LEVEL AND NOT _certgrasp_multi_config AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
unset(_certgrasp_multi_config)

# Tests, benchmarks and the papers' programs by default only when certgrasp is the top-level project.
option(CERTGRASP_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(CERTGRASP_BUILD_BENCHMARKS "Build the Google Benchmark suites" ${PROJECT_IS_TOP_LEVEL})
option(CERTGRASP_BUILD_PAPERS "Build the programs of papers/ (the linearisation study)" ${PROJECT_IS_TOP_LEVEL})

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)
find_package(Qhull CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# GMP's C++ interface through a pkg-config imported target (Debian libgmp-dev ships gmpxx.pc, which
# requires gmp.pc: PkgConfig::GMPXX links both), so that the exported link interface names a
# target, not absolute paths.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
# MPFR (certified directed roundings, src/numeric/mpfr.hpp), private, the same way.
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
# Python module (python/): pybind11 for Debian's /usr/bin/python3 unless -DPython_EXECUTABLE=...
include(cmake/certgrasp-python.cmake)
option(CERTGRASP_BUILD_PYTHON "Build the Python module certgrasp (python/)" ${CERTGRASP_PYBIND11_FOUND})

# Sanitizer and fuzzing builds: scripts/sanitize.sh, scripts/fuzz.sh, docs/robustness.md.
set(CERTGRASP_SANITIZE "" CACHE STRING "Build everything with -fsanitize=LIST, e.g. address,undefined or thread")
option(CERTGRASP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(CERTGRASP_SANITIZE)
  add_compile_options(-fsanitize=${CERTGRASP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CERTGRASP_SANITIZE})
endif()

# The library. CGAL dD and qhull are included only from the hull engines' translation units.
file(GLOB_RECURSE CERTGRASP_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER CERTGRASP_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(certgrasp ${CERTGRASP_LIB_SOURCES})
add_library(certgrasp::certgrasp ALIAS certgrasp)  # the same name as the installed package's target
target_include_directories(certgrasp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Internal headers (src/hull/*.hpp, src/mesh/scaled_integer.hpp) are included as "hull/...".
target_include_directories(certgrasp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(certgrasp PRIVATE -Wall -Wextra)
target_link_libraries(certgrasp
  PUBLIC PkgConfig::GMPXX Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MPFR CGAL::CGAL CGAL::Eigen3_support Qhull::qhull_r)
# C++20 for consumers of the installed package; PIC so the Python module can link the library.
target_compile_features(certgrasp PUBLIC cxx_std_20)
set_target_properties(certgrasp PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line tool.
file(GLOB CERTGRASP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(certgrasp_cli ${CERTGRASP_CLI_SOURCES})
set_target_properties(certgrasp_cli PROPERTIES OUTPUT_NAME certgrasp)
target_compile_options(certgrasp_cli PRIVATE -Wall -Wextra)
target_compile_definitions(certgrasp_cli PRIVATE CERTGRASP_VERSION="${PROJECT_VERSION}")  # --version
target_link_libraries(certgrasp_cli PRIVATE certgrasp nlohmann_json::nlohmann_json CLI11::CLI11)

if(CERTGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/install)  # the installed package from a consumer project
endif()
# The render script always (certgrasp render); the module when CERTGRASP_BUILD_PYTHON.
add_subdirectory(python)
# install(): headers, library, CLI (as certgrasp), package certgrasp-config.cmake (certgrasp::).
include(cmake/certgrasp-install.cmake)
if(CERTGRASP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CERTGRASP_BUILD_PAPERS)
  add_subdirectory(papers)
endif()
if(CERTGRASP_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_subdirectory(fuzz)
  else()
    message(WARNING "CERTGRASP_FUZZ needs clang (libFuzzer): fuzz targets not built; "
                    "tests/robustness/fuzz_smoke_test.cpp runs the same bodies with any compiler")
  endif()
endif()
