# tpps_oracle: the exact CPU oracle (CGAL). Its own library: CGAL compiles slowly and needs
# -frounding-math; nothing on the GPU request path includes it.
find_package(CGAL CONFIG REQUIRED)
file(GLOB TPPS_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tpps_oracle STATIC ${TPPS_ORACLE_SOURCES})
target_include_directories(tpps_oracle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tpps_oracle PUBLIC tpps_core PRIVATE CGAL::CGAL Threads::Threads)
# The oracle registers `exact` with the core's frame producer from a static initializer
# (register_exact.cpp) that nothing references, so programs link it whole: link
# tpps_oracle_methods, never tpps_oracle itself (CMake refuses to mix the two).
add_library(tpps_oracle_methods INTERFACE)
target_link_libraries(tpps_oracle_methods INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,tpps_oracle>")
