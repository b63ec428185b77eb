# cmake -P script run by the CTest test install_consumer (see CMakeLists.txt here).
# Inputs: CERTGRASP_BUILD_DIR, CONSUMER_SOURCE_DIR, WORK_DIR, GENERATOR, MAKE_PROGRAM,
# CXX_COMPILER, BUILD_TYPE, SANITIZE, and optionally PYTHON_EXECUTABLE + PYTHON_INSTALL_DIR (the installed
# Python module is then imported from the prefix).
cmake_minimum_required(VERSION 3.25)
foreach(v CERTGRASP_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR GENERATOR)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: ${v} is not set")
  endif()
endforeach()

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: ${name} failed (${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  message(STATUS "install test: ${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# 1. Install the current build (no rebuild: ctest runs after the build).
run_step("cmake --install" "${CMAKE_COMMAND}" --install "${CERTGRASP_BUILD_DIR}" --prefix "${prefix}")

# 2. What the package must contain.
file(GLOB_RECURSE config "${prefix}/*/certgrasp-config.cmake")
file(GLOB_RECURSE version_file "${prefix}/*/certgrasp-config-version.cmake")
file(GLOB_RECURSE library "${prefix}/lib*/libcertgrasp.*")
foreach(item config version_file library)
  if(NOT ${item})
    message(FATAL_ERROR "install test: no ${item} installed under ${prefix}")
  endif()
endforeach()
foreach(f include/certgrasp/quality/closure.hpp include/certgrasp/grasp_object.hpp
          include/certgrasp/icr/independent_contact_regions.hpp bin/certgrasp)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install test: ${prefix}/${f} was not installed")
  endif()
endforeach()
run_step("installed CLI --version" "${prefix}/bin/certgrasp" --version)

# The exported link interface names imported targets (PkgConfig::GMPXX, Threads::Threads, ...),
# never absolute library paths of the machine that built the package.
file(GLOB_RECURSE targets_file "${prefix}/*/certgrasp-targets.cmake")
if(NOT targets_file)
  message(FATAL_ERROR "install test: no certgrasp-targets.cmake installed under ${prefix}")
endif()
file(READ "${targets_file}" targets_text)
if(targets_text MATCHES "INTERFACE_LINK_LIBRARIES \"([^\"]*[;:>])?/[^\"]*\"")
  message(FATAL_ERROR "install test: an absolute path in the exported link interface of ${targets_file}:\n"
                      "${CMAKE_MATCH_0}")
endif()
message(STATUS "install test: exported link interface without absolute paths: ok")

# 3. Configure and build the consumer against the prefix only.
set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(BUILD_TYPE)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(SANITIZE)  # a sanitizer build of the library needs the sanitizer runtime in the consumer too
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}")
endif()
run_step("configure consumer" "${CMAKE_COMMAND}" ${configure_args})
run_step("build consumer" "${CMAKE_COMMAND}" --build "${consumer_build}")

# 4. Run it: it exits non-zero unless the exact Q^2 of the cross-polytope is 1/6.
find_program(consumer_exe certgrasp_consumer PATHS "${consumer_build}" NO_DEFAULT_PATH REQUIRED)
run_step("run consumer" "${consumer_exe}")
message(STATUS "consumer: ${step_output}")

# 5. The installed Python module, when it was built, imports from the prefix.
if(PYTHON_EXECUTABLE AND PYTHON_INSTALL_DIR)
  set(ENV{PYTHONPATH} "${prefix}/${PYTHON_INSTALL_DIR}")
  run_step("import installed Python module" "${PYTHON_EXECUTABLE}"
           "${CMAKE_CURRENT_LIST_DIR}/check_python_module.py" "${prefix}")
  message(STATUS "python module: ${step_output}")
endif()
