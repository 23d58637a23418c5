cmake_minimum_required(VERSION 3.16)
project(Quad_mesh_structure VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# CTest first: CGAL's CMake declares BUILD_TESTING OFF otherwise.
include(CTest)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)
find_package(Boost REQUIRED COMPONENTS graph)
find_package(Threads REQUIRED) # the optimizer's number_of_threads (std::thread)

option(QMS_BUILD_TOOLS "Build the quad_mesh_structure command-line tool" ON)
option(QMS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(QMS_BUILD_EXAMPLES "Build the examples" ON)
set(QMS_SHARED_MESHES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/meshes"
    CACHE PATH "Folder with the shared real quad meshes used by tests and benchmarks")

# The header-only package target.
add_library(Quad_mesh_structure INTERFACE)
add_library(CGAL::Quad_mesh_structure ALIAS Quad_mesh_structure)
target_include_directories(Quad_mesh_structure INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(Quad_mesh_structure INTERFACE cxx_std_17)
target_link_libraries(Quad_mesh_structure INTERFACE CGAL::CGAL CGAL::Eigen3_support Threads::Threads)

if(QMS_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# The Python module, for /usr/bin/python3 (Debian's, which Blender 3.4 embeds) unless
# Python3_EXECUTABLE says otherwise: built whenever that Python has pybind11.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(qms_pybind11_found OFF)
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                  OUTPUT_VARIABLE qms_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 CONFIG QUIET HINTS ${qms_pybind11_dir})
  set(qms_pybind11_found ${pybind11_FOUND})
endif()
option(QMS_BUILD_PYTHON "Build the Python module quad_mesh_structure (needs pybind11)" ${qms_pybind11_found})
if(QMS_BUILD_PYTHON)
  if(NOT qms_pybind11_found)
    message(FATAL_ERROR "QMS_BUILD_PYTHON is ON but pybind11 was not found for ${Python3_EXECUTABLE}")
  endif()
  set(QMS_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python)
  # Where Debian's python3 looks for modules installed under a prefix (/usr/local by default).
  set(QMS_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Install folder of the Python module, relative to CMAKE_INSTALL_PREFIX")
  add_subdirectory(python)
  include(GNUInstallDirs)
  add_subdirectory(blender)
endif()
if(QMS_BUILD_EXAMPLES)
  add_subdirectory(examples/Quad_mesh_structure)
endif()
# Doxygen manual (target `doc`, not part of `all`) and the figure helper.
add_subdirectory(doc/Quad_mesh_structure)
if(BUILD_TESTING)
  add_subdirectory(test/Quad_mesh_structure)
  add_test(NAME consumer_project
           COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_consumer.cmake)
  set_tests_properties(consumer_project PROPERTIES TIMEOUT 600)
endif()
if(QMS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmark/Quad_mesh_structure)
  endif()
endif()

# Installation with a CMake package config, so outside projects can
# find_package(Quad_mesh_structure) and link CGAL::Quad_mesh_structure.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/CGAL DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Quad_mesh_structure EXPORT Quad_mesh_structureTargets)
install(EXPORT Quad_mesh_structureTargets NAMESPACE CGAL::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quad_mesh_structure)
configure_package_config_file(cmake/Quad_mesh_structureConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/Quad_mesh_structureConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quad_mesh_structure)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/Quad_mesh_structureConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/Quad_mesh_structureConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/Quad_mesh_structureConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Quad_mesh_structure)
if(QMS_BUILD_TOOLS)
  install(TARGETS quad_mesh_structure RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
