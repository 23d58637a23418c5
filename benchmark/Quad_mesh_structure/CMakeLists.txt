# One Google Benchmark program per bench_*.cpp. CI builds them and runs each once on a small
# input (the "smoke" tests below) so they do not rot; no test asserts a time.
file(GLOB QMS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${QMS_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE CGAL::Quad_mesh_structure benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE QMS_SHARED_MESHES_DIR="${QMS_SHARED_MESHES_DIR}")
  if(BUILD_TESTING)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_filter=Smoke --benchmark_min_time=0.001)
  endif()
endforeach()

# Small helper programs (tool_*.cpp), not benchmarks: no smoke test.
add_executable(tool_make_cubes ${CMAKE_CURRENT_SOURCE_DIR}/tool_make_cubes.cpp)
target_link_libraries(tool_make_cubes PRIVATE CGAL::Quad_mesh_structure)

# The soak test of issue 8 (100,000 random GP-operators with invariant checks): not in `all`
# and not in CI; `cmake --build build --target soak_gp_operators && build/bin/soak_gp_operators`.
add_executable(soak_gp_operators EXCLUDE_FROM_ALL soak_gp_operators.cpp)
target_link_libraries(soak_gp_operators PRIVATE CGAL::Quad_mesh_structure benchmark::benchmark)
target_compile_definitions(soak_gp_operators PRIVATE QMS_SHARED_MESHES_DIR="${QMS_SHARED_MESHES_DIR}")

# The quad-loop reduction's figures on the meshes of issue 28 (a plain program, not a Google
# Benchmark: one run per mesh, `build/bin/quad_loop_reduction`).
add_executable(quad_loop_reduction ${CMAKE_CURRENT_SOURCE_DIR}/quad_loop_reduction.cpp)
target_link_libraries(quad_loop_reduction PRIVATE CGAL::Quad_mesh_structure)
target_compile_definitions(quad_loop_reduction PRIVATE QMS_SHARED_MESHES_DIR="${QMS_SHARED_MESHES_DIR}")
