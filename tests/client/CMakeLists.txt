# The Python client (clients/python) and the notebook example, against `tpps serve` and the CLI.
find_program(TPPS_CLIENT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TPPS_CLIENT_PYTHON3)
  add_test(NAME python_client COMMAND ${TPPS_CLIENT_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/client_test.py
           $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR})
  add_test(NAME notebook_quickstart COMMAND ${TPPS_CLIENT_PYTHON3} -B
           ${PROJECT_SOURCE_DIR}/examples/notebook_quickstart.py ${CMAKE_CURRENT_BINARY_DIR}/quickstart.png)
  set_tests_properties(notebook_quickstart PROPERTIES
    ENVIRONMENT "TPPS_BINARY=$<TARGET_FILE:tpps>;PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python_client_install COMMAND ${TPPS_CLIENT_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_client notebook_quickstart python_client_install PROPERTIES TIMEOUT 300 LABELS client)
endif()

# The client against the OpenAPI document of a live `tpps serve` (jsonschema in a venv made
# once per build dir, seeing Debian's numpy and OpenImageIO).
if(TPPS_CLIENT_PYTHON3)
  add_test(NAME python_client_openapi COMMAND ${TPPS_CLIENT_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/openapi_client_test.py
           $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/client-venv)
  set_tests_properties(python_client_openapi PROPERTIES TIMEOUT 300 LABELS client)
endif()
