# Plant benchmark (Google Benchmark, Debian libbenchmark-dev): `make bench`.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found (libbenchmark-dev): bench_plant is not built")
  return()
endif()
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE detune_plant benchmark::benchmark)
target_compile_options(bench_plant PRIVATE ${DETUNE_CXX_WARNINGS})
# The transcendental floor is measured with the same kernels and flags as the model.
set_source_files_properties(bench_plant.cpp PROPERTIES COMPILE_OPTIONS "-O3")
