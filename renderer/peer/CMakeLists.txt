# tpps_peer: an independent ray caster (Intel Embree) over triangles of a solid, for the
# tests and the bench only (nothing on the request path links it). See peer.md.
find_package(embree 3 CONFIG REQUIRED)
file(GLOB TPPS_PEER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tpps_peer STATIC ${TPPS_PEER_SOURCES})
target_include_directories(tpps_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tpps_peer PUBLIC tpps_renderer PRIVATE embree)
