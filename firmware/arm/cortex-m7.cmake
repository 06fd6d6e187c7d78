# CMake toolchain file: bare-metal Arm Cortex-M7 with the double-precision FPU
# (fpv5-d16, e.g. STM32H7), Debian's gcc-arm-none-eabi + libnewlib-arm-none-eabi.
# Used by firmware/arm/CMakeLists.txt (`make firmware-arm`).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(DTN_ARM_GCC arm-none-eabi-gcc)
if(NOT DTN_ARM_GCC)
  message(FATAL_ERROR "arm-none-eabi-gcc not found: run tools/setup.sh (Debian gcc-arm-none-eabi)")
endif()
get_filename_component(_dtn_arm_bin "${DTN_ARM_GCC}" DIRECTORY)
set(CMAKE_C_COMPILER "${DTN_ARM_GCC}")
set(CMAKE_ASM_COMPILER "${DTN_ARM_GCC}")
set(CMAKE_OBJDUMP "${_dtn_arm_bin}/arm-none-eabi-objdump" CACHE FILEPATH "")
set(CMAKE_SIZE "${_dtn_arm_bin}/arm-none-eabi-size" CACHE FILEPATH "")
set(CMAKE_NM "${_dtn_arm_bin}/arm-none-eabi-nm" CACHE FILEPATH "")

# No host executable can be linked: let try_compile build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(DTN_ARM_CPU_FLAGS -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
string(REPLACE ";" " " _dtn_cpu "${DTN_ARM_CPU_FLAGS}")
set(CMAKE_C_FLAGS_INIT "${_dtn_cpu}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_dtn_cpu}")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
