# A tiny project that uses the installed certgrasp package (tests/install/run_install_test.cmake).
cmake_minimum_required(VERSION 3.20)
project(certgrasp_consumer LANGUAGES CXX)

find_package(certgrasp 0.1 REQUIRED)

add_executable(certgrasp_consumer main.cpp)
target_link_libraries(certgrasp_consumer PRIVATE certgrasp::certgrasp)
