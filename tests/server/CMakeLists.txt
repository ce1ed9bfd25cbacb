# HTTP service tests: the real server in-process on an ephemeral port (GoogleTest +
# httplib::Client), and the viewer page in headless Chromium (Python, stdlib only).
include(GoogleTest)
file(GLOB TPPS_SERVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpps_server_tests ${TPPS_SERVER_TEST_SOURCES})
find_package(ZLIB REQUIRED)  # the raw-protocol test gzips bodies
target_link_libraries(tpps_server_tests PRIVATE tpps_server GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO ZLIB::ZLIB)
target_compile_definitions(tpps_server_tests PRIVATE TPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tpps_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# `tpps serve` as a process: SIGTERM drains and exits 0 (idle and under load), GL failure
# injection and recovery; the viewer page in Chromium.
find_program(TPPS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TPPS_PYTHON3)
  find_program(TPPS_PYTHON3 python3)
endif()
find_program(TPPS_CHROMIUM NAMES chromium chromium-browser)
if(TPPS_PYTHON3)
  add_test(NAME server.serve_process
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/serve_process_test.py $<TARGET_FILE:tpps>)
  set_tests_properties(server.serve_process PROPERTIES TIMEOUT 120)
  # SIGTERM with jobs queued: every answer whole (PNG decodes / clean 503 JSON), exit 0.
  add_test(NAME server.sigterm_load
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/sigterm_load_test.py $<TARGET_FILE:tpps>)
  set_tests_properties(server.sigterm_load PROPERTIES TIMEOUT 300)
  # TPPS_FAULT_INJECT: a failed draw answers 503, the context is rebuilt, /healthz recovers.
  add_test(NAME server.fault_inject
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/fault_inject_test.py $<TARGET_FILE:tpps>)
  set_tests_properties(server.fault_inject PROPERTIES TIMEOUT 120)
  # Issue 17's hostile requests (nesting, bombs, floods, framing, slow clients): 4xx, alive.
  add_test(NAME server.hostile_input
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input_test.py $<TARGET_FILE:tpps>)
  set_tests_properties(server.hostile_input PROPERTIES TIMEOUT 300)
  # /metrics passes Prometheus' own format check (Debian prometheus: promtool).
  find_program(TPPS_PROMTOOL promtool)
  if(TPPS_PROMTOOL)
    add_test(NAME server.metrics_promtool
             COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/metrics_promtool_test.py $<TARGET_FILE:tpps> ${TPPS_PROMTOOL})
    set_tests_properties(server.metrics_promtool PROPERTIES TIMEOUT 120)
  else()
    message(STATUS "promtool not found: the metrics format test is not registered (scripts/install-deps.sh installs it)")
  endif()
  # The OpenAPI document: valid OpenAPI 3.1, and its schemas agree with the validator on
  # the examples, golden scenes and fuzz corpus; Schemathesis against the live service.
  # Both make (once per build directory) a venv with PyPI packages: tests/server/api_venv.py.
  add_test(NAME server.openapi_schema
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/openapi_schema_test.py $<TARGET_FILE:tpps>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/api-venv)
  set_tests_properties(server.openapi_schema PROPERTIES TIMEOUT 300)
  add_test(NAME server.schemathesis
           COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/schemathesis_test.py $<TARGET_FILE:tpps>
                   ${CMAKE_CURRENT_BINARY_DIR}/api-venv ${CMAKE_CURRENT_BINARY_DIR}/schemathesis)
  set_tests_properties(server.schemathesis PROPERTIES TIMEOUT 900)
  if(TPPS_CHROMIUM)
    add_test(NAME server.viewer_page
             COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page_test.py $<TARGET_FILE:tpps> ${TPPS_CHROMIUM})
    set_tests_properties(server.viewer_page PROPERTIES TIMEOUT 180)
    add_test(NAME server.viewer_cross_origin
             COMMAND ${TPPS_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page_test.py $<TARGET_FILE:tpps> ${TPPS_CHROMIUM}
                     --cross-origin)
    set_tests_properties(server.viewer_cross_origin PROPERTIES TIMEOUT 180)
  else()
    message(STATUS "chromium not found: the viewer page test is not registered (scripts/install-deps.sh installs it)")
  endif()
endif()
