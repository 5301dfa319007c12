# Layout guard probe, built inside the chroot with the plugin's exact flags.
# Only the object file is needed (see layout_probe.cpp for why it is not linked).
cmake_minimum_required(VERSION 3.16)
project(cemcd_layout_guard CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../yade_flags.cmake)
add_library(layout_probe OBJECT layout_probe.cpp)
target_link_libraries(layout_probe PRIVATE cemcd::yade_flags)
set_target_properties(layout_probe PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                              POSITION_INDEPENDENT_CODE ON)
# What check_layout.sh compares with the installed yade.config.features.
string(REPLACE ";" " " _cemcd_feats "${CEMCD_YADE_FEATURES}")
string(REPLACE ";" " " _cemcd_defs "${CEMCD_YADE_DEFINES}")
file(WRITE "${CMAKE_BINARY_DIR}/cemcd_yade_flags.txt" "features=${_cemcd_feats}\ndefines=${_cemcd_defs}\n")
