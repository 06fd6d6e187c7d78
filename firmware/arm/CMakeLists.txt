# Cortex-M7 build of the bridge firmware: a standalone project, configured with
# the toolchain file beside it (the host build never sees it):
#   cmake -S firmware/arm -B build/firmware-arm -G Ninja --toolchain firmware/arm/cortex-m7.cmake
#   cmake --build build/firmware-arm
# `make firmware-arm` / tools/firmware_arm.sh do both. It compiles every
# firmware/src/**/*.c (globbed: new modules are picked up), links a tiny image
# (linker script stm32h7.ld, entry main.c) with a map, then after the link:
#   - check_map.py fails if the map names any heap, printf or exception
#     machinery, or if the image has initialised/zeroed data (there is no
#     start-up code to set it up);
#   - stack_report.py prints the worst-case stack of dtn_bridge_step() from
#     the compiler's -fcallgraph-info=su graphs (.ci, which carry the
#     -fstack-usage figures), with the library functions it reaches (libm,
#     libgcc) measured from the linked image's disassembly, into
#     stack_report.txt, and fails above the stack the linker script reserves.
# build.sh prints arm-none-eabi-size and the stack report after the build.
# Generated sources (the CasADi NMPC solver written into the host build tree)
# are compiled in when the host build has made them, else left out (below).
cmake_minimum_required(VERSION 3.22)
project(detune_firmware_arm LANGUAGES C)

