# The Python module wheeltrack (python/wheeltrack/: the package, python/src/: the bindings over
# wheeltrack_cli), built against Debian's python3 and python3-numpy with Debian's pybind11-dev.
# Optional: without them the core builds and this folder says why it is skipped.
#
# After the build:   PYTHONPATH=build/python /usr/bin/python3 -c "import wheeltrack"
# Installed:         cmake --install build --prefix P   ->   P/lib/python3/dist-packages/wheeltrack
#                    (WHEELTRACK_PYTHON_INSTALL_DIR changes the folder under P)

# The sanitizer build runs no Python (an ASan runtime in a module dlopened by python3 needs
# LD_PRELOAD): nothing to build here.
if(WHEELTRACK_SANITIZE)
  message(STATUS "wheeltrack Python module: skipped in the sanitizer build")
  return()
endif()

# PATH may hold a python3 without NumPy (pyenv): prefer Debian's unless the user chose one.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT Python3_Development.Module_FOUND)
  message(STATUS "wheeltrack Python module: skipped (python3-dev and python3-numpy not found "
                 "for ${Python3_EXECUTABLE})")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "wheeltrack Python module: skipped (pybind11-dev not found)")
  return()
endif()
message(STATUS "wheeltrack Python module: ${Python3_EXECUTABLE} (NumPy ${Python3_NumPy_VERSION}, "
               "pybind11 ${pybind11_VERSION})")

set(WHEELTRACK_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/wheeltrack)
file(GLOB WHEELTRACK_PYTHON_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# NO_EXTRAS: no link-time optimisation of the module (the static libraries are not built for it).
pybind11_add_module(wheeltrack_python MODULE NO_EXTRAS ${WHEELTRACK_PYTHON_BINDINGS})
target_link_libraries(wheeltrack_python PRIVATE wheeltrack_cli)
target_include_directories(wheeltrack_python PRIVATE ${PROJECT_SOURCE_DIR}/src/cli
                                                     ${PROJECT_SOURCE_DIR}/src)
set_target_properties(wheeltrack_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${WHEELTRACK_PYTHON_PACKAGE_DIR})

# The pure-Python files beside the module, copied at build time.
file(GLOB WHEELTRACK_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wheeltrack/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/wheeltrack/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/wheeltrack/py.typed)
set(WHEELTRACK_PYTHON_COPIES)
foreach(file ${WHEELTRACK_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${WHEELTRACK_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file}
                             ${WHEELTRACK_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND WHEELTRACK_PYTHON_COPIES ${WHEELTRACK_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(wheeltrack_python_files ALL DEPENDS ${WHEELTRACK_PYTHON_COPIES})
add_dependencies(wheeltrack_python wheeltrack_python_files)

set(WHEELTRACK_PYTHON_INSTALL_DIR lib/python3/dist-packages
    CACHE STRING "Folder under the install prefix that receives the package wheeltrack/")
install(TARGETS wheeltrack_python LIBRARY DESTINATION ${WHEELTRACK_PYTHON_INSTALL_DIR}/wheeltrack)
install(FILES ${WHEELTRACK_PYTHON_FILES} DESTINATION ${WHEELTRACK_PYTHON_INSTALL_DIR}/wheeltrack)

# pytest (python3-pytest) from ctest, in a few entries that run in parallel.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, scipy, matplotlib"
                RESULT_VARIABLE WHEELTRACK_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
if(WHEELTRACK_BUILD_TESTS AND WHEELTRACK_PYTEST_MISSING)
  message(STATUS "wheeltrack Python tests: skipped (python3-pytest, python3-scipy or "
                 "python3-matplotlib not found; scripts/install-deps.sh installs them)")
elseif(WHEELTRACK_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level enables testing
  set(WHEELTRACK_PYTEST_ENV
      PYTHONPATH=${PROJECT_BINARY_DIR}/python WHEELTRACK_BINARY=$<TARGET_FILE:wheeltrack>
      WHEELTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1)
  foreach(suite api runs calibration cross_check examples docs)
    add_test(NAME Python.${suite}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/tests/python/test_${suite}.py
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(Python.${suite} PROPERTIES ENVIRONMENT "${WHEELTRACK_PYTEST_ENV}"
                                                    TIMEOUT 300)
  endforeach()
endif()
