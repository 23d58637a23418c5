# Documentation of the Quad_mesh_structure package, and the helper that turns the CLI's
# patch-coloured PLY into the figures of the manual.
#
# From the top-level CMakeLists.txt: add_subdirectory(doc/Quad_mesh_structure)
# Standalone (what scripts/render_figures.sh does):
#   cmake -S doc/Quad_mesh_structure -B build-figures && cmake --build build-figures --target base_complex_figure
#
# Targets (none is part of `all`):
#   doc                  runs Debian's doxygen on doc/Quad_mesh_structure/Doxyfile; fails on any
#                        warning (WARN_AS_ERROR = FAIL_ON_WARNINGS); HTML in <build>/doc/Quad_mesh_structure/html
#   base_complex_figure  the figure helper (tools/base_complex_figure.cpp)
cmake_minimum_required(VERSION 3.16)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(Quad_mesh_structure_doc LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  find_package(CGAL 5.5 REQUIRED)
  add_library(Quad_mesh_structure INTERFACE)
  target_include_directories(Quad_mesh_structure INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
  target_link_libraries(Quad_mesh_structure INTERFACE CGAL::CGAL)
  add_library(CGAL::Quad_mesh_structure ALIAS Quad_mesh_structure)
endif()

find_package(Doxygen 1.9 QUIET OPTIONAL_COMPONENTS dot)
set(QMS_DOC_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
if(DOXYGEN_FOUND)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory ${QMS_DOC_OUTPUT_DIR}
    COMMAND ${CMAKE_COMMAND} -E env QMS_DOC_OUTPUT=${QMS_DOC_OUTPUT_DIR} ${DOXYGEN_EXECUTABLE} Doxyfile
    COMMAND ${CMAKE_COMMAND} -E echo "Documentation: ${QMS_DOC_OUTPUT_DIR}/html/index.html"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Doxygen: Quad_mesh_structure manual and reference (fails on warnings)"
    VERBATIM)
else()
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E echo "doxygen not found: apt-get install doxygen graphviz, or run scripts/check_docs.sh"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()

add_executable(base_complex_figure EXCLUDE_FROM_ALL tools/base_complex_figure.cpp)
target_link_libraries(base_complex_figure PRIVATE CGAL::Quad_mesh_structure)
