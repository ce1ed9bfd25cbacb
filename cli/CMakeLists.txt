# The `tpps` executable: thin subcommands over tpps_core.
file(GLOB TPPS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpps ${TPPS_CLI_SOURCES})
target_link_libraries(tpps PRIVATE tpps_renderer CLI11::CLI11)
set_target_properties(tpps PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET tpps_server)
  target_link_libraries(tpps PRIVATE tpps_server)
endif()
# Image reading and comparison (tpps compare / golden) use OpenImageIO directly.
target_link_libraries(tpps PRIVATE OpenImageIO::OpenImageIO)
