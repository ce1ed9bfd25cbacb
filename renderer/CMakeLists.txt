# tpps_core: the renderer library (no I/O beyond GL and in-memory encoding, no argv, no HTTP).
file(GLOB TPPS_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/expr/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/accuracy/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_library(tpps_core STATIC ${TPPS_CORE_SOURCES})
if(TPPS_SANITIZE)  # platform.cpp then pins the GL libraries, so LeakSanitizer can name their frames
  set_source_files_properties(gl/platform.cpp PROPERTIES COMPILE_DEFINITIONS TPPS_SANITIZE_BUILD)
endif()
target_include_directories(tpps_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(tpps_core PUBLIC TPPS_VERSION="${PROJECT_VERSION}")
target_link_libraries(tpps_core
  PUBLIC nlohmann_json::nlohmann_json glm::glm
  PRIVATE OpenGL::EGL glslang::glslang glslang::glslang-default-resource-limits
          OpenImageIO::OpenImageIO PNG::PNG ZLIB::ZLIB PkgConfig::LIBDEFLATE Threads::Threads ${CMAKE_DL_LIBS})
if(OSMESA_FOUND)
  target_include_directories(tpps_core PRIVATE ${OSMESA_INCLUDE_DIRS})
  target_compile_definitions(tpps_core PRIVATE TPPS_HAVE_OSMESA_HEADER=1)
endif()
file(GLOB TPPS_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
tpps_embed_files(tpps_core shaders FILES ${TPPS_SHADERS})
add_subdirectory(oracle)
target_link_libraries(tpps_core PUBLIC tpps_oracle)
add_subdirectory(peer)
