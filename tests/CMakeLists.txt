# Unit tests (GoogleTest, one binary) and end-to-end tests of the real CLI.
include(GoogleTest)
file(GLOB TPPS_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(tpps_unit_tests ${TPPS_UNIT_SOURCES})
target_link_libraries(tpps_unit_tests PRIVATE tpps_renderer GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO PNG::PNG ZLIB::ZLIB)
target_compile_definitions(tpps_unit_tests PRIVATE
  TPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TPPS_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(tpps_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Areas with their own test binaries and end-to-end tests (each has a CMakeLists.txt).
foreach(area oracle server batch e2e reference deploy bench mesh client program_cache trust peer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
