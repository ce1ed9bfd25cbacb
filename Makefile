# tpps: the two commands of the README's quick start, and a few helpers.
#   make run   — install missing Debian packages, build, run the main job
#   make test  — install missing Debian packages, build, run every test (ctest)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo

.PHONY: run test deps build bless clean

deps:
	@./scripts/install-deps.sh

$(BUILD)/build.ninja: CMakeLists.txt | deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > /dev/null

build: deps $(BUILD)/build.ninja
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: the HTTP render service (viewer page at /, API in api.md). Ctrl-C stops it.
HOST ?= 127.0.0.1
PORT ?= 8080
run: build
	@echo "tpps: serving on http://$(HOST):$(PORT)/  (open it for the viewer; Ctrl-C stops)"
	@echo "  try: curl -s --json @examples/tetrahedron.json http://$(HOST):$(PORT)/v1/render -o tetrahedron.png"
	@exec $(BUILD)/tpps serve --host $(HOST) --port $(PORT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j 1

# Re-render every golden scene and overwrite its reference image.
bless: build
	@$(BUILD)/tpps golden tests/golden --update

clean:
	rm -rf $(BUILD) out

# libFuzzer (clang) on the scene JSON, the expression parsers and raw HTTP connections
# (the whole server under ASan + UBSan), FUZZ_SECONDS each, in
# build-fuzz/ (fuzz/run.sh; seed corpus fuzz/corpus/, findings in fuzz/RESULTS.md).
FUZZ_SECONDS ?= 60
.PHONY: fuzz
fuzz: deps
	@FUZZ_SECONDS=$(FUZZ_SECONDS) BUILD_FUZZ=$(CURDIR)/build-fuzz ./fuzz/run.sh

# ASan + UBSan build in build-sanitize/ running every test there; any report fails the test.
# LeakSanitizer ignores leaks inside Mesa/LLVM/GLVND only (tests/sanitizer/lsan.supp).
# CTEST_ARGS narrows the run, e.g. make test-sanitize CTEST_ARGS='-R Expr'.
SANITIZE_BUILD ?= build-sanitize
CTEST_ARGS ?=
.PHONY: test-sanitize
test-sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTPPS_SANITIZE=ON \
	  -DCMAKE_PROJECT_INCLUDE=$(CURDIR)/tests/sanitizer/sanitize.cmake > /dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && \
	  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizer/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure -j 1 $(CTEST_ARGS)
