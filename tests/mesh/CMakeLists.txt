# Mesh export (`tpps mesh`, POST /v1/mesh): stdlib-only Python checks of the written files.
find_program(TPPS_MESH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TPPS_MESH_PYTHON3)
  add_test(NAME mesh_export COMMAND ${TPPS_MESH_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/mesh_test.py
           $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR})
  set_tests_properties(mesh_export PROPERTIES TIMEOUT 300 LABELS mesh)
endif()

# glTF binary: trimesh and pygltflib (a venv made once per build dir), the HTTP answer; with
# node and npm, also the Khronos glTF-Validator (npm gltf-validator, installed once per build dir).
find_program(TPPS_MESH_NPM npm)
find_program(TPPS_MESH_NODE node)
if(TPPS_MESH_PYTHON3)
  set(TPPS_GLTF_VALIDATOR)
  if(TPPS_MESH_NPM AND TPPS_MESH_NODE)
    set(TPPS_GLTF_VALIDATOR ${TPPS_MESH_NODE} ${TPPS_MESH_NPM} ${CMAKE_CURRENT_BINARY_DIR}/gltf-validator)
  else()
    message(STATUS "node/npm not found: mesh_glb runs without the Khronos glTF-Validator")
  endif()
  add_test(NAME mesh_glb COMMAND ${TPPS_MESH_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/glb_test.py
           $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mesh-venv ${TPPS_GLTF_VALIDATOR})
  set_tests_properties(mesh_glb PROPERTIES TIMEOUT 300 LABELS mesh)
endif()
