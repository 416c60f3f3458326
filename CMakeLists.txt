# SPDX-License-Identifier: MPL-2.0
cmake_minimum_required(VERSION 3.22)
project(isosym VERSION 0.1.0 LANGUAGES CXX)

option(ISOSYM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ISOSYM_BUILD_CLI "Build the isosym command-line tool" ON)
option(ISOSYM_BUILD_BENCH "Build the Google Benchmark targets" ON)

# Eigen's dense products (ZoomOut's nearest-neighbour searches, the Lanczos basis) run about
# twice as fast with AVX2/FMA. Every target gets the flag: Eigen's alignment depends on it, so
# translation units must agree. Turn it off for binaries that run on other CPUs.
option(ISOSYM_NATIVE "Compile for the building machine's CPU (-march=native)" ON)
if(ISOSYM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ISOSYM_HAS_MARCH_NATIVE)
  if(ISOSYM_HAS_MARCH_NATIVE)
    # Without AVX-512: GCC 12 warns (-Wmaybe-uninitialized) inside its AVX-512 intrinsics as
    # Eigen uses them, and AVX2/FMA already gives the speed-up.
    add_compile_options(-march=native -mno-avx512f)
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Where the read-only test data lives (../shared next to the checkout).
set(ISOSYM_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder with test data")

file(GLOB_RECURSE ISOSYM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(isosym STATIC ${ISOSYM_SOURCES})
add_library(isosym::isosym ALIAS isosym)
target_include_directories(isosym PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(isosym PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
target_compile_options(isosym PRIVATE -Wall -Wextra)
# CGAL asks for this to silence its own Release-mode assertions cost.
target_compile_definitions(isosym PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
# The library parallelises at its own level (OpenMP loops, the eigenbasis beside the search);
# Eigen's threaded products inside that spin-wait for peers the scheduler has put aside, and
# on a loaded machine burn the time away (the 8-vertex cube beside two busy processes: 16.3 s
# -> 10.0 s; cat2 3.96 -> 3.46 s; alone the same, median ratio 1.00 over the 21 TOSCA/FAUST
# shapes, and the same maps on all 31 dataset shapes). PUBLIC, so every caller's Eigen agrees.
target_compile_definitions(isosym PUBLIC EIGEN_DONT_PARALLELIZE)

# Eigen's alignment depends on the instruction set, so a program using the installed library
# must be compiled for the same one (an AVX2 library and an SSE caller free each other's
# matrices wrongly): the installed target carries the flag.
if(ISOSYM_NATIVE AND ISOSYM_HAS_MARCH_NATIVE)
  target_compile_options(isosym INTERFACE $<INSTALL_INTERFACE:-march=native -mno-avx512f>)
endif()

if(ISOSYM_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  file(GLOB ISOSYM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/isosym/*.cpp)
  add_executable(isosym_cli ${ISOSYM_CLI_SOURCES})
  set_target_properties(isosym_cli PROPERTIES OUTPUT_NAME isosym)
  target_link_libraries(isosym_cli PRIVATE isosym CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(isosym_cli PRIVATE -Wall -Wextra)
endif()

# The report viewer (web/): three.js and the page's code bundled by esbuild from
# web/node_modules (scripts/install-web.sh) into build/web/viewer.js, which `isosym report`
# copies next to each page. Without node or node_modules, reports carry a note instead.
set(ISOSYM_WEB_BUILD_DIR "${CMAKE_BINARY_DIR}/web")
find_program(ISOSYM_NODE node)
if(ISOSYM_NODE)
  add_custom_target(isosym_web ALL
    COMMAND ${ISOSYM_NODE} ${CMAKE_SOURCE_DIR}/web/bundle.mjs --out ${ISOSYM_WEB_BUILD_DIR}
    COMMENT "Bundling the report viewer (web/)" VERBATIM)
endif()
set_property(SOURCE ${CMAKE_SOURCE_DIR}/src/viz/report.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "ISOSYM_WEB_BUILD_DIR=\"${ISOSYM_WEB_BUILD_DIR}\""
  "ISOSYM_WEB_INSTALL_DIR=\"${CMAKE_INSTALL_PREFIX}/share/isosym/web\"")

# Python bindings (python/): the module `isosym` in build/python/, over the same library.
option(ISOSYM_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(ISOSYM_BUILD_PYTHON)
  # Debian's interpreter: scripts/install-deps.sh gives it numpy (python3-numpy); a python3
  # earlier on PATH (pyenv, a venv) may have none. -DPython3_EXECUTABLE=... overrides.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG)
  if(pybind11_FOUND AND Python3_FOUND)
    # NO_EXTRAS: no LTO (its serial-compilation warning) and no stripping.
    pybind11_add_module(isosym_python NO_EXTRAS ${CMAKE_SOURCE_DIR}/python/isosym_module.cpp)
    set_target_properties(isosym_python PROPERTIES OUTPUT_NAME isosym
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    target_link_libraries(isosym_python PRIVATE isosym)
    target_compile_options(isosym_python PRIVATE -Wall -Wextra)
  else()
    message(STATUS "isosym: pybind11 or Python 3 not found, no Python module")
  endif()
endif()

if(ISOSYM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB ISOSYM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(isosym_tests ${ISOSYM_TEST_SOURCES})
  target_link_libraries(isosym_tests PRIVATE isosym GTest::gtest_main CGAL::CGAL
    nlohmann_json::nlohmann_json)
  target_compile_options(isosym_tests PRIVATE -Wall -Wextra)
  target_compile_definitions(isosym_tests PRIVATE
    ISOSYM_SHARED_DIR="${ISOSYM_SHARED_DIR}"
    ISOSYM_CLI_PATH="$<$<TARGET_EXISTS:isosym_cli>:$<TARGET_FILE:isosym_cli>>"
    CGAL_DISABLE_ROUNDING_MATH_CHECK)
  include(GoogleTest)
  # Idle OpenMP threads sleep rather than spin (as the CLI runs itself): two tests run at once
  # on two cores, and a spinning thread of one takes the other's core.
  gtest_discover_tests(isosym_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
  # Headless-browser test of the demo report (tests/browser/): exits 77 (reported as skipped)
  # when chromium or web/node_modules is missing.
  if(ISOSYM_NODE AND TARGET isosym_cli)
    add_test(NAME browser.report_demo
      COMMAND ${ISOSYM_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/report_test.mjs
        --isosym $<TARGET_FILE:isosym_cli> --out ${CMAKE_BINARY_DIR}/browser-test
        --shared ${ISOSYM_SHARED_DIR})
  else()
    add_test(NAME browser.report_demo
      COMMAND sh -c "echo 'SKIPPED: node or the isosym CLI is not built'; exit 77")
  endif()
  set_tests_properties(browser.report_demo PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  # The Python module, used as a script would use it (tests/python/).
  if(TARGET isosym_python)
    add_test(NAME python.bindings
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/python/test_bindings.py
        --module-dir ${CMAKE_BINARY_DIR}/python --shared ${ISOSYM_SHARED_DIR})
    set_tests_properties(python.bindings PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
      ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endif()
endif()

if(ISOSYM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB ISOSYM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${ISOSYM_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE isosym benchmark::benchmark CGAL::CGAL)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    target_compile_definitions(${name} PRIVATE ISOSYM_SHARED_DIR="${ISOSYM_SHARED_DIR}"
      CGAL_DISABLE_ROUNDING_MATH_CHECK)
  endforeach()
endif()

# Installation: the library with find_package(isosym) support, the CLI, the report viewer and
# the Python module (examples/cpp uses the installed library; CTest install.consumer builds it).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS isosym EXPORT isosymTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/isosym DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT isosymTargets NAMESPACE isosym:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isosym)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/isosymConfig.cmake.in
  ${CMAKE_BINARY_DIR}/isosymConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isosym)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/isosymConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/isosymConfig.cmake ${CMAKE_BINARY_DIR}/isosymConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isosym)
if(TARGET isosym_cli)
  install(TARGETS isosym_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(ISOSYM_NODE)
  # Where an installed `isosym report` looks for the viewer (ISOSYM_WEB_INSTALL_DIR).
  install(DIRECTORY ${ISOSYM_WEB_BUILD_DIR}/ DESTINATION share/isosym/web OPTIONAL)
endif()
if(TARGET isosym_python)
  # Debian's interpreter looks in PREFIX/lib/python3.X/dist-packages (/usr/local by default).
  set(ISOSYM_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where (under the prefix) the Python module is installed")
  install(TARGETS isosym_python LIBRARY DESTINATION ${ISOSYM_PYTHON_INSTALL_DIR})
endif()

if(ISOSYM_BUILD_TESTS)
  # Installs into a scratch prefix and builds examples/cpp against it, then runs it on the
  # built-in pentapus: the installed headers, targets and flags make a working program.
  add_test(NAME install.consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_SOURCE_DIR}/cmake/test_install_consumer.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 600
    PASS_REGULAR_EXPRESSION "group D5, 10 symmetries")
endif()
