# bccvol — the README's two commands are `make demo` and `make test`; both install the
# Debian packages first when any is missing.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# Every Debian 12 package the project needs (build, tests, scripts, GL, charts). The tests
# run the tools users read bccvol's files with: vdb_print (libopenvdb-tools), teem-unu
# (teem-apps), exrheader (openexr).
# python3-imath: Debian's libimath-dev exports the PyImath target, whose library lives in
# python3-imath; without it every configure prints a missing-file error for it.
PACKAGES := build-essential cmake pkg-config python3-imath \
  libopenvdb-dev libopenvdb-tools libboost-iostreams-dev libtbb-dev zlib1g-dev \
  libopenexr-dev libfftw3-dev libcli11-dev catch2 libpng-dev libnifti2-dev \
  libegl-dev libgl-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri python3-glad \
  python3 python3-matplotlib teem-apps openexr clang libfuzzer-14-dev libclang-rt-14-dev \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-nibabel

# pybind11-dev, python3-numpy and python3-pytest build and test the Python module (python/);
# python3-nibabel runs its README example and the world-frame round trips (tests/test_world_frame.py).
# clang, libfuzzer-14-dev and libclang-rt-14-dev (the sanitizer runtimes) build the libFuzzer
# targets of `make fuzz` (build-fuzz/ only).
.PHONY: all deps build test sanitize fuzz demo bench tables clean

all: build

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing $$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all $(words $(PACKAGES)) packages present"; fi

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The test suite under ASan+UBSan, leak detection on (docs/DESIGN.md §tests-and-setup): gcc, build-asan/,
# a failed test run once more (LeakSanitizer's exit-time tracer itself crashes now and then),
# only what the tests run. Any report fails the test that caused it.
SANITIZE_BUILD ?= build-asan
# Excluded, with the reasons in docs/testing.md ("Sanitizers"): the paper scripts end to end, the interop
# tools, the Python module, a configure, the one test that needs operator new to throw (ASan's never does)
# and the one that starts bccvol under a 100 MB address-space limit (ASan's shadow memory needs terabytes).
SANITIZE_EXCLUDE ?= ^(scripts\.|interop\.|python\.|build\.configure_clean|vdb: a damaged length field|hostile environment: an address-space limit)
# Run with ASan and UBSan but without leak detection (docs/DESIGN.md §tests-and-setup): Mesa made to fail
# leaks in a driver it has already dlclose()d by exit, so no suppression can name it.
SANITIZE_NO_LEAKS ?= ^(cli options: a Mesa that crashes|plan times a rendered frame)
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBCCVOL_SANITIZE=ON \
	  $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target bccvol-tests
	cd $(SANITIZE_BUILD) && \
	  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure -j $(JOBS) --repeat until-pass:2 -E '$(SANITIZE_EXCLUDE)|$(SANITIZE_NO_LEAKS)'
	cd $(SANITIZE_BUILD) && \
	  ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:abort_on_error=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -R '$(SANITIZE_NO_LEAKS)'

# libFuzzer targets (tests/fuzz/), clang into build-fuzz/; each runs FUZZ_SECONDS on its seed
# corpus and fails on a crash, a leak, a timeout or an oversized allocation; the vdb target's
# crashes inside OpenVDB itself count when the guarded reader (build/bccvol) contains them.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= nrrd raw nifti vdb tf options wisdom
fuzz: build
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBCCVOL_FUZZ=ON \
	  $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix bccvol-fuzz-,$(FUZZ_TARGETS))
	tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(BUILD)/bccvol $(FUZZ_TARGETS)

demo: build
	scripts/table4.sh --build $(BUILD)

bench: build
	scripts/bench.sh --build $(BUILD)

# Every table and figure of the paper, the stability study and the charts, then
# results/REPORT.md; QUICK=1 for the few-minute version.
tables: build
	scripts/reproduce.sh --build $(BUILD) $(if $(QUICK),--quick)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
