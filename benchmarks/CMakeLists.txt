find_package(benchmark REQUIRED)
file(GLOB CERTGRASP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${CERTGRASP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE certgrasp benchmark::benchmark)
  # quality_benchmark times the qhull run itself (src/hull/qhull_run.hpp, an internal header).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
