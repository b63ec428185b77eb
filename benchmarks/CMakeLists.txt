find_package(benchmark REQUIRED)
file(GLOB CERTGRASP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${CERTGRASP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE certgrasp benchmark::benchmark)
endforeach()

# Linearisation-error study for papers/linearisation.md; a plain program, not a test.
add_executable(linearisation linearisation/linearisation.cpp)
target_link_libraries(linearisation PRIVATE certgrasp)
