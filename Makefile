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

.PHONY: all deps configure build build-cli demo test package bench format clean fuzz fuzz-build sanitize sanitize-io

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

# One OpenBLAS and one OpenMP thread: with more, Ipopt's linear solver and CHOLMOD sum in thread
# order and the plan is not the same from run to run (README, "Deterministic output").
# Exit 1 of `skinbot run` is an answer, not a failure: the plan was made, checked and reported,
# and the full simulation did not confirm it (the binding constraints are in the summary and
# report). Only exit 2 (bad input, a stage that failed) fails `make demo`.
demo: build-cli
	@OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(BUILD_DIR)/src/skinbot run examples/beetle_walk.toml --out $(DEMO_OUT); \
	  rc=$$?; echo "run directory: $(abspath $(DEMO_OUT))"; \
	  if [ $$rc -eq 1 ]; then echo "no feasible plan: the binding constraints are in $(abspath $(DEMO_OUT))/summary.json (motion.binding_constraints) and report.pdf"; fi; \
	  [ $$rc -le 1 ]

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

# AddressSanitizer + UndefinedBehaviorSanitizer (gcc) in $(SANITIZE_DIR), then the default test
# suite there. SANITIZE_TARGETS limits the build (e.g. "test_io test_core test_mesh") and
# SANITIZE_CTEST_ARGS the tests (e.g. "-L 'io|core|mesh'"). Leak checking is off: OSMesa,
# fontconfig and OpenBLAS keep allocations until exit.
SANITIZE_TARGETS ?=
SANITIZE_CTEST_ARGS ?=
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_SHARED_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache) > /dev/null
	@cmake --build $(SANITIZE_DIR) -j $(JOBS) $(if $(SANITIZE_TARGETS),--target skinbot $(SANITIZE_TARGETS))
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
	  ctest --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

# The io tests alone under ASan + UBSan (scripts/sanitize_io.sh): minutes instead of hours.
sanitize-io: deps
	@bash scripts/sanitize_io.sh $(abspath build-sanitize-io)

format:
	@find src tests -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)
