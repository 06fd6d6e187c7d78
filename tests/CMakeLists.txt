find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(detune_test_main STATIC main.cpp)
target_link_libraries(detune_test_main PUBLIC Catch2::Catch2)

# One test executable per role; every TEST_CASE becomes a ctest test.
file(GLOB DETUNE_FIRMWARE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/*.cpp)
add_executable(test_firmware ${DETUNE_FIRMWARE_TESTS})
target_link_libraries(test_firmware PRIVATE detune_test_main detune_firmware)
target_compile_options(test_firmware PRIVATE ${DETUNE_CXX_WARNINGS})
catch_discover_tests(test_firmware TEST_PREFIX "firmware: ")
# The single-precision build of the firmware is compiled with the tests so
# that -DDTN_REAL_IS_FLOAT stays warning-free.
add_dependencies(test_firmware detune_firmware_float)
# No heap, no I/O, no mutable globals: checked on the symbol tables of both builds.
foreach(lib detune_firmware detune_firmware_float)
  add_test(NAME "firmware: symbols of ${lib}"
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:${lib}>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_symbols.cmake)
endforeach()

file(GLOB DETUNE_PLANT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plant/*.cpp)
add_executable(test_plant ${DETUNE_PLANT_TESTS})
target_link_libraries(test_plant PRIVATE detune_test_main detune_plant)
target_compile_options(test_plant PRIVATE ${DETUNE_CXX_WARNINGS})
catch_discover_tests(test_plant TEST_PREFIX "plant: ")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sil/CMakeLists.txt)
  add_subdirectory(sil)
endif()
add_subdirectory(embedded)
add_subdirectory(observers)
add_subdirectory(bench)
add_subdirectory(tools)

# One layout for C and C++: every tracked file as .clang-format (firmware/.clang-format for
# the C) says; tools/format.sh fix applies it.
add_test(NAME "docs: every C/C++ file is laid out as .clang-format says"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/format.sh check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
