# The Embree peer (renderer/peer): its self-checks against the exact oracle, and the seeded
# random-scene property test of every GLSL method against it.
file(GLOB TPPS_PEER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpps_peer_tests ${TPPS_PEER_TEST_SOURCES})
target_link_libraries(tpps_peer_tests PRIVATE tpps_peer GTest::gtest GTest::gtest_main)
gtest_discover_tests(tpps_peer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
target_compile_definitions(tpps_peer_tests PRIVATE TPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
