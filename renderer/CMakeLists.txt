# tpps_core: the renderer library (no I/O beyond GL and in-memory encoding, no argv, no HTTP).
# One folder per stage (README "Architecture"): scene/ (schema, parsing), geometry/ (facts about
# solids, camera, footprint), plan/ (program text and uniforms), gl/ (context, driver, device),
# image/ (frames and encoders), mesh/, reference/ (CPU curvilinear reference), resolve/ (a
# request turned once into facts, method and camera), api/ (the frame producer and what the
# CLI and the server call). The oracle, the accuracy tools and the peer are libraries above it.
file(GLOB TPPS_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/expr/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/resolve/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/api/*.cpp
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
          OpenImageIO::OpenImageIO OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB PkgConfig::LIBDEFLATE Threads::Threads ${CMAKE_DL_LIBS})
if(OSMESA_FOUND)
  target_include_directories(tpps_core PRIVATE ${OSMESA_INCLUDE_DIRS})
  target_compile_definitions(tpps_core PRIVATE TPPS_HAVE_OSMESA_HEADER=1)
endif()
file(GLOB TPPS_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
tpps_embed_files(tpps_core shaders FILES ${TPPS_SHADERS})
add_subdirectory(oracle)  # tpps_oracle, and tpps_oracle_methods: the oracle linked whole

# tpps_accuracy: accuracy reports, stability families and the strict yardstick (they judge the
# methods against the oracle and the CPU reference).
file(GLOB TPPS_ACCURACY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/accuracy/*.cpp)
add_library(tpps_accuracy STATIC ${TPPS_ACCURACY_SOURCES})
target_link_libraries(tpps_accuracy PUBLIC tpps_core tpps_oracle_methods)

# tpps_renderer: what programs link — the core with every method registered, and the
# accuracy tools.
add_library(tpps_renderer INTERFACE)
target_link_libraries(tpps_renderer INTERFACE tpps_core tpps_oracle_methods tpps_accuracy)
add_subdirectory(peer)
