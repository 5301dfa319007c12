# yade_flags.cmake: compile/link flags for code that is loaded into Debian 13's
# packaged YADE 2025.2.0 (package yade 2025.2.0-1+b1, yade-double build).
# For use INSIDE the chroot made by scripts/yade/setup_env.sh:
#
#   include(${CMAKE_CURRENT_LIST_DIR}/../yade_flags.cmake)   # path as needed
#   cemcd_add_yade_plugin(cemcd_foo Foo.cpp)                 # -> libcemcd_foo.so
#   # or: target_link_libraries(mytarget PRIVATE cemcd::yade_flags)
#
# Why exactly these flags: YADE's headers change class layouts with feature
# defines (YADE_MPI adds Body/Scene members, YADE_OPENMP changes containers,
# ...). A plugin built with a different set compiles and links fine and then
# corrupts memory at run time. yade_plugin/layout_guard/ checks the result.
#
# How the define list was verified (2025-12, in the chroot):
#  1. Features: /usr/lib/x86_64-linux-gnu/yade-double/py/yade/config.py has
#     features = LOGGER USEFUL_ERRORS COMPLEX_MP MPFR MPC VTK OPENMP GTS QT5
#     MPI LS_DEM FEMLIKE GL2PS LBMFLOW POTENTIAL_PARTICLES (CEMCD_YADE_FEATURES
#     below; check_layout.sh re-checks it against the installed config.py).
#  2. Each feature was mapped to its defines by reading the matching 2025.2.0
#     source, /opt/yade-src/CMakeLists.txt (from the orig tarball):
#       LOGGER     -> YADE_BOOST_LOG BOOST_LOG_DYN_LINK     (l. 289-292)
#       always     -> MAX_LOG_LEVEL=${MAX_LOG_LEVEL}, default 5 (l. 95, 312);
#                     yade.log.getMaxLevel() returns 5 (checked at run time)
#       always     -> YADE_REAL_BIT=64 YADE_REAL_DEC=15 (l. 708; config.py:
#                     highPrecisionBits=64, highPrecisionDecimalPlaces=15)
#       COMPLEX_MP -> YADE_COMPLEX_MP (l. 673);  MPFR MPC -> YADE_MPFR (l. 719)
#       not VECTORIZE (absent) -> EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN
#                     EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT (l. 806)
#       Boost>=1.53 (1.83) -> YADE_ODEINT (l. 823)
#       VTK -> YADE_VTK; OPENMP -> YADE_OPENMP (+ -fopenmp); GTS -> YADE_GTS;
#       QT5 -> YADE_OPENGL YADE_QT5 QT_NO_KEYWORDS; MPI -> YADE_MPI;
#       LS_DEM -> YADE_LS_DEM; FEMLIKE -> YADE_FEM; GL2PS -> YADE_GL2PS;
#       LBMFLOW -> LBM_ENGINE; POTENTIAL_PARTICLES -> YADE_POTENTIAL_PARTICLES
#     Absent features add nothing (CGAL, PFVFLOW, LINSOLV, TWOPHASEFLOW,
#     THERMAL, PARTIALSAT, SPH, DEFORM, LIQMIGRATION, MASK_ARBITRARY,
#     POTENTIAL_BLOCKS, PROFILING, ASAN, VECTORIZE).
#  3. YADE_DISABLE_REAL_MULTI_HP is NOT defined: it is only set when RealHP<N>
#     is off, and then REAL_USE_MPMATH would be off too; the installed
#     config.py has highPrecisionMpmath=True and /usr/bin/yade imports mpmath
#     (the "if(True==True): import mpmath" substitution), so RealHP is on.
#  4. yade_plugin/layout_guard compares sizeof() of 53 classes under these
#     flags with the sizes the installed .so files allocate: all equal; with
#     -UYADE_MPI it reports Scene and BodyContainer (the guard's self-test).
# Deliberately not copied from Debian's build: -g, hardening flags and
# YADE's warning set (no layout effect). NDEBUG is not defined (Debian's
# build type None does not define it either), so no CMAKE_BUILD_TYPE flags.
include_guard(GLOBAL)

set(CEMCD_YADE_SRC "/opt/yade-src" CACHE PATH "YADE 2025.2.0 source root (headers)")
set(CEMCD_YADE_LIBDIR "/usr/lib/x86_64-linux-gnu/yade-double" CACHE PATH "Installed YADE plugin root")
set(CEMCD_YADE_VERSION "2025.2.0")
set(CEMCD_YADE_FEATURES
    LOGGER USEFUL_ERRORS COMPLEX_MP MPFR MPC VTK OPENMP GTS QT5 MPI LS_DEM
    FEMLIKE GL2PS LBMFLOW POTENTIAL_PARTICLES)

