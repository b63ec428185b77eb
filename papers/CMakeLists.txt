# The C++ program of the linearisation study (papers/run_linearisation.sh); a plain program, not a
# test or a benchmark.
add_executable(linearisation linearisation/linearisation.cpp)
target_link_libraries(linearisation PRIVATE certgrasp)
