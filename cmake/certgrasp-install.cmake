# Install rules and the exported CMake package (included from the top-level CMakeLists.txt).
#
#   cmake --install build --prefix /opt/certgrasp
#
# installs include/certgrasp/, lib/libcertgrasp.a, bin/certgrasp and
# lib/cmake/certgrasp/{certgrasp-config,certgrasp-config-version,certgrasp-targets}.cmake, so
# that another project can do find_package(certgrasp) and link certgrasp::certgrasp.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CERTGRASP_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/certgrasp"
    CACHE STRING "Where the certgrasp CMake package files are installed (relative to the prefix)")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/certgrasp" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS certgrasp EXPORT certgrasp-targets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# The command-line tool (target certgrasp_cli, file name certgrasp).
install(TARGETS certgrasp_cli EXPORT certgrasp-targets RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(EXPORT certgrasp-targets NAMESPACE certgrasp:: FILE certgrasp-targets.cmake
        DESTINATION "${CERTGRASP_INSTALL_CMAKEDIR}")

get_target_property(_certgrasp_type certgrasp TYPE)
if(_certgrasp_type STREQUAL "STATIC_LIBRARY")
  set(CERTGRASP_CONFIG_STATIC ON)
else()
  set(CERTGRASP_CONFIG_STATIC OFF)
endif()
# The minimum versions the top-level CMakeLists.txt asks for.
set(CERTGRASP_CGAL_MIN_VERSION 5.5)
set(CERTGRASP_EIGEN3_MIN_VERSION 3.3)
set(CERTGRASP_NLOHMANN_JSON_MIN_VERSION 3)
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/certgrasp-config.cmake.in"
                              "${PROJECT_BINARY_DIR}/cmake/certgrasp-config.cmake"
                              INSTALL_DESTINATION "${CERTGRASP_INSTALL_CMAKEDIR}")
# 0.x: only the same minor version is API compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/cmake/certgrasp-config-version.cmake"
                                 VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/cmake/certgrasp-config.cmake"
              "${PROJECT_BINARY_DIR}/cmake/certgrasp-config-version.cmake"
        DESTINATION "${CERTGRASP_INSTALL_CMAKEDIR}")
