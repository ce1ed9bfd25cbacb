# The persistent program cache across processes: end-to-end through the real `tpps render`
# (tests/program_cache/cli_program_cache_test.py, Python 3 stdlib only). The file format and
# the driver's use of it have unit tests in tests/unit/program_cache_test.cpp.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(TPPS_PROGRAM_CACHE_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(test second_process curved disabled concurrent corrupt batch_then_render)
  add_test(NAME program_cache_cli.${test}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_program_cache_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${TPPS_PROGRAM_CACHE_WORK} ${test})
  set_tests_properties(program_cache_cli.${test} PROPERTIES TIMEOUT 300 LABELS program_cache)
endforeach()
