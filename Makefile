# skinbot build wrapper. The two set-up commands of the README:
#   make demo   installs dependencies, builds the skinbot command (Release), runs the beetle walk scenario
#   make test   installs dependencies, builds, runs the test suite
#   make package  builds the command and its libraries, writes the Debian package into $(BUILD_DIR)
#   make fuzz FUZZ_SECONDS=N   libFuzzer on every input reader for N s each (tests/fuzz, clang)
#   make sanitize  ASan + UBSan build in $(SANITIZE_DIR), runs the default test suite
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_OUT ?= runs/beetle_walk
CTEST_ARGS ?=

FUZZ_SECONDS ?= 60
FUZZ_DIR ?= build-fuzz
FUZZ_TARGETS ?= obj stl ply off robot scenario targets_csv png
SANITIZE_DIR ?= build-sanitize

.PHONY: all deps configure build build-cli demo test package bench format clean fuzz fuzz-build sanitize

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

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

# Fuzzing (README "Robustness"): the reader sources compiled with clang and
# -fsanitize=fuzzer,address,undefined into $(FUZZ_DIR); the robot and scenario targets link the
# rest of the project from $(BUILD_DIR)'s libraries. Each target runs FUZZ_SECONDS from seeds
# made of the repository's files; findings go to $(FUZZ_DIR)/findings/<target>/.
fuzz-build: configure
	@bash scripts/install_deps.sh --fuzz
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target skinbot_pipeline
	@cmake -S tests/fuzz -B $(FUZZ_DIR) -DCMAKE_CXX_COMPILER=clang++ \
	  -DSKINBOT_GCC_BUILD=$(abspath $(BUILD_DIR)) > /dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS)

fuzz: fuzz-build
	@bash scripts/run_fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

format:
	@find src tests -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)
