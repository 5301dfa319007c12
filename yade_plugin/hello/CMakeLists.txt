# Proof-of-load YADE plugin: libcemcd_hello.so. Configure inside the chroot,
# e.g. via scripts/yade/build_plugin.sh yade_plugin/hello
cmake_minimum_required(VERSION 3.16)
project(cemcd_hello CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../yade_flags.cmake)
cemcd_add_yade_plugin(cemcd_hello CemcdHelloEngine.cpp)
install(TARGETS cemcd_hello LIBRARY DESTINATION .)
