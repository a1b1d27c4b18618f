# Corrode: C++ core, its Python module and CLI, the tests, and the Blender add-on package.
cmake_minimum_required(VERSION 3.25)
project(corrode VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CORRODE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORRODE_BUILD_TESTS "Build the GoogleTest suite" ON)

# -O3 where CMake's RelWithDebInfo gives -O2: the mesh ingest runs some 15 % faster, the tendencies
# 20 % (docs/performance.md). No fast-math either way, so the same bits. Sanitizer builds keep -O2.
if(NOT CORRODE_SANITIZE)
  string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CORRODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CORRODE_ADDON_DIR ${CMAKE_BINARY_DIR}/addon/corrode)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CorrodeDependencies)

add_subdirectory(native)
include(CorrodeAddon)

if(CORRODE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
