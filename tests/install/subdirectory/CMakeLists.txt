# A project that adds certgrasp with add_subdirectory (as FetchContent does); configured, not
# built, by the CTest test install_subdirectory (tests/install/CMakeLists.txt). certgrasp must
# offer certgrasp::certgrasp, leave its tests, benchmarks and paper programs off, and keep the
# consumer's (here empty) build type.
cmake_minimum_required(VERSION 3.25)
project(certgrasp_subdirectory_consumer LANGUAGES C CXX)

if(NOT CERTGRASP_SOURCE_DIR)
  message(FATAL_ERROR "give -DCERTGRASP_SOURCE_DIR=<the certgrasp source tree>")
endif()
add_subdirectory("${CERTGRASP_SOURCE_DIR}" certgrasp)

if(NOT TARGET certgrasp::certgrasp)
  message(FATAL_ERROR "certgrasp::certgrasp is not defined by add_subdirectory")
endif()
foreach(option CERTGRASP_BUILD_TESTS CERTGRASP_BUILD_BENCHMARKS CERTGRASP_BUILD_PAPERS)
  if(${option})
    message(FATAL_ERROR "${option} is ON in a project that only uses certgrasp")
  endif()
endforeach()
if(CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "certgrasp set the consumer's build type to '${CMAKE_BUILD_TYPE}'")
endif()

add_executable(certgrasp_consumer ../consumer/main.cpp)
target_link_libraries(certgrasp_consumer PRIVATE certgrasp::certgrasp)