set(CEMCD_YADE_DEFINES
    YADE_BOOST_LOG BOOST_LOG_DYN_LINK MAX_LOG_LEVEL=5
    YADE_REAL_BIT=64 YADE_REAL_DEC=15 YADE_COMPLEX_MP YADE_MPFR
    EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT
    YADE_ODEINT YADE_VTK YADE_OPENMP YADE_GTS YADE_OPENGL YADE_QT5
    QT_NO_KEYWORDS YADE_MPI YADE_LS_DEM YADE_FEM YADE_GL2PS LBM_ENGINE
    YADE_POTENTIAL_PARTICLES)

set(CEMCD_YADE_CXX_OPTIONS -O2 -fPIC -fopenmp)

# Python: the one YADE runs on (/usr/bin/yade starts python3.13), and the
# Boost.Python built for it.
set(CEMCD_YADE_PYTHON_VERSION "3.13")
string(REPLACE "." "" _cemcd_pyver_nodot "${CEMCD_YADE_PYTHON_VERSION}")
set(CEMCD_YADE_PYTHON_INCLUDE "/usr/include/python${CEMCD_YADE_PYTHON_VERSION}")
set(CEMCD_YADE_MPI_INCLUDE "/usr/lib/x86_64-linux-gnu/openmpi/include")
set(CEMCD_YADE_INCLUDES
    "${CEMCD_YADE_SRC}" /usr/include/eigen3 "${CEMCD_YADE_PYTHON_INCLUDE}" "${CEMCD_YADE_MPI_INCLUDE}")
set(CEMCD_YADE_LINK_OPTIONS
    "-L${CEMCD_YADE_LIBDIR}" "-Wl,-rpath,${CEMCD_YADE_LIBDIR}" -fopenmp)
set(CEMCD_YADE_LIBS
    yade boost_python${_cemcd_pyver_nodot} boost_serialization boost_log boost_system)
# YADE's own plugin libraries, for classes derived from pkg/ classes
# (FrictPhys, CohFrictMat, PeriodicEngine, ...). Linked --as-needed, so a
# plugin gets a DT_NEEDED entry only for those it really uses; that makes its
# load independent of the order in which YADE dlopen()s its plugin root
# (checked: libpkg_dem's initializers still run once).
set(CEMCD_YADE_PKG_LIBS pkg_dem pkg_common)

# Fail at configure time, with a clear message, when not in the chroot.
foreach(_p "${CEMCD_YADE_SRC}/core/Omega.hpp" "${CEMCD_YADE_LIBDIR}/libyade.so"
           "${CEMCD_YADE_PYTHON_INCLUDE}/Python.h" "${CEMCD_YADE_MPI_INCLUDE}/mpi.h"
           /usr/include/eigen3/Eigen/Core
           "/usr/lib/x86_64-linux-gnu/libboost_python${_cemcd_pyver_nodot}.so")
    if(NOT EXISTS "${_p}")
        message(FATAL_ERROR "yade_flags.cmake: ${_p} not found. Build inside the chroot "
                            "(scripts/yade/in_chroot.sh, after scripts/yade/setup_env.sh).")
    endif()
endforeach()

if(NOT TARGET cemcd::yade_flags)
    add_library(cemcd_yade_flags INTERFACE)
    add_library(cemcd::yade_flags ALIAS cemcd_yade_flags)
    target_compile_definitions(cemcd_yade_flags INTERFACE ${CEMCD_YADE_DEFINES})
    target_compile_options(cemcd_yade_flags INTERFACE ${CEMCD_YADE_CXX_OPTIONS})
    # SYSTEM: YADE's and Eigen's headers are not ours to warn about.
    target_include_directories(cemcd_yade_flags SYSTEM INTERFACE ${CEMCD_YADE_INCLUDES})
    target_link_options(cemcd_yade_flags INTERFACE ${CEMCD_YADE_LINK_OPTIONS})
    target_link_libraries(cemcd_yade_flags INTERFACE ${CEMCD_YADE_LIBS})
    target_compile_features(cemcd_yade_flags INTERFACE cxx_std_17)
endif()

# cemcd_add_yade_plugin(NAME src...): a YADE plugin lib${NAME}.so.
# YADE only loads files named lib*.so from its plugin root.
function(cemcd_add_yade_plugin name)
    add_library(${name} SHARED ${ARGN})
    target_link_options(${name} PRIVATE -Wl,--as-needed)
    target_link_libraries(${name} PRIVATE cemcd::yade_flags ${CEMCD_YADE_PKG_LIBS})
    set_target_properties(${name} PROPERTIES
        PREFIX "lib" SUFFIX ".so"
        CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF   # -std=c++17
        POSITION_INDEPENDENT_CODE ON)
endfunction()
