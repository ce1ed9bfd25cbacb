# Included by `make test-sanitize` (CMAKE_PROJECT_INCLUDE, right after project()).
# Debian's glslang is built without RTTI, so UBSan's vptr check leaves undefined references to
# `typeinfo for glslang::TShader` in renderer/gl/glsl_validate.cpp and the sanitized build
# does not link. -fno-sanitize=vptr must come after -fsanitize=undefined on the command line,
# which add_compile_options in the top-level CMakeLists.txt puts last, so append it to the
# compile rule. Remove this file once TPPS_SANITIZE itself adds -fno-sanitize=vptr.
string(REPLACE "<FLAGS>" "<FLAGS> -fno-sanitize=vptr" CMAKE_CXX_COMPILE_OBJECT "${CMAKE_CXX_COMPILE_OBJECT}")
