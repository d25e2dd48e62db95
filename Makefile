# skinbot build wrapper. The two set-up commands of the README:
#   make demo   installs dependencies, builds the skinbot command (Release), runs the beetle walk scenario
#   make test   installs dependencies, builds, runs the test suite
#   make package  builds the command and its libraries, writes the Debian package into $(BUILD_DIR)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_OUT ?= runs/beetle_walk
CTEST_ARGS ?=

.PHONY: all deps configure build build-cli demo test package bench format clean

all: build

deps:
	@bash scripts/install_deps.sh

# A new build directory uses Ninja (it schedules the whole build graph at once: a library's
# sources compile while the layers below it still link, where make waits target by target);
# an existing one keeps the generator it was made with.
configure: deps
	@cmake -S . -B $(BUILD_DIR) $(if $(wildcard $(BUILD_DIR)/CMakeCache.txt),,-G Ninja) -DCMAKE_BUILD_TYPE=Release

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

build-cli: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target skinbot

demo: build-cli
	@OPENBLAS_NUM_THREADS=$(JOBS) $(BUILD_DIR)/src/skinbot run examples/beetle_walk.toml --out $(DEMO_OUT)
	@echo "run directory: $(abspath $(DEMO_OUT))"

# ctest runs $(JOBS) tests at once, each with one OpenBLAS and one OpenMP thread: $(JOBS)
# threads per test put $(JOBS) x $(JOBS) busy threads on $(JOBS) cores, spinning in the kernel
# (measured on `skinbot plan` of a 31-frame trot under ctest-like load: 13% less CPU time with
# one OpenMP thread).
test: build
	@cd $(BUILD_DIR) && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# CPack (cmake/SkinbotInstall.cmake): only what the package holds is built, not the tests.
package: build-cli
	@cd $(BUILD_DIR) && cpack -G DEB

bench: build
	@for b in $(BUILD_DIR)/tests/bench/bench_*; do [ -x "$$b" ] && OPENBLAS_NUM_THREADS=$(JOBS) $$b; done

format:
	@find src tests -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)
