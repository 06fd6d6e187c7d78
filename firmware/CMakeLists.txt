# The bridge firmware: freestanding C11, no heap, no I/O, no mutable globals.
file(GLOB_RECURSE DETUNE_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
set(DETUNE_FIRMWARE_WARNINGS
  -Wall -Wextra -Werror -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef -Wvla -fno-common)

add_library(detune_firmware STATIC ${DETUNE_FIRMWARE_SOURCES})
target_include_directories(detune_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(detune_firmware PRIVATE ${DETUNE_FIRMWARE_WARNINGS})
target_link_libraries(detune_firmware PUBLIC m)

# The same sources in single precision (dtn_real_t = float), built with every
# build so the float configuration stays warning-free; the symbol check in
# tests/ looks at it too.
add_library(detune_firmware_float STATIC ${DETUNE_FIRMWARE_SOURCES})
target_include_directories(detune_firmware_float PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(detune_firmware_float PUBLIC DTN_REAL_IS_FLOAT)
target_compile_options(detune_firmware_float PRIVATE ${DETUNE_FIRMWARE_WARNINGS})
target_link_libraries(detune_firmware_float PUBLIC m)

# The NMPC solver (control/mpc.c, thesis Section 7.3) is generated at build
# time by tools/mpc_codegen.py with CasADi (pinned in tools/requirements.txt)
# into the build tree, and compiled into both firmware libraries. Horizons,
# sample time and SQP iterations are generation-time parameters.
set(DETUNE_MPC_N 10 CACHE STRING "NMPC prediction horizon (samples)")
set(DETUNE_MPC_M 3 CACHE STRING "NMPC control horizon (moves)")
set(DETUNE_MPC_TS 12.0 CACHE STRING "NMPC sample time (s)")
set(DETUNE_MPC_MAX_ITER 2 CACHE STRING "NMPC SQP iterations per solve (real-time iterations)")
find_program(DETUNE_CODEGEN_PYTHON NAMES python3 python
             HINTS ${CMAKE_SOURCE_DIR}/.venv/bin NO_DEFAULT_PATH)
if(NOT DETUNE_CODEGEN_PYTHON)
  find_program(DETUNE_CODEGEN_PYTHON NAMES python3 python REQUIRED)
endif()
set(DETUNE_MPC_GEN_DIR ${CMAKE_BINARY_DIR}/generated/mpc)
add_custom_command(
  OUTPUT ${DETUNE_MPC_GEN_DIR}/dtn_mpc_solver.c ${DETUNE_MPC_GEN_DIR}/dtn_mpc_dims.h
  COMMAND ${DETUNE_CODEGEN_PYTHON} ${CMAKE_SOURCE_DIR}/tools/mpc_codegen.py
          --out ${DETUNE_MPC_GEN_DIR} --N ${DETUNE_MPC_N} --M ${DETUNE_MPC_M}
          --Ts ${DETUNE_MPC_TS} --max-iter ${DETUNE_MPC_MAX_ITER}
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/mpc_codegen.py
  COMMENT "Generating the NMPC solver with CasADi (tools/mpc_codegen.py)"
  VERBATIM)
# Generated code is not held to the firmware's warning flags (it is CasADi's);
# it computes in double in both builds.
set_source_files_properties(${DETUNE_MPC_GEN_DIR}/dtn_mpc_solver.c PROPERTIES
  GENERATED TRUE COMPILE_OPTIONS "-w")
foreach(lib detune_firmware detune_firmware_float)
  target_sources(${lib} PRIVATE ${DETUNE_MPC_GEN_DIR}/dtn_mpc_solver.c ${DETUNE_MPC_GEN_DIR}/dtn_mpc_dims.h)
  target_include_directories(${lib} PUBLIC ${DETUNE_MPC_GEN_DIR})
endforeach()
