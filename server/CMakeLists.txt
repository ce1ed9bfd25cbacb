# tpps_server: the HTTP service (`tpps serve`) over tpps_core — routes, the bounded render
# queue, metrics, and the viewer page (assets embedded in the binary).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB TPPS_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tpps_server STATIC ${TPPS_SERVER_SOURCES})
target_include_directories(tpps_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tpps_server PUBLIC tpps_renderer PkgConfig::HTTPLIB PRIVATE Threads::Threads)
file(GLOB TPPS_VIEWER_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
tpps_embed_files(tpps_server viewer FILES ${TPPS_VIEWER_ASSETS})
