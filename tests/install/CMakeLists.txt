# The installed package works from a clean consumer project: installs the current build into a
# scratch prefix, configures and builds tests/install/consumer against it with
# find_package(certgrasp), and runs the consumer (exact Q^2 of the cross-polytope == 1/6).
# Added from the top-level CMakeLists.txt (installing does not rebuild: ctest runs after the build).
set(_certgrasp_python_dir "")
if(CERTGRASP_BUILD_PYTHON)
  set(_certgrasp_python_dir "${CERTGRASP_PYTHON_INSTALL_DIR}")
endif()
add_test(NAME install_consumer
         COMMAND "${CMAKE_COMMAND}"
                 "-DCERTGRASP_BUILD_DIR=${PROJECT_BINARY_DIR}"
                 "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
                 "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
                 "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
                 "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
                 "-DSANITIZE=${CERTGRASP_SANITIZE}"
                 "-DPYTHON_EXECUTABLE=${Python_EXECUTABLE}"
                 "-DPYTHON_INSTALL_DIR=${_certgrasp_python_dir}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 LABELS install)

# certgrasp as a subdirectory of another project (configure only: tests/install/subdirectory).
add_test(NAME install_subdirectory
         COMMAND "${CMAKE_COMMAND}" --fresh -S "${CMAKE_CURRENT_SOURCE_DIR}/subdirectory"
                 -B "${CMAKE_CURRENT_BINARY_DIR}/subdirectory-test" -G "${CMAKE_GENERATOR}"
                 "-DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}" "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
                 "-DCERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
set_tests_properties(install_subdirectory PROPERTIES TIMEOUT 300 LABELS install)
