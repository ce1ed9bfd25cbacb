#!/bin/sh
# Builds the libFuzzer targets (fuzz/CMakeLists.txt, clang) and runs each for a bounded time.
#   fuzz/run.sh [TARGET...]      targets: scene expr http (default: all three)
#   FUZZ_SECONDS=60              seconds per target (make fuzz passes it)
#   BUILD_FUZZ=build-fuzz        build and work directory
# The seed corpus in fuzz/corpus/<target>/ is read only; new inputs go to
# $BUILD_FUZZ/corpus/<target>/, crashes to $BUILD_FUZZ/artifacts/<target>/, the log to
# $BUILD_FUZZ/<target>.log. Exit 1 when any target found something.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${BUILD_FUZZ:-$root/build-fuzz}
secs=${FUZZ_SECONDS:-60}
targets=${*:-scene expr http}
cd "$root"
# scene and expr: the parsing core alone (fuzz/CMakeLists.txt). http: the whole server from
# the main tree with ASan + UBSan (clang; tests/sanitizer/sanitize.cmake as in test-sanitize).
build_parsers() {
  if [ ! -f "$out/build.ninja" ]; then
    cmake -S fuzz -B "$out" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  cmake --build "$out" >/dev/null
}
build_http() {
  if [ ! -f "$out/http/build.ninja" ]; then
    cmake -S . -B "$out/http" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DTPPS_SANITIZE=ON -DTPPS_FUZZ_HTTP=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
      -DCMAKE_PROJECT_INCLUDE="$root/tests/sanitizer/sanitize.cmake" >/dev/null
  fi
  cmake --build "$out/http" --target http_fuzzer >/dev/null
  ln -sf http/http_fuzzer "$out/http_fuzzer"
}
status=0
for t in $targets; do
  case $t in
    scene) max_len=8192; build_parsers ;;
    expr) max_len=5000; build_parsers ;;
    http) max_len=65536; build_http ;;
    *) echo "fuzz/run.sh: unknown target '$t' (scene, expr, http)" >&2; exit 2 ;;
  esac
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t"
  echo "fuzz: ${t}_fuzzer for ${secs}s (log: $out/$t.log)"
  # One process (no -jobs/-fork): the machines are small and shared.
  if "$out/${t}_fuzzer" "$out/corpus/$t" "fuzz/corpus/$t" -dict="fuzz/$t.dict" \
      -max_total_time="$secs" -max_len="$max_len" -timeout=30 -rss_limit_mb=2048 \
      -artifact_prefix="$out/artifacts/$t/" -print_final_stats=1 >"$out/$t.log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|new_units_added|peak_rss_mb)' "$out/$t.log" | sed 's/^/  /'
  else
    status=1
    echo "fuzz: ${t}_fuzzer FOUND A CRASH: see $out/$t.log and $out/artifacts/$t/" >&2
    grep -E 'ERROR|SUMMARY|what\(\)|Test unit written' "$out/$t.log" | head -10 >&2
  fi
done
exit $status
