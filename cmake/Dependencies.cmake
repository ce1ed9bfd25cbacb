# Every third-party library tpps uses, found once (known pitfalls of each: docs/toolchain.md).
find_package(Threads REQUIRED)            # before glslang: its config forgets it
find_package(PkgConfig REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)     # EXR writer, straight from the frame (image_encode.cpp)
find_package(PNG REQUIRED)                # PNG container (image_encode.cpp)
find_package(ZLIB REQUIRED)               # PNG deflate in parallel bands, RLE strategy (png_bands.cpp)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # its Adler-32 (~10x zlib's)
# Debian's OpenImageIO config lists a non-existent opencv4 include directory.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
# OSMesa is loaded at run time with dlopen; only its header is needed at build time.
pkg_check_modules(OSMESA osmesa)
