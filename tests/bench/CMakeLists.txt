# bench/plot.py on a synthetic bench file: the charts are written and the equal-frame-time
# table interpolates the tessellation sweep as documented.
find_program(TPPS_PLOT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with python3-matplotlib
if(TPPS_PLOT_PYTHON3)
  add_test(NAME bench.plot
           COMMAND ${TPPS_PLOT_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py ${PROJECT_SOURCE_DIR}/bench/plot.py)
  set_tests_properties(bench.plot PROPERTIES TIMEOUT 120 LABELS bench)
else()
  message(STATUS "python3 not found: bench.plot is not registered")
endif()
