# The Blender add-on (one file) and its headless test, run when Blender is installed.
install(FILES quad_structure_addon.py DESTINATION ${CMAKE_INSTALL_DATADIR}/quad_mesh_structure/blender)

find_program(QMS_BLENDER_EXECUTABLE blender)
if(BUILD_TESTING AND QMS_BLENDER_EXECUTABLE AND TARGET quad_mesh_structure)
  add_test(NAME blender_addon
           COMMAND ${QMS_BLENDER_EXECUTABLE} -b --factory-startup --python-exit-code 1
                   --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_addon.py --
                   ${QMS_PYTHON_MODULE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
                   ${QMS_SHARED_MESHES_DIR}/botijo_miq_qex_1056q.obj $<TARGET_FILE:quad_mesh_structure>)
  set_tests_properties(blender_addon PROPERTIES TIMEOUT 300)
elseif(BUILD_TESTING)
  message(STATUS "Blender not found: the add-on's test (blender_addon) is not registered")
endif()
