# The cemcd YADE plugin: libcemcd_yade.so = the YADE classes (src/CemcdYade.*,
# src/CemcdPython.cpp, src/engine_impl.hpp)
# + the glue (src/bridge.*) + the standalone core's own sources, compiled
# here (no second copy of any solver code). Configure INSIDE the chroot:
#   scripts/yade/build_plugin.sh yade_plugin
cmake_minimum_required(VERSION 3.16)
project(cemcd_yade CXX)
include(${CMAKE_CURRENT_LIST_DIR}/yade_flags.cmake)

set(CEMCD_ROOT "${CMAKE_CURRENT_LIST_DIR}/..")
file(GLOB CEMCD_CORE_SOURCES CONFIGURE_DEPENDS "${CEMCD_ROOT}/standalone/src/*.cpp"
                                               "${CEMCD_ROOT}/standalone/src/solver/*.cpp")

# The core and the glue need no YADE header: compiled with the standalone
# build's flags (-O2 -DNDEBUG, no YADE defines), so that the plugin computes
# what the host's `cemcd` computes. Without -fopenmp: the parts of a split
# sweep (solver.threads >= 2, standalone/src/parts.hpp) then run one after
# the other, which gives the bits of the standalone program's threads. -ffp-contract=off: no FMA
# contraction (x86-64's baseline has no FMA anyway; this keeps it so if
# someone adds -march flags).
add_library(cemcd_core_yade OBJECT ${CEMCD_CORE_SOURCES} src/bridge.cpp)
target_include_directories(cemcd_core_yade PUBLIC "${CEMCD_ROOT}/standalone/include"
                                           PRIVATE "${CEMCD_ROOT}/standalone/src")
target_compile_options(cemcd_core_yade PRIVATE -O2 -ffp-contract=off -Wall -Wextra -Wno-unknown-pragmas)
# Eigen as the standalone core uses it (standalone/CMakeLists.txt): YADE's own
# EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN, so one definition of every Eigen template.
target_include_directories(cemcd_core_yade SYSTEM PRIVATE /usr/include/eigen3)
target_compile_definitions(cemcd_core_yade PRIVATE NDEBUG EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN
                                                   EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT EIGEN_MPL2_ONLY)
set_target_properties(cemcd_core_yade PROPERTIES
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)

cemcd_add_yade_plugin(cemcd_yade src/CemcdYade.cpp src/CemcdPython.cpp)
target_include_directories(cemcd_yade PRIVATE src)
target_link_libraries(cemcd_yade PRIVATE cemcd_core_yade)
install(TARGETS cemcd_yade LIBRARY DESTINATION .)
