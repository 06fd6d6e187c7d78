# The ship: models stepped with a fixed dt. No LCM, no allocation inside a step.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB_RECURSE DETUNE_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(detune_plant STATIC ${DETUNE_PLANT_SOURCES})
target_include_directories(detune_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(detune_plant PUBLIC Eigen3::Eigen)
target_compile_options(detune_plant PRIVATE ${DETUNE_CXX_WARNINGS})
# The per-vertex pressure loops are written to be vectorised (SSE2, the x86-64 baseline: the
# same instructions, hence the same results, on every machine); GCC does that at -O3.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/panel_forces.cpp PROPERTIES COMPILE_OPTIONS "-O3")
