# Standalone libFuzzer build (clang only; not part of the main build):
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# or simply `make fuzz` at the repository root. Compiles only the CPU-side parsing core
# (no GL, no OpenImageIO, no CGAL) with ASan + UBSan, every UB report fatal.
cmake_minimum_required(VERSION 3.25)
project(tpps_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)

set(TPPS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The parsing core: what parse_scene / parse_intersect_request / expr::parse need to link.
file(GLOB TPPS_EXPR_SOURCES CONFIGURE_DEPENDS ${TPPS_ROOT}/renderer/expr/*.cpp)
add_library(tpps_parse_core STATIC
  ${TPPS_ROOT}/renderer/scene/scene_json.cpp
  ${TPPS_ROOT}/renderer/scene/json_text.cpp
  ${TPPS_ROOT}/renderer/scene/json_fields.cpp
  ${TPPS_ROOT}/renderer/scene/presets.cpp
  ${TPPS_ROOT}/renderer/geometry/solid_checks.cpp
  ${TPPS_ROOT}/renderer/scene/methods.cpp
  ${TPPS_ROOT}/renderer/geometry/face_planes.cpp
  ${TPPS_ROOT}/renderer/geometry/solid_facts.cpp
  ${TPPS_EXPR_SOURCES})
target_include_directories(tpps_parse_core PUBLIC ${TPPS_ROOT})
target_link_libraries(tpps_parse_core PUBLIC nlohmann_json::nlohmann_json glm::glm)
target_compile_options(tpps_parse_core PUBLIC ${SAN} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(tpps_parse_core PUBLIC ${SAN})

foreach(target scene_fuzzer expr_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE tpps_parse_core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
