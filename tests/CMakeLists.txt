find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per public header (tests/<path>_test.cpp mirrors include/certgrasp/<path>.hpp),
# plus oracle helpers in tests/oracle/ (independent implementations used only as references) and
# shared fixtures in tests/support/ (scratch directories, the CLI runner, wrench sets).
file(GLOB_RECURSE CERTGRASP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB_RECURSE CERTGRASP_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/*.cpp)
file(GLOB CERTGRASP_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(certgrasp_tests ${CERTGRASP_TEST_SOURCES} ${CERTGRASP_ORACLE_SOURCES} ${CERTGRASP_TEST_SUPPORT_SOURCES})
target_include_directories(certgrasp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)  # tests of internal headers
# cddlib in GMP rationals (Debian libcdd-dev: libcddgmp + cddlib/cdd.h), for the oracle in
# tests/oracle/cdd_hull.cpp only. Only libcddgmp is linked: libcdd (double) exports the same dd_*
# symbol names with another ABI.
find_path(CDD_INCLUDE_DIR NAMES cddlib/cdd.h)
find_library(CDD_GMP_LIBRARY NAMES cddgmp)
if(NOT CDD_INCLUDE_DIR OR NOT CDD_GMP_LIBRARY)
  message(FATAL_ERROR "cddlib (GMP variant) not found: the tests need cddlib/cdd.h and libcddgmp "
                      "(Debian: apt-get install libcdd-dev, or run scripts/install-deps.sh)")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/oracle/cdd_hull.cpp PROPERTIES COMPILE_DEFINITIONS GMPRATIONAL)
target_include_directories(certgrasp_tests SYSTEM PRIVATE ${CDD_INCLUDE_DIR})
target_link_libraries(certgrasp_tests PRIVATE certgrasp nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
                      ${CDD_GMP_LIBRARY})
target_compile_definitions(certgrasp_tests PRIVATE
  CERTGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CERTGRASP_CLI="$<TARGET_FILE:certgrasp_cli>"
  CERTGRASP_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test-data")
add_dependencies(certgrasp_tests certgrasp_cli)
gtest_discover_tests(certgrasp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
