# One GoogleTest binary with every native test (they sit beside the code they test), plus the
# pytest and Blender suites registered with ctest so `ctest` runs everything.
# libpng reads the baked PNG maps back in the tests (an independent reader of the files).
find_package(PNG REQUIRED)
file(GLOB_RECURSE CORRODE_NATIVE_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/native/*_test.cpp)
add_executable(corrode_tests ${CORRODE_NATIVE_TESTS})
target_link_libraries(corrode_tests PRIVATE corrode_core corrode_cli_lib OpenEXR::OpenEXR OpenMeshCore PNG::PNG ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(corrode_tests PRIVATE CORRODE_EMBREE_MAJOR=${CORRODE_EMBREE_MAJOR})
include(GoogleTest)
gtest_discover_tests(corrode_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(bench)
