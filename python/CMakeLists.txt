# The Python module `cemcd` (docs/python.md): the extension cemcd._core
# (pybind11, on the core and the case-file layer) and the package's Python
# files, put together in ${CMAKE_BINARY_DIR}/python/cemcd, the folder that
# scripts/setup.sh puts on /usr/bin/python3's path.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

set(CEMCD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/cemcd)
file(GLOB CEMCD_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(cemcd_python MODULE NO_EXTRAS ${CEMCD_PY_SOURCES})
set_target_properties(cemcd_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CEMCD_PYTHON_DIR})
# The module links the case-file layer into a shared object.
set_target_properties(cemcd_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(cemcd_python PRIVATE cemcd_cli)

# The package's Python files, copied beside the extension at every build (a
# changed file is copied again).
file(GLOB CEMCD_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cemcd/*.py)
set(copied)
foreach(f ${CEMCD_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${CEMCD_PYTHON_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${CEMCD_PYTHON_DIR}/${name}
                     DEPENDS ${f} VERBATIM)
  list(APPEND copied ${CEMCD_PYTHON_DIR}/${name})
endforeach()
add_custom_target(cemcd_python_files ALL DEPENDS ${copied})
add_dependencies(cemcd_python cemcd_python_files)
