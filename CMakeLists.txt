cmake_minimum_required(VERSION 3.16)
project(irk VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Constrained inverse redundant kinematics: one QP per control cycle")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(IRK_TOP_LEVEL ON)
else()
  set(IRK_TOP_LEVEL OFF)
endif()

option(IRK_BUILD_TESTS "Build the GoogleTest suite" ${IRK_TOP_LEVEL})
option(IRK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${IRK_TOP_LEVEL})
option(IRK_BUILD_APPS "Build the irk command line tool" ON)
option(IRK_BUILD_PYTHON "Build the Python module (when Python and pybind11 are found)" ON)
option(IRK_BUILD_VIEWER "Build the 3-D viewer into the library (when node and viewer/node_modules are found)" ON)
option(IRK_INSTALL "Generate the install and export rules" ${IRK_TOP_LEVEL})
option(IRK_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IRK_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies IRK_SANITIZE)" OFF)
set(IRK_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the real robots and point clouds used by tests (may be absent)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)

if(IRK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IRK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(IRK_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
endif()

if(IRK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen turns its "malloc is already aligned" assumption off under AddressSanitizer, while the
  # Debian builds of KDL (whose Eigen instantiations the tests link) keep it on: allocation and free
  # would then pair up differently. glibc's malloc aligns to 16 bytes on x86_64, so keep it on here too.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)

# A shared library of the project: alias irk::<export_name>, versioned, public include/, warnings,
# and (with IRK_INSTALL) installed into the irkTargets export with its headers.
function(irk_library target export_name)
  add_library(irk::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                        EXPORT_NAME ${export_name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(IRK_INSTALL)
    install(TARGETS ${target} EXPORT irkTargets
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY include/irk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

if(IRK_BUILD_TESTS)
  enable_testing()  # before any folder adds its tests (python/ does)
endif()
add_subdirectory(libirk)
add_subdirectory(geometry)
add_subdirectory(plant)
add_subdirectory(scenario)
if(IRK_BUILD_APPS OR IRK_BUILD_TESTS OR IRK_BUILD_BENCHMARKS)
  add_subdirectory(bench/support)  # the KDL reference and the benchmark scenes
endif()
if(IRK_BUILD_APPS)
  add_subdirectory(apps)
endif()
set(IRK_PYTHON_BUILT OFF)
if(IRK_BUILD_PYTHON AND NOT IRK_SANITIZE)
  add_subdirectory(python)
endif()

if(IRK_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(examples/cpp)
  # The examples, run as a new user would (skipped without the shared folder's robots).
  add_test(NAME examples.cpp_follow_circle COMMAND follow_circle ${IRK_SHARED_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(examples.cpp_follow_circle PROPERTIES LABELS examples SKIP_RETURN_CODE 77
                       PASS_REGULAR_EXPRESSION "closest approach to the ball")
  if(IRK_BUILD_APPS AND IRK_BUILD_VIEWER AND NOT IRK_SANITIZE)
    add_subdirectory(viewer)  # the browser tests
  endif()
endif()
if(IRK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(IRK_FUZZ)
  add_subdirectory(fuzz)
endif()

if(IRK_INSTALL)
  include(CMakePackageConfigHelpers)
  install(EXPORT irkTargets NAMESPACE irk:: FILE irkTargets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irk)
  configure_package_config_file(cmake/irkConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/irkConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irk)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/irkConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/irkConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/irkConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irk)
endif()
