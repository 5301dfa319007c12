# Google Benchmark kernels of the solver's hot paths (kernels.cpp). Off with
# -DCEMCD_BUILD_BENCH=OFF; `cemcd bench` needs none of this.
find_package(benchmark REQUIRED)
add_executable(cemcd_bench kernels.cpp)
target_link_libraries(cemcd_bench PRIVATE cemcd_core benchmark::benchmark)
target_include_directories(cemcd_bench PRIVATE ${PROJECT_SOURCE_DIR}/standalone/src)
