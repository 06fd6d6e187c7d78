cmake_minimum_required(VERSION 3.22)
project(detune VERSION 0.1.0 LANGUAGES C CXX)

# Detune: bridge firmware (C11), ship plant (C++17/Eigen), LCM software-in-the-loop.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DETUNE_BUILD_TESTS "Build the Catch2 test suite" ON)

# Warnings for everything we write; the firmware adds -Werror and more of its own.
set(DETUNE_CXX_WARNINGS -Wall -Wextra -Wpedantic -Werror)

add_subdirectory(firmware)
add_subdirectory(plant)
add_subdirectory(sil)

if(DETUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
