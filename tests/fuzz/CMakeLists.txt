# libFuzzer targets for the core: every entry point a Blender session or a mesh file can reach.
# A standalone project (clang only), not part of the main build:
#   cmake -S tests/fuzz -B /tmp/build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build /tmp/build-fuzz
# tests/fuzz/run.sh builds and runs them all. Each target treats corrode::InvalidInput as the
# expected end of a bad input; any other exception, a crash, a hang or a sanitizer report is a bug.
cmake_minimum_required(VERSION 3.25)
project(corrode_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "Corrode fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

get_filename_component(CORRODE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(CORRODE_NATIVE "${CORRODE_ROOT}/native")

# The same libraries the main build finds (cmake/CorrodeDependencies.cmake), without Python and
# GoogleTest.
find_package(embree 4 QUIET)
if(embree_FOUND)
  set(CORRODE_EMBREE_MAJOR 4)
else()
  find_package(embree 3 REQUIRED)
  set(CORRODE_EMBREE_MAJOR 3)
endif()
find_package(OpenMesh REQUIRED)
find_package(OpenEXR REQUIRED)  # OpenEXRCore writes the EXR maps (native/core/bake/exr_writer.cpp)
find_package(TBB REQUIRED)
# The PNG writer and the EXR writer's ZIP chunks deflate with ISA-L's igzip and zlib
# (native/core/bake/deflate_piece.cpp).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
find_package(nlohmann_json 3 REQUIRED)  # the look's node graph (native/core/appearance/look_graph.cpp)

# Everything is instrumented for coverage and checked by AddressSanitizer and UBSan; a UB report
# stops the run like a crash does.
set(CORRODE_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${CORRODE_FUZZ_FLAGS})
add_link_options(${CORRODE_FUZZ_FLAGS})

# The core, compiled here with the fuzzing flags (the main build's glob: every core source but tests).
file(GLOB_RECURSE CORRODE_CORE_SOURCES CONFIGURE_DEPENDS ${CORRODE_NATIVE}/core/*.cpp)
list(FILTER CORRODE_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
# The CLI's mesh-file reader and the format checks it runs before OpenMesh's readers.
set(CORRODE_FUZZ_CLI_SOURCES mesh_file.cpp mesh_file_check.cpp mesh_file_text.cpp obj_file_check.cpp
    ply_file_check.cpp off_file_check.cpp stl_file_check.cpp)
list(TRANSFORM CORRODE_FUZZ_CLI_SOURCES PREPEND ${CORRODE_NATIVE}/cli/)
add_library(corrode_fuzz_core STATIC ${CORRODE_CORE_SOURCES} ${CORRODE_FUZZ_CLI_SOURCES})
target_compile_options(corrode_fuzz_core PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(corrode_fuzz_core PUBLIC ${CORRODE_NATIVE})
target_compile_definitions(corrode_fuzz_core PRIVATE CORRODE_EMBREE_MAJOR=${CORRODE_EMBREE_MAJOR})
target_link_libraries(corrode_fuzz_core PUBLIC TBB::tbb embree OpenEXR::OpenEXRCore Imath::Imath OpenMeshCore ZLIB::ZLIB
                      PkgConfig::ISAL nlohmann_json::nlohmann_json)
# The look's definition embedded as the main build embeds it (native/CMakeLists.txt).
set(CORRODE_LOOK_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/rust_look_definition.inc)
add_custom_command(OUTPUT ${CORRODE_LOOK_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CORRODE_ROOT}/shaders/rust_look.json -DOUTPUT=${CORRODE_LOOK_EMBEDDED}
    -P ${CORRODE_ROOT}/cmake/EmbedText.cmake
  DEPENDS ${CORRODE_ROOT}/shaders/rust_look.json ${CORRODE_ROOT}/cmake/EmbedText.cmake)
target_sources(corrode_fuzz_core PRIVATE ${CORRODE_LOOK_EMBEDDED})
target_include_directories(corrode_fuzz_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# One executable per fuzz_<name>.cpp; its seed corpus is corpus/<name>/.
file(GLOB CORRODE_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS CORRODE_FUZZ_TARGETS)
  get_filename_component(target ${source} NAME_WE)
  add_executable(${target} ${source})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE corrode_fuzz_core)
endforeach()
