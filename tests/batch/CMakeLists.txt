# Batch / compare / golden: helper unit tests, end-to-end tests of the real `tpps` binary
# (tests/batch/cli_batch_test.py, Python 3 stdlib only) and the golden scenes per backend.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(tpps_batch_helpers_test
  batch_helpers_test.cpp
  file_io_test.cpp
  pipeline_helpers_test.cpp
  ${PROJECT_SOURCE_DIR}/cli/env_flags.cpp
  ${PROJECT_SOURCE_DIR}/cli/junit_report.cpp
  ${PROJECT_SOURCE_DIR}/cli/scene_set.cpp
  ${PROJECT_SOURCE_DIR}/cli/term_style.cpp
  ${PROJECT_SOURCE_DIR}/cli/file_io.cpp
  ${PROJECT_SOURCE_DIR}/cli/batch_names.cpp
  ${PROJECT_SOURCE_DIR}/cli/batch_manifest.cpp
  ${PROJECT_SOURCE_DIR}/cli/batch_progress.cpp
  ${PROJECT_SOURCE_DIR}/cli/image_compare.cpp)
target_link_libraries(tpps_batch_helpers_test PRIVATE tpps_core CLI11::CLI11 GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO)
gtest_discover_tests(tpps_batch_helpers_test TEST_PREFIX "batch_helpers." DISCOVERY_TIMEOUT 60)

set(TPPS_BATCH_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(test turntable broken_dir jsonl_names_shards kill_resume compare golden)
  add_test(NAME batch_cli.${test}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_batch_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${TPPS_BATCH_WORK} ${test})
  set_tests_properties(batch_cli.${test} PROPERTIES TIMEOUT 300 LABELS batch)
endforeach()

# Hostile input (issue #17): every CLI reproducer as a regression test.
foreach(test batch_deep_nesting batch_unreadable_scenes batch_invalid_utf8 inputs huge_images output_symlinks
             io_errors)
  add_test(NAME batch_cli_hostile.${test}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_hostile_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${TPPS_BATCH_WORK} ${test})
  set_tests_properties(batch_cli_hostile.${test} PROPERTIES TIMEOUT 300 LABELS batch)
endforeach()

# The CLI in pipelines (issue 14): -o - to stdout, --set, serve flags from TPPS_* variables,
# exit codes 0/1/2/3, progress and NO_COLOR, golden --junit. Decodes images with oiiotool/idiff.
find_program(TPPS_OIIOTOOL oiiotool REQUIRED)
foreach(test stdout_image set serve_env exit_codes no_color junit)
  add_test(NAME batch_cli_pipeline.${test}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_pipeline_test.py
                   $<TARGET_FILE:tpps> ${PROJECT_SOURCE_DIR} ${TPPS_BATCH_WORK} ${test})
  set_tests_properties(batch_cli_pipeline.${test} PROPERTIES TIMEOUT 300 LABELS batch)
endforeach()

# The project's golden images (tests/golden, documented thresholds in each scene or the
# defaults of `tpps golden`) through every backend; actual/diff images land in the build tree.
# A backend this machine cannot create is skipped, not failed.
foreach(backend egl-device egl-surfaceless osmesa)
  add_test(NAME golden.${backend}
           COMMAND $<TARGET_FILE:tpps> golden ${PROJECT_SOURCE_DIR}/tests/golden --backend ${backend}
                   --output-dir ${CMAKE_CURRENT_BINARY_DIR}/golden-${backend})
  set_tests_properties(golden.${backend} PROPERTIES TIMEOUT 300 LABELS golden
                       SKIP_REGULAR_EXPRESSION "could not create a headless OpenGL")
endforeach()
