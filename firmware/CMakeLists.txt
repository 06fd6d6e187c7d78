# The bridge firmware: freestanding C11, no heap, no I/O, no mutable globals.
file(GLOB_RECURSE DETUNE_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(detune_firmware STATIC ${DETUNE_FIRMWARE_SOURCES})
target_include_directories(detune_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(detune_firmware PRIVATE
  -Wall -Wextra -Werror -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef -Wvla -fno-common)
target_link_libraries(detune_firmware PUBLIC m)
