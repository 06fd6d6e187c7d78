# Embedded-grade proof of the firmware (issue 7): Cortex-M7 cross build,
# zero allocations in the bridge cycle, MISRA C 2012 (cppcheck), float-vs-
# double drift, libFuzzer targets.
get_filename_component(detune_top ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Cortex-M7 build (firmware/arm/build.sh, = `make firmware-arm`): warnings as
# errors, link-map check, size, worst-case stack of dtn_bridge_step().
add_test(NAME "embedded: firmware-arm (Cortex-M7 build, link map, size, stack)"
         COMMAND bash ${detune_top}/firmware/arm/build.sh ${CMAKE_BINARY_DIR}/firmware-arm)
set_tests_properties("embedded: firmware-arm (Cortex-M7 build, link map, size, stack)"
                     PROPERTIES TIMEOUT 300)

# Zero allocations from the first dtn_bridge_step on (see the source for how).
add_library(detune_alloc_probe STATIC alloc_probe.c)
add_executable(test_zero_alloc zero_alloc_test.cpp)
target_link_libraries(test_zero_alloc PRIVATE detune_test_main detune_firmware detune_plant detune_alloc_probe)
target_compile_options(test_zero_alloc PRIVATE ${DETUNE_CXX_WARNINGS} -fno-builtin)
target_link_options(test_zero_alloc PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)
catch_discover_tests(test_zero_alloc)
