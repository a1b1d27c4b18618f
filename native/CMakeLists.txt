# The core library (no Python, no Blender), the pybind11 module corrode._native, the CLI.
file(GLOB_RECURSE CORRODE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
list(FILTER CORRODE_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(corrode_core STATIC ${CORRODE_CORE_SOURCES})
target_include_directories(corrode_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(corrode_core PRIVATE CORRODE_EMBREE_MAJOR=${CORRODE_EMBREE_MAJOR})
# ISA-L's igzip (and zlib, for the CRCs and the high levels) deflates the baked PNG maps and the
# ZIP chunks of the EXR maps (core/bake/png_writer.cpp writes its files itself, exr_writer.cpp
# through OpenEXR's C library OpenEXRCore, deflate_piece.cpp compresses for both).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
target_link_libraries(corrode_core PUBLIC TBB::tbb PRIVATE embree OpenEXR::OpenEXRCore Imath::Imath ZLIB::ZLIB PkgConfig::ISAL)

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
