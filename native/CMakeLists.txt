# The core library (no Python, no Blender), the pybind11 module corrode._native, the CLI.
file(GLOB_RECURSE CORRODE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
list(FILTER CORRODE_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(corrode_core STATIC ${CORRODE_CORE_SOURCES})
# The Noise Texture's lanes, built again for AVX2 and AVX-512F (core/appearance/noise_lanes.h),
# with no FMA contraction so every build gives the baseline's bits. Their 64-byte vectors pass only
# between inlined functions, so the ABI note on them (-Wpsabi) does not apply.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/appearance/noise_lanes_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off;-Wno-psabi")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/appearance/noise_lanes_avx512.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx512f;-ffp-contract=off")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/appearance/noise_lanes_baseline.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-ffp-contract=off")
# The look's program has AVX2 and AVX-512F builds too (target attributes); AVX-512F brings FMA.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/appearance/look_graph.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_include_directories(corrode_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(corrode_core PRIVATE CORRODE_EMBREE_MAJOR=${CORRODE_EMBREE_MAJOR})
# ISA-L's igzip (and zlib, for the CRCs and the high levels) deflates the baked PNG maps and the
# ZIP chunks of the EXR maps (core/bake/png_writer.cpp writes its files itself, exr_writer.cpp
# through OpenEXR's C library OpenEXRCore, deflate_piece.cpp compresses for both).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
target_link_libraries(corrode_core PUBLIC TBB::tbb PRIVATE embree OpenEXR::OpenEXRCore Imath::Imath ZLIB::ZLIB PkgConfig::ISAL
  nlohmann_json::nlohmann_json)

file(GLOB CORRODE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/*.cpp)
pybind11_add_module(corrode_python MODULE ${CORRODE_PYTHON_SOURCES})
set_target_properties(corrode_python PROPERTIES
  OUTPUT_NAME _native
  LIBRARY_OUTPUT_DIRECTORY ${CORRODE_ADDON_DIR}
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(corrode_python PRIVATE corrode_core)

# The CLI's parts (mesh files, PLY writer, report, commands) form a library so the tests link them.
file(GLOB CORRODE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER CORRODE_CLI_SOURCES EXCLUDE REGEX "(_test|/main)\\.cpp$")
add_library(corrode_cli_lib STATIC ${CORRODE_CLI_SOURCES})
target_link_libraries(corrode_cli_lib PUBLIC corrode_core OpenMeshCore)
target_compile_definitions(corrode_cli_lib PRIVATE CORRODE_VERSION="${PROJECT_VERSION}")
add_executable(corrode_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
set_target_properties(corrode_cli PROPERTIES OUTPUT_NAME corrode RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(corrode_cli PRIVATE corrode_cli_lib)

# The look's node graph (shaders/rust_look.json), embedded in the core: the baker and the CLI
# evaluate the same definition the add-on builds into the material (core/appearance/rust_look.h).
set(CORRODE_LOOK_DEFINITION ${CMAKE_SOURCE_DIR}/shaders/rust_look.json)
set(CORRODE_LOOK_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/rust_look_definition.inc)
add_custom_command(OUTPUT ${CORRODE_LOOK_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CORRODE_LOOK_DEFINITION} -DOUTPUT=${CORRODE_LOOK_EMBEDDED}
    -P ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CORRODE_LOOK_DEFINITION} ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding shaders/rust_look.json")
target_sources(corrode_core PRIVATE ${CORRODE_LOOK_EMBEDDED})
target_include_directories(corrode_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
