file(GLOB DETUNE_SIL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_sil ${DETUNE_SIL_TESTS})
target_link_libraries(test_sil PRIVATE detune_test_main detune_sil)
target_compile_options(test_sil PRIVATE ${DETUNE_CXX_WARNINGS})
target_compile_definitions(test_sil PRIVATE
  DETUNE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
  DETUNE_TEST_OUT="${CMAKE_BINARY_DIR}/test-out"
  DETUNE_CLI="$<TARGET_FILE:detune>")  # log_integrity_test.cpp runs `detune replay` for its exit status
add_dependencies(test_sil detune)
catch_discover_tests(test_sil TEST_PREFIX "sil: ")

# Two processes over UDP multicast, through the real command line.
add_test(NAME "sil: two processes over udpm, alone and two runs at once, give byte-identical logs"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_process_determinism.sh $<TARGET_FILE:detune>
          ${PROJECT_SOURCE_DIR}/sil/scenarios/ch6-s2.toml ${CMAKE_BINARY_DIR}/test-out/two-process)
add_test(NAME "sil: nmea450 over udpm, alone and two runs at once on ports of their own, byte-identical and replayed"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nmea450_determinism.sh $<TARGET_FILE:detune>
          ${PROJECT_SOURCE_DIR}/sil/scenarios/ch6-s3.toml ${CMAKE_BINARY_DIR}/test-out/nmea450-determinism)

