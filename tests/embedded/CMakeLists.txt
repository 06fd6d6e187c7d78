# Embedded-grade proof of the firmware (issue 7): Cortex-M7 cross build,
# zero allocations in the bridge cycle, MISRA C 2012 (cppcheck), float-vs-
# double drift, libFuzzer targets.
get_filename_component(detune_top ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Cortex-M7 build (firmware/arm/build.sh, = `make firmware-arm`): warnings as
# errors, link-map check, size, worst-case stack of dtn_bridge_step().
add_test(NAME "embedded: firmware-arm (Cortex-M7 build, link map, size, stack)"
         COMMAND bash ${detune_top}/firmware/arm/build.sh ${CMAKE_BINARY_DIR}/firmware-arm)
set_tests_properties("embedded: firmware-arm (Cortex-M7 build, link map, size, stack)"
                     PROPERTIES TIMEOUT 300 FIXTURES_SETUP detune_firmware_arm_build)

# The PIL image of that build boots on qemu-system-arm -M mps2-an500 and reports what the host
# build of the same boot check reports (firmware/arm/mps2_an500/, issue 16's first step).
add_executable(boot_check_host boot_check_host.c ${detune_top}/firmware/arm/mps2_an500/boot_check.c)
target_include_directories(boot_check_host PRIVATE ${detune_top}/firmware/arm/mps2_an500)
target_link_libraries(boot_check_host PRIVATE detune_firmware)
add_test(NAME "embedded: PIL boot: the bridge image runs on the emulated Cortex-M7 (qemu mps2-an500) as on the host"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pil_boot.sh ${CMAKE_BINARY_DIR}/firmware-arm $<TARGET_FILE:boot_check_host>)
set_tests_properties("embedded: PIL boot: the bridge image runs on the emulated Cortex-M7 (qemu mps2-an500) as on the host"
                     PROPERTIES TIMEOUT 180 FIXTURES_REQUIRED detune_firmware_arm_build)

# Zero allocations from the first dtn_bridge_step on (see the source for how).
add_library(detune_alloc_probe STATIC alloc_probe.c)
add_executable(test_zero_alloc zero_alloc_test.cpp)
target_link_libraries(test_zero_alloc PRIVATE detune_test_main detune_firmware detune_plant detune_alloc_probe)
# -fno-builtin: the self-test's malloc/free pairs must stay calls (GCC may elide them).
target_compile_options(test_zero_alloc PRIVATE ${DETUNE_CXX_WARNINGS} -fno-builtin)
target_link_options(test_zero_alloc PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)
catch_discover_tests(test_zero_alloc)

# The float firmware with epoch timestamps (its time differences must be taken in integers).
add_executable(test_float_epoch_time float_epoch_time_test.cpp)
target_link_libraries(test_float_epoch_time PRIVATE detune_test_main detune_firmware_float)
target_compile_options(test_float_epoch_time PRIVATE ${DETUNE_CXX_WARNINGS})
catch_discover_tests(test_float_epoch_time)

# The closed loop of closed_loop.hpp (reduced ship + bridge, no LCM), for the
# drift test and the bridge-cycle benchmark (tools/callgrind_driver.cpp).
add_library(detune_closed_loop INTERFACE)
target_include_directories(detune_closed_loop INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(detune_closed_loop INTERFACE detune_plant)

# Float build drift: the same closed loops with the double and the float
# firmware in two executables (the two builds share symbol names), compared.
foreach(prec double float)
  add_executable(drift_driver_${prec} drift_driver.cpp)
  target_compile_options(drift_driver_${prec} PRIVATE ${DETUNE_CXX_WARNINGS})
  target_link_libraries(drift_driver_${prec} PRIVATE detune_closed_loop)
endforeach()
target_link_libraries(drift_driver_double PRIVATE detune_firmware)
target_link_libraries(drift_driver_float PRIVATE detune_firmware_float)
add_executable(float_drift_check float_drift_check.cpp)
target_compile_options(float_drift_check PRIVATE ${DETUNE_CXX_WARNINGS})
add_test(NAME "embedded: float firmware drift from double, Chapter 6 and 7 scenarios"
         COMMAND float_drift_check $<TARGET_FILE:drift_driver_double> $<TARGET_FILE:drift_driver_float>
                 ${CMAKE_CURRENT_BINARY_DIR})

# MISRA C 2012 (cppcheck's addon) on firmware/: fails on any finding that is
# not a deviation listed in firmware/misra-suppressions.txt and justified in
# firmware/MISRA-deviations.md.
add_test(NAME "embedded: MISRA C 2012 (cppcheck addon) on firmware/"
         COMMAND bash ${detune_top}/tools/misra_check.sh ${CMAKE_BINARY_DIR}/misra)
set_tests_properties("embedded: MISRA C 2012 (cppcheck addon) on firmware/" PROPERTIES TIMEOUT 300)

# libFuzzer targets (tests/fuzz/), in their own clang build under
# <build>/fuzz (tools/fuzz.sh), each run from its committed seed corpus for a
# bounded time: no crash, no sanitizer report, no violated property.
set(fuzz_dir ${CMAKE_BINARY_DIR}/fuzz)
set(DETUNE_FUZZ_SECONDS 40 CACHE STRING "seconds per fuzz target in ctest")
add_test(NAME "embedded: fuzz targets build (clang, libFuzzer + ASan + UBSan)"
         COMMAND ${CMAKE_COMMAND} -E env lcm_DIR=${lcm_DIR} bash ${detune_top}/tools/fuzz.sh build ${fuzz_dir})
set_tests_properties("embedded: fuzz targets build (clang, libFuzzer + ASan + UBSan)"
                     PROPERTIES FIXTURES_SETUP detune_fuzz_build TIMEOUT 600)
foreach(target_and_name "fuzz_lcm_decode;every LCM decoder" "fuzz_bridge_inputs;bridge input path into dtn_bridge_step"
       "fuzz_scenario_load;scenario loader" "fuzz_log_reader;log reader and verifier of detune replay"
       "fuzz_mesh_load;STL/OBJ mesh loader and hydrostatics"
       "fuzz_nmea;NMEA 0183 and 61162-450 parser and writers")
  list(GET target_and_name 0 target)
  list(GET target_and_name 1 what)
  set(name "embedded: fuzz ${what} (${DETUNE_FUZZ_SECONDS} s)")
  add_test(NAME "${name}"
           COMMAND ${CMAKE_COMMAND} -E env FUZZ_SEED=1 bash ${detune_top}/tools/fuzz.sh run ${target} ${DETUNE_FUZZ_SECONDS} ${fuzz_dir})
  set_tests_properties("${name}" PROPERTIES FIXTURES_REQUIRED detune_fuzz_build TIMEOUT 300)
endforeach()

# The serial link's configuration block carries every parameter (docs/pil.md): its field table
# (firmware/src/link/config_fields.h) against clang's record layout of dtn_link_config_t.
find_program(DETUNE_CLANG NAMES clang clang-14)
if(NOT DETUNE_CLANG)
  set(DETUNE_CLANG clang) # the test then fails, naming it
endif()
add_executable(link_config_table link_config_table.c)
target_link_libraries(link_config_table PRIVATE detune_firmware)
add_test(NAME "firmware: link config table covers every field of dtn_link_config_t"
         COMMAND ${DETUNE_CODEGEN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/link_config_table_check.py ${DETUNE_CLANG}
                 $<TARGET_FILE:link_config_table> ${detune_top}/firmware/include ${CMAKE_BINARY_DIR}/generated/mpc)

# The PIL test (docs/pil.md): the serial-link image on qemu against the same link on the host,
# 600 cycles of a rolling ship (pil_link_test.cpp).
find_program(DETUNE_QEMU_ARM qemu-system-arm)
if(NOT DETUNE_QEMU_ARM)
  set(DETUNE_QEMU_ARM qemu-system-arm) # the test then fails, naming it
endif()
add_executable(pil_link_test pil_link_test.cpp)
target_compile_options(pil_link_test PRIVATE ${DETUNE_CXX_WARNINGS})
target_link_libraries(pil_link_test PRIVATE detune_firmware)
set(pil_link_work ${CMAKE_CURRENT_BINARY_DIR}/pil_link)
file(MAKE_DIRECTORY ${pil_link_work})
add_test(NAME "embedded: PIL link: the serial-link image on qemu mps2-an500 answers 600 cycles as the host link, and cycles by itself in real time"
         COMMAND pil_link_test ${DETUNE_QEMU_ARM} ${CMAKE_BINARY_DIR}/firmware-arm/detune_pil_link_mps2_an500.elf
                 ${pil_link_work} 600)
set_tests_properties("embedded: PIL link: the serial-link image on qemu mps2-an500 answers 600 cycles as the host link, and cycles by itself in real time"
                     PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED detune_firmware_arm_build)
# The same on the image with a 16-byte receive ring (firmware/arm/CMakeLists.txt): the stream overfills
# it, so every byte must come through the UART's back-pressure (a dropped byte would break a line:
# a framing count or a differing sentence fails the test).
set(pil_ring16_work ${CMAKE_CURRENT_BINARY_DIR}/pil_link_ring16)
file(MAKE_DIRECTORY ${pil_ring16_work})
add_test(NAME "embedded: PIL link, 16-byte receive ring: back-pressure loses no byte (100 cycles as the host link)"
         COMMAND pil_link_test ${DETUNE_QEMU_ARM} ${CMAKE_BINARY_DIR}/firmware-arm/detune_pil_link_ring16_mps2_an500.elf
                 ${pil_ring16_work} 100)
set_tests_properties("embedded: PIL link, 16-byte receive ring: back-pressure loses no byte (100 cycles as the host link)"
                     PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED detune_firmware_arm_build)

# The serial link in the float firmware: the block's doubles read and refused as a float build must.
add_executable(test_link_float link_float_test.cpp)
target_link_libraries(test_link_float PRIVATE detune_test_main detune_firmware_float)
target_compile_options(test_link_float PRIVATE ${DETUNE_CXX_WARNINGS})
catch_discover_tests(test_link_float)
