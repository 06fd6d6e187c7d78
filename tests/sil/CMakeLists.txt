file(GLOB DETUNE_SIL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_sil ${DETUNE_SIL_TESTS})
target_link_libraries(test_sil PRIVATE detune_test_main detune_sil)
target_compile_options(test_sil PRIVATE ${DETUNE_CXX_WARNINGS})
target_compile_definitions(test_sil PRIVATE
  DETUNE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
  DETUNE_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
catch_discover_tests(test_sil TEST_PREFIX "sil: ")

# Two processes over UDP multicast, through the real command line.
add_test(NAME "sil: two processes over udpm give byte-identical logs"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_process_determinism.sh $<TARGET_FILE:detune>
          ${PROJECT_SOURCE_DIR}/sil/scenarios/ch6-s2.toml ${CMAKE_BINARY_DIR}/test-out/two-process)
set_tests_properties("sil: two processes over udpm give byte-identical logs" PROPERTIES SKIP_RETURN_CODE 77)

# The README's table of scenario keys is `detune keys` verbatim.
add_test(NAME "docs: README scenario keys are the schema"
  COMMAND bash -c "diff <(\"$<TARGET_FILE:detune>\" keys) <(sed -n '/scenario-keys:begin/,/scenario-keys:end/p' README.md | sed '1d;$d')"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The golden log replays bit for bit through today's bridge.
add_test(NAME "sil: golden log replays bit for bit"
  COMMAND bash -c "\"$<TARGET_FILE:detune>\" replay tests/data/golden.lcmlog --compare || { echo 'The bridge no longer reproduces tests/data/golden.lcmlog. If the change of behaviour is deliberate, regenerate it with `make golden` and commit it with the change.'; exit 1; }"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
