# The Python package `irk`: the compiled module irk._irk (pybind11) and the thin pure-Python layer
# in irk/ with its type stubs. Built into <build>/python/irk (PYTHONPATH=<build>/python) and
# installed into <prefix>/lib/python3.X/site-packages/irk.
# Debian's interpreter, where python3-numpy and python3-pytest put their packages, unless another is
# named with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the irk module is built for")
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE IRK_NUMPY_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND OR IRK_NUMPY_MISSING)
  message(STATUS "irk: the Python module is not built (needs Python 3 with its headers, pybind11 and NumPy: "
                 "Debian's python3-dev, pybind11-dev and python3-numpy)")
  set(IRK_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(IRK_PYTHON_BUILT ON PARENT_SCOPE)
set(IRK_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

pybind11_add_module(irk_python MODULE NO_EXTRAS  # no LTO: the binding calls into the shared libraries anyway
  src/module.cpp
  src/arrays.cpp
  src/bind_model.cpp
  src/bind_control.cpp
  src/bind_geometry.cpp
  src/bind_scenario.cpp
  src/bind_tune.cpp
  src/bind_chart.cpp
  src/bind_plant.cpp
)
set(IRK_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/irk)
set_target_properties(irk_python PROPERTIES
  OUTPUT_NAME _irk
  LIBRARY_OUTPUT_DIRECTORY ${IRK_PYTHON_PACKAGE_DIR}
  # Installed beside the libraries: site-packages/irk -> ../../.. is the prefix's lib folder.
  INSTALL_RPATH "$ORIGIN/../../..")
target_link_libraries(irk_python PRIVATE irk::irk irk::geometry irk::scenario irk::plant)
target_compile_options(irk_python PRIVATE -Wall -Wextra)

# The pure-Python files, copied into the build tree's package; then the type stubs of the compiled
# module, generated from its own signatures and docstrings (python/stubgen.py).
set(IRK_PYTHON_FILES __init__.py py.typed campaign/__init__.py campaign/__main__.py campaign/episode.py
    campaign/reporting.py campaign/runner.py campaign/throughput.py campaign/spec.py campaign/store.py campaign/tuning.py)
add_custom_target(irk_python_files
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/irk ${IRK_PYTHON_PACKAGE_DIR}
  COMMENT "irk Python package files")
add_dependencies(irk_python irk_python_files)
add_custom_command(TARGET irk_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stubgen.py ${IRK_PYTHON_PACKAGE_DIR}/_irk.pyi
  COMMENT "irk Python type stubs")

if(IRK_INSTALL)
  set(IRK_PYTHON_SITE_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
      CACHE STRING "The site-packages folder cmake --install puts the package irk in (relative to the prefix)")
  set(IRK_PYTHON_INSTALL_DIR ${IRK_PYTHON_SITE_DIR}/irk)
  install(TARGETS irk_python LIBRARY DESTINATION ${IRK_PYTHON_INSTALL_DIR})
  list(TRANSFORM IRK_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/irk/ OUTPUT_VARIABLE IRK_PYTHON_SOURCES)
  foreach(source ${IRK_PYTHON_SOURCES})
    file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR}/irk ${source})
    get_filename_component(subfolder ${relative} DIRECTORY)
    install(FILES ${source} DESTINATION ${IRK_PYTHON_INSTALL_DIR}/${subfolder})
  endforeach()
  install(FILES ${IRK_PYTHON_PACKAGE_DIR}/_irk.pyi DESTINATION ${IRK_PYTHON_INSTALL_DIR})
endif()

# `irk campaign` runs `python3 -m irk.campaign` with this Python, on the package installed beside it
# or else on the build tree's.
if(TARGET irk_commands)
  target_compile_definitions(irk_commands PRIVATE IRK_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
                             IRK_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/python")
  if(IRK_INSTALL)
    target_compile_definitions(irk_commands PRIVATE IRK_PYTHON_SITE_DIR="${IRK_PYTHON_SITE_DIR}")
  endif()
endif()

if(IRK_BUILD_TESTS)
  # The C++ side of the kinematics comparison, and one ctest entry per pytest file (they run in
  # parallel). The tests write nothing into the source tree (no .pyc, no pytest cache). A file
  # whose tests pass but some skip (no ../shared, a program not built) exits with 77 (conftest.py),
  # which ctest shows as skipped; -rs names what was skipped and why.
  find_package(nlohmann_json REQUIRED)
  add_executable(irk_python_reference tests/kinematics_reference.cpp)
  target_link_libraries(irk_python_reference PRIVATE irk::irk nlohmann_json::nlohmann_json)
  file(GLOB IRK_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${IRK_PYTHON_TESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${test_name} PROPERTIES LABELS python SKIP_RETURN_CODE 77 ENVIRONMENT
      "IRK_PYTEST_SKIP_CODE=77;PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;IRK_PROJECT_DIR=${PROJECT_SOURCE_DIR};IRK_SHARED_DIR_DEFAULT=${IRK_SHARED_DIR};IRK_CLI=$<TARGET_FILE:irk_cli>;IRK_PYTHON_REFERENCE=$<TARGET_FILE:irk_python_reference>;IRK_FOLLOW_CIRCLE=$<TARGET_FILE:follow_circle>;IRK_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endif()
