# The Python package `warmstart` (docs/python.md): the C++ module warmstart._core (pybind11, every
# python/*.cc) and the pure-Python files of python/warmstart/, laid out together in
# <build>/python/warmstart so that PYTHONPATH=<build>/python imports it from the build tree, and
# installed (component "python") where Debian's python3 finds it.
# Sanitizer and fuzzing builds instrument the libraries, which Debian's python3 cannot load.
if(WARMSTART_SANITIZE OR WARMSTART_TSAN OR WARMSTART_FUZZ)
  message(STATUS "warmstart: no Python package in sanitizer or fuzzing builds")
  return()
endif()

# Debian's python3 (with its numpy and torch), not a python3 earlier on PATH.
if(EXISTS /usr/bin/python3 AND NOT PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG QUIET
             HINTS /usr/lib/cmake/pybind11 /usr/lib/python3/dist-packages/pybind11/share/cmake/pybind11)
if(NOT pybind11_FOUND)
  message(STATUS "warmstart: pybind11 not found (python3-pybind11, pybind11-dev): no Python package")
  return()
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/warmstart)
# Where Debian's python3 looks for packages under the install prefix (/usr/local by default:
# /usr/local/lib/python3.11/dist-packages).
set(WARMSTART_PYTHON_INSTALL_DIR
    lib/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/dist-packages
    CACHE STRING "where `cmake --install` puts the Python package, relative to the prefix")
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM binding_sources ${CMAKE_CURRENT_SOURCE_DIR}/python_plugin.cc)
pybind11_add_module(warmstart_python_core ${binding_sources})
set_target_properties(warmstart_python_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(warmstart_python_core PRIVATE warmstart_cli)
target_include_directories(warmstart_python_core PRIVATE ${PROJECT_SOURCE_DIR})
if(TARGET warmstart_learning_torch)
  add_dependencies(warmstart_python_core warmstart_learning_torch)
endif()

# `warmstart --plugin FILE.py`: the interpreter embedded in a C++ program (python_plugin.cc).
add_library(warmstart_python_plugin SHARED python_plugin.cc)
set_target_properties(warmstart_python_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(warmstart_python_plugin PRIVATE pybind11::embed warmstart_planning)
target_include_directories(warmstart_python_plugin PRIVATE ${PROJECT_SOURCE_DIR})
get_filename_component(libpython_real ${PYTHON_LIBRARY} REALPATH)
get_filename_component(libpython_name ${libpython_real} NAME)
target_compile_definitions(warmstart_python_plugin PRIVATE WARMSTART_LIBPYTHON="${libpython_name}")
# The CLI's `--plugin FILE.py` opens it (apps/cli.h): installed under
# lib/python3.X/dist-packages/warmstart beside bin/, or in this build tree.
target_compile_definitions(warmstart_cli PRIVATE
  WARMSTART_PYTHON_PLUGIN_BUILD_PATH="$<TARGET_FILE:warmstart_python_plugin>"
  WARMSTART_PYTHON_PLUGIN_INSTALL_SUBDIR="${WARMSTART_PYTHON_INSTALL_DIR}/warmstart")

# The pure-Python files, copied beside the module at every build.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/warmstart/*.py)
set(copied_files "")
foreach(file IN LISTS package_files)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${package_dir}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND copied_files ${package_dir}/${name})
endforeach()
add_custom_target(warmstart_python ALL DEPENDS ${copied_files} warmstart_python_core
                  warmstart_python_plugin)

install(TARGETS warmstart_python_core LIBRARY DESTINATION ${WARMSTART_PYTHON_INSTALL_DIR}/warmstart
        COMPONENT python)
install(FILES ${package_files} DESTINATION ${WARMSTART_PYTHON_INSTALL_DIR}/warmstart
        COMPONENT python)
install(TARGETS warmstart_python_plugin LIBRARY
        DESTINATION ${WARMSTART_PYTHON_INSTALL_DIR}/warmstart COMPONENT python)
# The network library, beside the module that opens it (learning/torch_library.h).
if(TARGET warmstart_learning_torch)
  install(TARGETS warmstart_learning_torch LIBRARY
          DESTINATION ${WARMSTART_PYTHON_INSTALL_DIR}/warmstart COMPONENT python)
endif()
