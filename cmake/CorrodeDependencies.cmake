# Third-party libraries, all from Debian's -dev packages.
# Embree is 3 on Debian 12 and 4 on Debian 13; CORRODE_EMBREE_MAJOR tells embree_compat.h which.
find_package(embree 4 QUIET)
if(embree_FOUND)
  set(CORRODE_EMBREE_MAJOR 4)
else()
  find_package(embree 3 REQUIRED)
  set(CORRODE_EMBREE_MAJOR 3)
endif()
message(STATUS "Corrode: Embree ${embree_VERSION} (API ${CORRODE_EMBREE_MAJOR})")

find_package(OpenMesh REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(TBB REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
if(CORRODE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
# nlohmann/json reads the look's node-graph definition (core/appearance/look_graph.cpp).
find_package(nlohmann_json 3 REQUIRED)
