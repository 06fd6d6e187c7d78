# Verification cases of the wave-frequency observers (thesis Chapters 8 and 9): the
# firmware observers driven by simulated roll. This binary may link the plant library
# (for its parameters and a cross-check of the test plants) and Eigen (reference expm).
file(GLOB DETUNE_OBSERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_observers ${DETUNE_OBSERVER_TESTS})
target_link_libraries(test_observers PRIVATE detune_test_main detune_firmware detune_plant)
target_compile_options(test_observers PRIVATE ${DETUNE_CXX_WARNINGS})
catch_discover_tests(test_observers TEST_PREFIX "observers: ")
