# Benchmarks (`make bench`, tools/bench.py): never timed assertions, and not in ctest except
# the smoke run at the end, which only checks that the figures are produced.
get_filename_component(detune_top ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Callgrind driver (tools/callgrind_bridge.sh): the Chapter 7 modules on the 3-DOF ship of
# tests/firmware, and the whole bridge cycle per law in the closed loop of tests/embedded.
add_executable(callgrind_driver ${detune_top}/tools/callgrind_driver.cpp)
target_include_directories(callgrind_driver PRIVATE ${detune_top}/tests/firmware)
target_link_libraries(callgrind_driver PRIVATE detune_firmware detune_closed_loop)
target_compile_options(callgrind_driver PRIVATE ${DETUNE_CXX_WARNINGS})

# LCM lockstep round trip between two processes (plant and bridge roles), udpm on loopback.
if(TARGET detune_sil)
  add_executable(bench_lcm bench_lcm.cpp)
  target_link_libraries(bench_lcm PRIVATE detune_sil)
  target_compile_options(bench_lcm PRIVATE ${DETUNE_CXX_WARNINGS})
endif()

# The bench script in its smoke mode (tiny repetitions): every figure is produced, finite and
# positive. The figures themselves are not judged (contended CI machines).
set(detune_python ${detune_top}/.venv/bin/python)
if(NOT EXISTS ${detune_python})
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(detune_python ${Python3_EXECUTABLE})
endif()
add_test(NAME "bench: tools/bench.py --smoke writes every figure of bench.json"
         COMMAND ${detune_python} -m detune_tools.bench --smoke --build ${CMAKE_BINARY_DIR}
                 --out ${CMAKE_BINARY_DIR}/bench-smoke)
# Its target figures run the PIL image (tests/embedded: the firmware-arm build).
set_tests_properties("bench: tools/bench.py --smoke writes every figure of bench.json" PROPERTIES TIMEOUT 180
                     RUN_SERIAL TRUE FIXTURES_REQUIRED detune_firmware_arm_build)

# Plant benchmark (Google Benchmark, Debian libbenchmark-dev).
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
