# Mesh export (`tpps mesh`, POST /v1/mesh): stdlib-only Python checks of the written files.
find_program(TPPS_MESH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TPPS_MESH_PYTHON3)
  add_test(NAME mesh_export COMMAND ${TPPS_MESH_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/mesh_test.py
           $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR})
  set_tests_properties(mesh_export PROPERTIES TIMEOUT 300 LABELS mesh)
endif()
