# The Python module `quad_mesh_structure` (pybind11) and its pytest tests. Its reports are the
# tool's (tools/report_json.h), built with nlohmann-json.
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "The Python module needs nlohmann-json 3 (Debian: apt-get install nlohmann-json3-dev, "
                      "or bash scripts/setup.sh); -DQMS_BUILD_PYTHON=OFF builds without the module")
endif()
# NO_EXTRAS: no LTO (one translation unit gains nothing from it, and the link takes longer).
pybind11_add_module(quad_mesh_structure_python MODULE NO_EXTRAS quad_mesh_structure_module.cpp)
set_target_properties(quad_mesh_structure_python PROPERTIES
  OUTPUT_NAME quad_mesh_structure
  LIBRARY_OUTPUT_DIRECTORY ${QMS_PYTHON_MODULE_DIR})
target_include_directories(quad_mesh_structure_python PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_compile_definitions(quad_mesh_structure_python PRIVATE QMS_VERSION="${PROJECT_VERSION}")
target_link_libraries(quad_mesh_structure_python PRIVATE CGAL::Quad_mesh_structure nlohmann_json::nlohmann_json)
# The stubs beside the module, so that the build directory is a complete PYTHONPATH entry.
configure_file(quad_mesh_structure.pyi ${QMS_PYTHON_MODULE_DIR}/quad_mesh_structure.pyi COPYONLY)

install(TARGETS quad_mesh_structure_python LIBRARY DESTINATION ${QMS_PYTHON_INSTALL_DIR})
install(FILES quad_mesh_structure.pyi DESTINATION ${QMS_PYTHON_INSTALL_DIR})

if(BUILD_TESTING)
  # pytest with the built module first on the path; the CLI for the agreement tests.
  set(qms_pytest_env "PYTHONPATH=${QMS_PYTHON_MODULE_DIR}" "QMS_SHARED_MESHES_DIR=${QMS_SHARED_MESHES_DIR}")
  if(TARGET quad_mesh_structure)
    list(APPEND qms_pytest_env "QMS_CLI=$<TARGET_FILE:quad_mesh_structure>")
  endif()
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${qms_pytest_env}" TIMEOUT 600)
endif()
