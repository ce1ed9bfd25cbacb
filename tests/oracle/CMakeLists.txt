# The oracle's own test binary: exact self-checks (rationals, CGAL cross-check, hulls),
# the GPU-vs-exact property and regression tests, the accuracy report and stability suite.
find_package(CGAL CONFIG REQUIRED)
file(GLOB TPPS_ORACLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpps_oracle_tests ${TPPS_ORACLE_TEST_SOURCES})
target_link_libraries(tpps_oracle_tests PRIVATE tpps_renderer CGAL::CGAL GTest::gtest GTest::gtest_main)
target_compile_definitions(tpps_oracle_tests PRIVATE TPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tpps_oracle_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
