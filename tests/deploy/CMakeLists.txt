# Static checks of docker/ (Dockerfile, compose, nginx, k8s): Docker does not run here. The
# test runs the built binary's `serve --help` / `batch --help` to check every flag passed.
find_program(TPPS_DEPLOY_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with python3-yaml
if(NOT TPPS_DEPLOY_PYTHON3)
  find_program(TPPS_DEPLOY_PYTHON3 python3)
endif()
if(TPPS_DEPLOY_PYTHON3)
  add_test(NAME deploy.config
           COMMAND ${TPPS_DEPLOY_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR})
  set_tests_properties(deploy.config PROPERTIES TIMEOUT 300 LABELS deploy)
else()
  message(STATUS "python3 not found: deploy.config is not registered")
endif()
