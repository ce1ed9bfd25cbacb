# Accuracy you can trust (issue 15), end to end through the real `tpps` binary: a scale sweep
# compared with OpenImageIO's idiff, solids that must be refused with a reason, and intersect
# answers at the edges of the input space (segments wholly inside, non-convex auto).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(test scale_sweep refusals intersect_edges)
  add_test(NAME trust_cli.${test}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/trust_cli_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${test})
  set_tests_properties(trust_cli.${test} PROPERTIES TIMEOUT 300 LABELS trust)
endforeach()
