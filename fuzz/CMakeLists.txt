# libFuzzer targets, one per fuzz/<name>_fuzz.cpp (scripts/fuzz.sh builds and runs them). The
# top-level CMakeLists instruments every library for coverage and the sanitizers.
#
# The data and render libraries pull in OSMesa, assimp and CHOLMOD; the parsers fuzzed here need
# only the few files below, so they are compiled on their own.
add_library(sixpack_fuzz_data STATIC
            ${PROJECT_SOURCE_DIR}/data/categories.cpp
            ${PROJECT_SOURCE_DIR}/data/mesh_precheck.cpp
            ${PROJECT_SOURCE_DIR}/data/sequence_reader.cpp
            ${PROJECT_SOURCE_DIR}/render/frame_io.cpp)
target_link_libraries(sixpack_fuzz_data PUBLIC sixpack_core)

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sixpack_fuzz_data)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
