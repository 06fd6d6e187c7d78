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
