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

run: build
	@mkdir -p out
	@$(BUILD)/tpps render examples/tetrahedron.json -o out/tetrahedron.png --stats

test: build
	@cd $(BUILD) && ctest --output-on-failure -j 1

# Re-render every golden scene and overwrite its reference image.
bless: build
	@$(BUILD)/tpps golden tests/golden --update

clean:
	rm -rf $(BUILD) out