if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_C_COMPILER MATCHES "arm-none-eabi")
  message(FATAL_ERROR "configure with --toolchain ${CMAKE_CURRENT_SOURCE_DIR}/cortex-m7.cmake")
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_MINSIZEREL "-Os")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The firmware tree to build (default: the one this directory is in).
get_filename_component(fw_default ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(DTN_FIRMWARE_DIR ${fw_default} CACHE PATH "firmware/ tree to compile")
set(fw ${DTN_FIRMWARE_DIR})
file(GLOB_RECURSE fw_sources CONFIGURE_DEPENDS ${fw}/src/*.c)
list(SORT fw_sources)
# Generated firmware sources (the CasADi NMPC solver that firmware/CMakeLists.txt
# writes into the HOST build tree, <build>/generated/mpc): compiled in when
# DTN_GENERATED_MPC_DIR points at them (build.sh passes the host build's), with
# the CPU/code-generation flags but not our warning set (CasADi's code);
# otherwise every firmware source that includes a generated dtn_mpc_ header is
# left out of this build and named.
set(DTN_GENERATED_MPC_DIR "" CACHE PATH "host build's generated/mpc directory (optional)")
set(fw_generated "")
if(DTN_GENERATED_MPC_DIR AND EXISTS "${DTN_GENERATED_MPC_DIR}/dtn_mpc_solver.c")
  set(fw_generated "${DTN_GENERATED_MPC_DIR}/dtn_mpc_solver.c")
  message(STATUS "firmware-arm: with the generated NMPC solver from ${DTN_GENERATED_MPC_DIR}")
else()
  foreach(src IN LISTS fw_sources)
    file(STRINGS ${src} gen_includes REGEX "#include \"dtn_mpc_")
    if(gen_includes)
      list(REMOVE_ITEM fw_sources ${src})
      message(STATUS "firmware-arm: left out ${src} (needs the generated NMPC solver, not built here)")
    endif()
  endforeach()
endif()

# Largest stack frame any single function may have (-Wstack-usage, an error):
# half the reserved stack, so that one function alone cannot eat it; it also
# makes any variable-size (VLA/alloca) frame an error. The matrix exponential
# of the EKF is the largest today (~4 KiB of local matrices).
set(DTN_ARM_MAX_FRAME 8192)
# Must match __stack_size in stm32h7.ld.
set(DTN_ARM_STACK_BYTES 16384)

set(warnings
  -Wall -Wextra -Werror -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef -Wvla -fno-common
  -Wstack-usage=${DTN_ARM_MAX_FRAME})
set(codegen
  -ffreestanding -fno-exceptions -fno-unwind-tables -fno-asynchronous-unwind-tables
  -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
  # No a*b+c contracted into one FMA: the host build (x86-64, -std=c11) rounds every product,
  # and so must the Cortex-M7 for the PIL target to compute the host's numbers. GCC's ISO C
  # mode (-std=c11) already means off; said here so that no flag change turns it on.
  -ffp-contract=off)

add_library(detune_firmware_arm STATIC ${fw_sources} ${fw_generated})
target_include_directories(detune_firmware_arm PUBLIC ${fw}/include)
target_compile_options(detune_firmware_arm PRIVATE ${codegen})
set_property(SOURCE ${fw_sources} APPEND PROPERTY COMPILE_OPTIONS ${warnings})
if(fw_generated)
  target_include_directories(detune_firmware_arm PUBLIC ${DTN_GENERATED_MPC_DIR})
  set_property(SOURCE ${fw_generated} APPEND PROPERTY COMPILE_OPTIONS -w)
endif()

set(image detune_firmware_arm.elf)
set(map ${CMAKE_CURRENT_BINARY_DIR}/detune_firmware_arm.map)
add_executable(detune_image main.c)
set_target_properties(detune_image PROPERTIES OUTPUT_NAME ${image} SUFFIX "")
# The entry holds all bridge memory in its own frame (no .data/.bss): its
# frame limit is the reserved stack, not the per-function one.
target_compile_options(detune_image PRIVATE ${warnings} ${codegen} -Wstack-usage=${DTN_ARM_STACK_BYTES})
target_link_libraries(detune_image PRIVATE detune_firmware_arm m)
target_link_options(detune_image PRIVATE
  -nostartfiles -T ${CMAKE_CURRENT_SOURCE_DIR}/stm32h7.ld
  -Wl,--gc-sections -Wl,-Map=${map} -Wl,--cref -Wl,--no-warn-rwx-segments)
set_property(TARGET detune_image APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stm32h7.ld)

# The same entry linked with the whole firmware library kept (no
# --gc-sections): every module is in it, also those not yet composed into
# dtn_bridge_step, so the map check covers all firmware code and the stack
# report can give every dtn_*_step.
add_executable(detune_image_all main.c)
set_target_properties(detune_image_all PROPERTIES OUTPUT_NAME detune_firmware_arm_all.elf SUFFIX "")
target_compile_options(detune_image_all PRIVATE ${warnings} ${codegen} -Wstack-usage=${DTN_ARM_STACK_BYTES})
target_link_libraries(detune_image_all PRIVATE
  -Wl,--whole-archive detune_firmware_arm -Wl,--no-whole-archive m)
target_link_options(detune_image_all PRIVATE
  -nostartfiles -T ${CMAKE_CURRENT_SOURCE_DIR}/stm32h7.ld
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/detune_firmware_arm_all.map -Wl,--no-warn-rwx-segments)
set_property(TARGET detune_image_all APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stm32h7.ld)
add_dependencies(detune_image_all detune_image)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_custom_command(TARGET detune_image POST_BUILD
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_map.py
          --map ${map} --elf $<TARGET_FILE:detune_image> --nm ${CMAKE_NM}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stack_report.py
          --objdump ${CMAKE_OBJDUMP} --elf $<TARGET_FILE:detune_image>
          --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/detune_firmware_arm.dir
          --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/detune_image.dir --root dtn_bridge_step --root Reset_Handler
          --limit ${DTN_ARM_STACK_BYTES} --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/stack_report.txt
  COMMENT "Cortex-M7 image: map check, stack report"
  VERBATIM)
add_custom_command(TARGET detune_image_all POST_BUILD
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_map.py
          --map ${CMAKE_CURRENT_BINARY_DIR}/detune_firmware_arm_all.map
          --elf $<TARGET_FILE:detune_image_all> --nm ${CMAKE_NM}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stack_report.py
          --objdump ${CMAKE_OBJDUMP} --elf $<TARGET_FILE:detune_image_all>
          --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/detune_firmware_arm.dir --all-steps
          --limit ${DTN_ARM_STACK_BYTES} --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/stack_report_all.txt
  COMMENT "Cortex-M7 image with every module: map check, stack of every dtn_*_step"
  VERBATIM)

# The PIL images on ARM's MPS2 AN500 (qemu-system-arm -M mps2-an500), board code of mps2_an500/:
#   detune_pil_mps2_an500.elf       the boot check (tests/embedded: "PIL boot", issue 16's first step)
#   detune_pil_link_mps2_an500.elf  the serial link (pil_main.c, detune/link.h): THE PIL target
# Both map-checked (check_map.py: no heap, printf, exceptions; the entry's only .bss its statics).
set(pil_dir ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500)
set(pil_board ${pil_dir}/startup.c ${pil_dir}/cmsdk_uart.c ${pil_dir}/semihosting.c)
foreach(pil boot link)
  if(pil STREQUAL "boot")
    set(pil_name detune_pil_mps2_an500)
    set(pil_sources ${pil_dir}/boot_main.c ${pil_dir}/boot_check.c)
  else()
    set(pil_name detune_pil_link_mps2_an500)
    set(pil_sources ${pil_dir}/pil_main.c ${pil_dir}/cmsdk_timer.c)
  endif()
  add_executable(detune_pil_${pil} ${pil_board} ${pil_sources})
  set_target_properties(detune_pil_${pil} PROPERTIES OUTPUT_NAME ${pil_name}.elf SUFFIX "")
  target_compile_options(detune_pil_${pil} PRIVATE ${warnings} ${codegen})
  target_link_libraries(detune_pil_${pil} PRIVATE detune_firmware_arm m)
  target_link_options(detune_pil_${pil} PRIVATE
    -nostartfiles -T ${pil_dir}/mps2_an500.ld -Wl,--gc-sections
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${pil_name}.map -Wl,--no-warn-rwx-segments)
  set_property(TARGET detune_pil_${pil} APPEND PROPERTY LINK_DEPENDS ${pil_dir}/mps2_an500.ld)
  add_custom_command(TARGET detune_pil_${pil} POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_map.py
            --map ${CMAKE_CURRENT_BINARY_DIR}/${pil_name}.map --elf $<TARGET_FILE:detune_pil_${pil}> --nm ${CMAKE_NM}
    COMMENT "PIL image ${pil_name}.elf: map check"
    VERBATIM)
endforeach()
# The link image with a 16-byte receive ring: the PIL test's stream overfills it, so the UART's
# back-pressure (cmsdk_uart.c) is exercised; it must answer as the default image does.
add_executable(detune_pil_link_ring16 ${pil_board} ${pil_dir}/pil_main.c ${pil_dir}/cmsdk_timer.c)
set_target_properties(detune_pil_link_ring16 PROPERTIES OUTPUT_NAME detune_pil_link_ring16_mps2_an500.elf SUFFIX "")
target_compile_options(detune_pil_link_ring16 PRIVATE ${warnings} ${codegen})
target_compile_definitions(detune_pil_link_ring16 PRIVATE DTN_CMSDK_UART_RX_RING=16u)
target_link_libraries(detune_pil_link_ring16 PRIVATE detune_firmware_arm m)
target_link_options(detune_pil_link_ring16 PRIVATE
  -nostartfiles -T ${pil_dir}/mps2_an500.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments)
set_property(TARGET detune_pil_link_ring16 APPEND PROPERTY LINK_DEPENDS ${pil_dir}/mps2_an500.ld)
