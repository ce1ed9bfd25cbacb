# The curvilinear reference (renderer/reference): analytic answers for faceted and curved
# solids, closed form vs general path, determinism, throughput.
file(GLOB TPPS_REFERENCE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpps_reference_tests ${TPPS_REFERENCE_TEST_SOURCES})
target_link_libraries(tpps_reference_tests PRIVATE tpps_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(tpps_reference_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
