# The command-line tool: CLI11 parses its arguments, nlohmann-json writes its reports (only the
# tool and the Python module need them; the library itself stays header-only without them).
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR "The quad_mesh_structure tool needs CLI11 (Debian: apt-get install libcli11-dev, "
                      "or bash scripts/setup.sh); -DQMS_BUILD_TOOLS=OFF builds without the tool")
endif()
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "The quad_mesh_structure tool needs nlohmann-json 3 (Debian: apt-get install "
                      "nlohmann-json3-dev, or bash scripts/setup.sh); -DQMS_BUILD_TOOLS=OFF builds without the tool")
endif()
add_executable(quad_mesh_structure quad_mesh_structure.cpp)
target_link_libraries(quad_mesh_structure PRIVATE CGAL::Quad_mesh_structure CLI11::CLI11 nlohmann_json::nlohmann_json)