# Process faults with real processes: a bridge killed (SIGKILL) and respawned by
# `detune sim`, a plant process killed, a declared plant outage (docs/faults.md).
add_test(NAME "sil: process faults over udpm (bridge killed and respawned, plant killed)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/process_faults_two_process.sh $<TARGET_FILE:detune>
          ${CMAKE_BINARY_DIR}/test-out/process-faults
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The README's table of scenario keys is `detune keys` verbatim.
add_test(NAME "docs: README scenario keys are the schema"
  COMMAND bash -c "diff <(\"$<TARGET_FILE:detune>\" keys) <(sed -n '/scenario-keys:begin/,/scenario-keys:end/p' README.md | sed '1d;$d')"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The golden log replays bit for bit through today's bridge.
add_test(NAME "sil: golden log replays bit for bit"
  COMMAND bash -c "\"$<TARGET_FILE:detune>\" replay tests/data/golden.lcmlog --compare || { echo 'The bridge no longer reproduces tests/data/golden.lcmlog. If the change of behaviour is deliberate, regenerate it with `make golden` and commit it with the change.'; exit 1; }"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# `detune hydrostatics` on the default hull: docs/hull.md's figures
# (scaled DTC at T = 11.8 m: volume ~70,700 m^3, KB ~6.5 m, BM_T ~8.4 m), within
# 0.5 % on the volume (the issue's bound for the simplified mesh) and 0.1 m on the
# lengths; and every bad mesh and argument of issue 12 refused (exit 1, the exact
# message). A missing hull fails (tools/setup.sh prepares it), as any missing input does.
add_test(NAME "sil: detune hydrostatics reports the default hull's figures and refuses bad input"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hydrostatics_cli.sh $<TARGET_FILE:detune>
          ${CMAKE_BINARY_DIR}/test-out/hydrostatics
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The attack suite: a rogue publisher on the run's transport, one run per attack
# (forged commands, a huge-seq MRU, a forged last tick, forged status and
# RUN_CONFIG, replayed genuine messages, a flood), each equal to the unattacked run.
add_executable(rogue_publisher attack/rogue_publisher.cpp)
target_link_libraries(rogue_publisher PRIVATE detune_sil)
target_compile_options(rogue_publisher PRIVATE ${DETUNE_CXX_WARNINGS})
add_test(NAME "sil: attack suite over udpm - no rogue publisher changes a run"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/attack/attack_suite.sh $<TARGET_FILE:detune> $<TARGET_FILE:rogue_publisher>
          ${PROJECT_SOURCE_DIR}/sil/scenarios/ch6-s3.toml ${CMAKE_BINARY_DIR}/test-out/attacks
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("sil: attack suite over udpm - no rogue publisher changes a run" PROPERTIES RUN_SERIAL TRUE)
# The same for sensors.interface = nmea450: a rogue sender on the 61162-450 groups
# (foreign SFIs, replayed n:, bad checksums, a flood), on the standard ports it can find.
add_executable(nmea_rogue attack/nmea_rogue.cpp)
target_link_libraries(nmea_rogue PRIVATE detune_sil)
target_compile_options(nmea_rogue PRIVATE ${DETUNE_CXX_WARNINGS})
add_test(NAME "sil: nmea450 attack suite - no rogue sender on the groups changes a command"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/attack/nmea450_attack_suite.sh $<TARGET_FILE:detune> $<TARGET_FILE:nmea_rogue>
          ${PROJECT_SOURCE_DIR}/sil/scenarios/ch6-s3.toml ${CMAKE_BINARY_DIR}/test-out/nmea450-attacks
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("sil: nmea450 attack suite - no rogue sender on the groups changes a command" PROPERTIES RUN_SERIAL TRUE)

# Outputs complete or saying they are not: write failures (/dev/full, a full tmpfs),
# colliding paths, SIGINT/SIGTERM, a killed bridge, a killed detune sim.
add_test(NAME "sil: outputs over udpm - failed writes, colliding paths, interrupts and killed nodes"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_two_process.sh $<TARGET_FILE:detune>
          ${CMAKE_BINARY_DIR}/test-out/outputs
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# detune nmea listen hears a live nmea450 run on the standard ports (serial: they are the host's).
add_test(NAME "sil: detune nmea listen hears a live nmea450 run's heading sentences, checked"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nmea_listen.sh $<TARGET_FILE:detune> ${CMAKE_BINARY_DIR}/test-out/nmea-listen
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("sil: detune nmea listen hears a live nmea450 run's heading sentences, checked" PROPERTIES RUN_SERIAL TRUE)

# The bridge's parameters are compiled without the plant's headers (sil/CMakeLists.txt,
# detune_bridge_configuration): a probe with that target's include path fails on the plant
# header, and only on it (the firmware's and sil/'s are found first).
add_library(bridge_params_plant_probe OBJECT EXCLUDE_FROM_ALL probe/bridge_params_includes_plant.cpp)
target_include_directories(bridge_params_plant_probe PRIVATE
  $<TARGET_PROPERTY:detune_bridge_configuration,INCLUDE_DIRECTORIES>)
add_test(NAME "sil: the bridge's parameters cannot include a plant header"
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target bridge_params_plant_probe)
set_tests_properties("sil: the bridge's parameters cannot include a plant header" PROPERTIES
  PASS_REGULAR_EXPRESSION "detune/plant/reduced_ship_params.hpp: No such file or directory")

# Processor in the loop (docs/pil.md): ch6-s3 for 250 s with the bridge on the emulated
# Cortex-M7 (the arm build's link image on qemu-system-arm), checked against its host twin,
# replayed in tolerance mode; a non-link image refused. Needs the arm build (its fixture).
add_test(NAME "sil: PIL run on qemu mps2-an500 (ch6-s3 250 s), its host twin, replay in tolerance mode"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pil_run.sh $<TARGET_FILE:detune> ${PROJECT_SOURCE_DIR}/sil/scenarios
          ${CMAKE_BINARY_DIR}/firmware-arm ${CMAKE_BINARY_DIR}/test-out/pil-run ${PROJECT_SOURCE_DIR}/.venv/bin/python
          ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("sil: PIL run on qemu mps2-an500 (ch6-s3 250 s), its host twin, replay in tolerance mode"
  PROPERTIES FIXTURES_REQUIRED detune_firmware_arm_build TIMEOUT 600)
