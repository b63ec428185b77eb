find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per public header (tests/<path>_test.cpp mirrors include/certgrasp/<path>.hpp),
# plus oracle helpers in tests/oracle/ (independent implementations used only as references).
file(GLOB_RECURSE CERTGRASP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB_RECURSE CERTGRASP_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/*.cpp)
add_executable(certgrasp_tests ${CERTGRASP_TEST_SOURCES} ${CERTGRASP_ORACLE_SOURCES})
target_include_directories(certgrasp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(certgrasp_tests PRIVATE certgrasp nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(certgrasp_tests PRIVATE
  CERTGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CERTGRASP_CLI="$<TARGET_FILE:certgrasp_cli>"
  CERTGRASP_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test-data")
add_dependencies(certgrasp_tests certgrasp_cli)
gtest_discover_tests(certgrasp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
