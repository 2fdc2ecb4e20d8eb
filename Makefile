# moldfill — the two set-up commands are `make run` and `make test` (see README.md).
DEB_PACKAGES := cmake ninja-build g++ pkg-config git libmumps-seq-dev libopenblas-dev libeigen3-dev \
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libcairo2-dev libhdf5-dev zlib1g-dev \
  libsuitesparse-dev libgtest-dev libbenchmark-dev clang libclang-rt-14-dev clang-format libboost-math-dev
# Installed without their recommended packages: snakemake recommends cloud storage clients,
# cwltool, imagemagick and more (~1 450 packages in all against ~210 without; with them the
# install took 15 minutes here). The workflow needs none of them.
DEB_PACKAGES_BARE := snakemake
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= 2
CASE ?=
# ccache, when installed, speeds up rebuilds in several checkouts (not needed otherwise)
LAUNCHER := $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: deps build run test check-standalone test-asan bench fuzz format format-check clean

deps:
	@missing() { for p in "$$@"; do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done; }; \
	full=$$(missing $(DEB_PACKAGES)); bare=$$(missing $(DEB_PACKAGES_BARE)); \
	if [ -n "$$full$$bare" ]; then \
	  echo "installing Debian packages:" $$full $$bare; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -q || exit 1; \
	  if [ -n "$$full" ]; then DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q $$full || exit 1; fi; \
	  if [ -n "$$bare" ]; then DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $$bare || exit 1; fi; \
	fi

$(BUILD)/build.ninja: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(LAUNCHER)

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/moldfill run $(CASE) --overwrite

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Every test file compiles on its own, not only inside its unity batch (CMakeLists.txt); CI runs it.
check-standalone: build
	cmake --build $(BUILD) -j $(JOBS) --target moldfill_tests_standalone
	@echo "every test file compiles on its own"

# clang, so that the same tree also builds the fuzzer (make fuzz): CI compiles the sanitized
# library once, not twice. -gline-tables-only: the sanitizers' reports keep file and line, and the
# compile takes ~20 % less than with full debug information.
$(ASAN_BUILD)/build.ninja: | deps
	CC=clang CXX=clang++ cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
	  -DMOLDFILL_SANITIZE=ON -DMOLDFILL_FUZZ=ON $(LAUNCHER)

# Under the sanitizers every test runs except the accuracy studies named here: each repeats, over a
# refinement, position or step-size series, operators that cheaper tests of the same pass already
# run under the sanitizers (docs/decisions.md "CI under 30 minutes"). They all run in `make test`;
# `make test-asan ASAN_SKIP=` runs them under the sanitizers too.
ASAN_SKIP ?= ^NearWall\.|^RingRadius\.(TorqueOfATurnedDisk|DragOfATowedDisk)|^ConcentrationConvergence\.(LimitedSpatial|GradedRows)|^Concentration\.CflFactorIsBelow|^ConcentrationGraded\.StepBoundsUseTheRowHeights$$|^ThermalIdentity\.CapacityChangeTermConverges

test-asan: deps $(ASAN_BUILD)/build.ninja
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) $(if $(ASAN_SKIP),-E '$(ASAN_SKIP)')

FUZZ_BUILD := $(ASAN_BUILD)
FUZZ_SECONDS ?= 60

# libFuzzer on the case parser for FUZZ_SECONDS, seeded with the built-in cases; crashes land in
# $(FUZZ_BUILD)/crashes/ and fail the target.
fuzz: deps $(ASAN_BUILD)/build.ninja
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target case_fuzzer
	mkdir -p $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/crashes
	cp cases/*.yaml $(FUZZ_BUILD)/corpus/
	$(FUZZ_BUILD)/case_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
	  -artifact_prefix=$(FUZZ_BUILD)/crashes/ $(FUZZ_BUILD)/corpus > $(FUZZ_BUILD)/fuzz.log 2>&1; \
	  status=$$?; tail -n 3 $(FUZZ_BUILD)/fuzz.log; exit $$status

# The tree stays clang-format clean (.clang-format); CI runs format-check.
FORMAT_FILES = $(shell git ls-files '*.cpp' '*.h')
format:
	clang-format -i $(FORMAT_FILES)
format-check: deps
	@clang-format --dry-run --Werror $(FORMAT_FILES) && echo "clang-format: $(words $(FORMAT_FILES)) files clean"

bench: build
	cmake --build $(BUILD) -j $(JOBS) --target bench_programs
	bash bench/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
