# The software-in-the-loop layer: the only code that touches LCM.
find_package(lcm 1.5 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLIB2 REQUIRED IMPORTED_TARGET glib-2.0)
if(NOT TARGET GLib2::glib)
  add_library(GLib2::glib ALIAS PkgConfig::GLIB2)
endif()
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)

add_subdirectory(lcmtypes)

pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

add_library(detune_sil STATIC
  auth/run_key.cpp
  auth/authenticator.cpp
  nodes/bus.cpp
  nodes/sequence_gate.cpp
  nodes/stop_request.cpp
  nodes/run_config.cpp
  cli/output_paths.cpp
  cli/node_commands.cpp
  scenario/bridge_config_file.cpp
  scenario/keyed_toml.cpp
  scenario/schema.cpp
  scenario/ship_file.cpp
  scenario/scenario.cpp
  log/output_file.cpp
  log/log_hash.cpp
  log/event_log.cpp
  log/log_reader.cpp
  log/log_verifier.cpp
  log/recorded_log.cpp
  nodes/transport.cpp
  nodes/run_summary.cpp
  nodes/plant_simulation.cpp
  nodes/plant_node.cpp
  nodes/fault_injector.cpp
  nodes/fault_watcher.cpp
  nodes/bridge_node.cpp
  nodes/runner.cpp
  nodes/replay.cpp
  nodes/tolerance_compare.cpp
  nmea450/datagram.cpp
  nmea450/tangent_plane.cpp
  nmea450/sensor_sentences.cpp
  nmea450/multicast_socket.cpp
  nmea450/sources.cpp
  nmea450/sensor_gateway.cpp
  nmea450/sensor_listener.cpp
  nmea450/port_base.cpp
  nmea450/sentence_report.cpp
  nmea450/command_gateway.cpp
  nmea450/command_listener.cpp
  nmea450/line_count_gate.cpp
  pil/qemu_process.cpp
  pil/qemu_transport.cpp
  pil/host_link_transport.cpp
  pil/serial_line.cpp
  pil/sample_lines.cpp
  pil/config_lines.cpp
  pil/serial_target_core.cpp
  pil/serial_traffic.cpp
  pil/target_core.cpp)
target_include_directories(detune_sil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The bridge's parameters are built from its configuration alone (issue 14): these two files
# are compiled with the firmware's headers and sil/'s, never the plant's, so that neither can
# include a plant header, let alone read the plant's truth.
add_library(detune_bridge_configuration OBJECT nodes/bridge_configuration.cpp nodes/bridge_params.cpp)
target_include_directories(detune_bridge_configuration PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(detune_bridge_configuration PRIVATE detune_firmware)
target_compile_options(detune_bridge_configuration PRIVATE ${DETUNE_CXX_WARNINGS})
target_sources(detune_sil PRIVATE $<TARGET_OBJECTS:detune_bridge_configuration>)
target_link_libraries(detune_sil PUBLIC detune_lcmtypes detune_plant detune_firmware tomlplusplus::tomlplusplus lcm
  CLI11::CLI11 PkgConfig::SODIUM)
target_compile_options(detune_sil PRIVATE ${DETUNE_CXX_WARNINGS})

add_executable(detune cli/main.cpp cli/key_table.cpp cli/export_command.cpp cli/nmea_command.cpp)
# `detune export` runs the tools package (detune_tools.export) with this checkout's venv and
# decodes with this build's generated LCM Python types.
target_compile_definitions(detune PRIVATE DETUNE_TOOLS_PYTHON="${PROJECT_SOURCE_DIR}/.venv/bin/python"
                                          DETUNE_BUILD_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(detune PRIVATE detune_sil CLI11::CLI11)
# `detune --version`: git describe of the source tree, taken at every build (sil/cli/version.cmake).
set(DETUNE_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/detune_version.hpp)
add_custom_target(detune_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${DETUNE_VERSION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/version.cmake
  BYPRODUCTS ${DETUNE_VERSION_HEADER}
  COMMENT "detune --version: git describe")
add_dependencies(detune detune_version)
target_include_directories(detune PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(detune PRIVATE ${DETUNE_CXX_WARNINGS})
