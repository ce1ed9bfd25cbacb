#!/bin/sh
# Prints the Debian packages the runtime image needs for BINARY (default build/tpps), one per
# line: the packages owning every shared library ldd resolves, plus the GL pieces that are
# loaded at run time and so never appear in ldd (GLVND vendor libraries, Mesa's EGL and the
# llvmpipe DRI driver, OSMesa for the fallback backend). Run in the Dockerfile's build stage,
# so the list always matches what was built from scripts/packages.txt.
set -eu
bin=${1:-build/tpps}
{
  ldd "$bin" | awk '/=> \// {print $3}' | while read -r lib; do
    real=$(readlink -f "$lib")
    for candidate in "$real" "${real#/usr}" "$lib" "/usr$lib"; do
      if owner=$(dpkg -S "$candidate" 2>/dev/null); then
        echo "$owner" | head -n 1 | cut -d: -f1
        break
      fi
    done
  done
  # dlopen()ed at run time: libglvnd dispatch + Mesa's EGL vendor, llvmpipe, OSMesa.
  printf '%s\n' libegl1 libopengl0 libglvnd0 libegl-mesa0 libgl1-mesa-dri libosmesa6
} | sort -u
