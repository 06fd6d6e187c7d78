# Generate the C++ and Python bindings of the LCM types at build time (never committed).
file(GLOB DETUNE_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(gen_cpp ${CMAKE_BINARY_DIR}/generated/cpp)
set(gen_py ${CMAKE_BINARY_DIR}/generated/python)
set(gen_java ${CMAKE_BINARY_DIR}/generated/java)
set(cpp_headers)
set(java_sources)
foreach(type_file ${DETUNE_LCM_TYPES})
  get_filename_component(type_name ${type_file} NAME_WE)
  list(APPEND cpp_headers ${gen_cpp}/detune/${type_name}.hpp)
  list(APPEND java_sources ${gen_java}/detune/${type_name}.java)
endforeach()
add_custom_command(
  OUTPUT ${cpp_headers} ${gen_py}/detune/__init__.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_cpp} ${gen_py}
  COMMAND $<TARGET_FILE:lcm-gen> --cpp --cpp-hpath ${gen_cpp} ${DETUNE_LCM_TYPES}
  COMMAND $<TARGET_FILE:lcm-gen> --python --ppath ${gen_py} ${DETUNE_LCM_TYPES}
  DEPENDS ${DETUNE_LCM_TYPES}
  COMMENT "lcm-gen: C++ and Python bindings of the detune LCM types"
  VERBATIM)
add_custom_target(detune_lcmtypes_gen DEPENDS ${cpp_headers} ${gen_py}/detune/__init__.py)

add_library(detune_lcmtypes INTERFACE)
add_dependencies(detune_lcmtypes detune_lcmtypes_gen)
target_include_directories(detune_lcmtypes INTERFACE ${gen_cpp})
target_link_libraries(detune_lcmtypes INTERFACE lcm)
# lcm_coretypes.h decodes doubles through an int64_t pointer (type punning):
# with strict aliasing GCC may read the double before it is written (we saw
# decoded values come out as 0 at -O2), so everything that decodes LCM
# messages is compiled without it.
target_compile_options(detune_lcmtypes INTERFACE -fno-strict-aliasing)

# Java classes of the types, for watching a live run with lcm-spy (optional:
# `cmake --build build --target lcm_spy_types`, needs a JDK).
find_package(Java COMPONENTS Development QUIET)
get_filename_component(lcm_prefix "${lcm_DIR}/../../.." ABSOLUTE)
set(lcm_jar "${lcm_prefix}/share/java/lcm.jar")
if(Java_JAVAC_EXECUTABLE AND EXISTS "${lcm_jar}")
  set(spy_jar ${CMAKE_BINARY_DIR}/detune_lcmtypes.jar)
  add_custom_command(
    OUTPUT ${spy_jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${gen_java}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_java}
    COMMAND $<TARGET_FILE:lcm-gen> --java --jpath ${gen_java} ${DETUNE_LCM_TYPES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${lcm_jar} -d ${gen_java} ${java_sources}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${spy_jar} -C ${gen_java} detune
    DEPENDS ${DETUNE_LCM_TYPES}
    COMMENT "lcm-gen --java + javac: ${spy_jar} for lcm-spy"
    VERBATIM)
  add_custom_target(lcm_spy_types DEPENDS ${spy_jar})
endif()
