# One executable per test_*.cpp (few translation units: CGAL headers compile slowly).
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB QMS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The slowest translation units first (the optimizer's instantiations), so that a parallel
# build does not end with one of them compiling alone.
foreach(slow test_fidelity test_optimizer test_optimizer_modes)
  list(REMOVE_ITEM QMS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${slow}.cpp)
  list(PREPEND QMS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${slow}.cpp)
endforeach()
foreach(src ${QMS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE CGAL::Quad_mesh_structure GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    QMS_SHARED_MESHES_DIR="${QMS_SHARED_MESHES_DIR}"
    QMS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # End-to-end tests run the command-line tool as a user would; only they wait for it to be
  # built (a dependency holds back the compilation of the whole target).
  file(STRINGS ${src} uses_cli REGEX "QMS_CLI_PATH")
  if(TARGET quad_mesh_structure AND uses_cli)
    target_compile_definitions(${name} PRIVATE QMS_CLI_PATH="$<TARGET_FILE:quad_mesh_structure>")
    add_dependencies(${name} quad_mesh_structure)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

