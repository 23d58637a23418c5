# An outside project: finds the installed package and links it.
cmake_minimum_required(VERSION 3.16)
project(qms_consumer CXX)
find_package(Quad_mesh_structure REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE CGAL::Quad_mesh_structure)
