# Fails unless the firmware library is free of heap, I/O and mutable globals,
# judged from its symbol table (so it holds for every code path, not only the
# ones the unit tests happen to run):
#   - every undefined symbol is defined by the library itself or is in the
#     allow-list of libm / string functions below (no malloc, free, printf, ...);
#   - no object defines data or bss (mutable globals or statics): nm types
#     D/d, B/b, C, G/g, S/s. Read-only data (R/r, static const tables) is fine.
# Usage: cmake -DNM=<nm> -DLIB=<library.a> -P check_symbols.cmake
cmake_minimum_required(VERSION 3.22)
if(NOT NM OR NOT LIB)
  message(FATAL_ERROR "usage: cmake -DNM=<nm> -DLIB=<lib.a> -P check_symbols.cmake")
endif()

set(allowed
  sqrt exp sin cos tan atan2 fabs floor fmod log10 sincos
  sqrtf expf sinf cosf tanf atan2f fabsf floorf fmodf log10f sincosf
  memset memcpy memmove memcmp
  # C99 libm fmax/fmin: used by the CasADi-generated NMPC solver (qrqp, sqpmethod)
  fmax fmin fmaxf fminf)

execute_process(COMMAND ${NM} -P -A ${LIB} OUTPUT_VARIABLE out RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${LIB}: ${err}")
endif()

string(REPLACE "\n" ";" lines "${out}")
set(defined "")
set(undefined "")
set(mutable "")
foreach(line IN LISTS lines)
  # POSIX format with -A: "<lib>[<obj>]: <name> <type> [<value> <size>]"
  if(line MATCHES "^(.*): ([^ ]+) ([A-Za-z?]) ?")
    set(obj "${CMAKE_MATCH_1}")
    set(name "${CMAKE_MATCH_2}")
    set(type "${CMAKE_MATCH_3}")
    if(type STREQUAL "U")
      list(APPEND undefined "${name}")
    else()
      list(APPEND defined "${name}")
      if(type MATCHES "^[DdBbCGgSs]$")
        list(APPEND mutable "${obj}: ${name} (${type})")
      endif()
    endif()
  endif()
endforeach()

list(REMOVE_DUPLICATES undefined)
set(bad "")
foreach(sym IN LISTS undefined)
  if(NOT sym IN_LIST defined AND NOT sym IN_LIST allowed)
    list(APPEND bad "${sym}")
  endif()
endforeach()

if(bad)
  message(FATAL_ERROR "${LIB} references symbols outside the allow-list: ${bad}")
endif()
if(mutable)
  message(FATAL_ERROR "${LIB} defines mutable data: ${mutable}")
endif()
list(LENGTH undefined n)
message(STATUS "${LIB}: ${n} undefined symbols, all from the library or the allow-list; no mutable data")
