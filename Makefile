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
