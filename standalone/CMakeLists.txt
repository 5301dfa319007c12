# The core: no I/O, no TOML, no YADE. Eigen (header-only) for the newton
# solver's sparse LDL^T. Its SIMD paths and alignment are off, as in YADE's
# build: the plugin compiles these sources beside YADE's own Eigen code (one
# definition of every Eigen template), and both builds compute the same bits.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB CEMCD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
                                               ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/*.cpp)
add_library(cemcd_core STATIC ${CEMCD_CORE_SOURCES})
target_include_directories(cemcd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cemcd_core PRIVATE Eigen3::Eigen)
target_compile_definitions(cemcd_core PRIVATE EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN
                                              EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT EIGEN_MPL2_ONLY)
set_target_properties(cemcd_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# solver.threads: the split sweep runs its parts on OpenMP threads (without
# OpenMP they run one after the other: the same bits, see src/parts.hpp).
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(cemcd_core PUBLIC OpenMP::OpenMP_CXX)
endif()

# The command-line program: case files, outputs, benchmark.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
file(GLOB CEMCD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER CEMCD_CLI_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(cemcd_cli STATIC ${CEMCD_CLI_SOURCES})
target_include_directories(cemcd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(cemcd_cli PUBLIC cemcd_core tomlplusplus::tomlplusplus CLI11::CLI11
                                       fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(cemcd_cli PUBLIC CEMCD_VERSION="${PROJECT_VERSION}")
add_executable(cemcd ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
target_link_libraries(cemcd PRIVATE cemcd_cli)
