# tpps_oracle: the exact CPU oracle (CGAL). Its own library: CGAL compiles slowly and needs
# -frounding-math; nothing on the GPU request path includes it.
find_package(CGAL CONFIG REQUIRED)
file(GLOB TPPS_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tpps_oracle STATIC ${TPPS_ORACLE_SOURCES})
target_include_directories(tpps_oracle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tpps_oracle PUBLIC tpps_core PRIVATE CGAL::CGAL Threads::Threads)
# tpps_core calls the oracle (render_api) and the oracle uses core types: a static-library
# cycle, which CMake resolves by repeating both on the link line.
set_property(TARGET tpps_oracle APPEND PROPERTY LINK_INTERFACE_MULTIPLICITY 3)
