# bccvol — the README's two commands are `make demo` and `make test`; both install the
# Debian packages first when any is missing.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Every Debian 12 package the project needs (build, tests, scripts, GL, charts). The tests
# run the tools users read bccvol's files with: vdb_print (libopenvdb-tools), teem-unu
# (teem-apps), exrheader (openexr).
# python3-imath: Debian's libimath-dev exports the PyImath target, whose library lives in
# python3-imath; without it every configure prints a missing-file error for it.
PACKAGES := build-essential cmake pkg-config python3-imath \
  libopenvdb-dev libopenvdb-tools libboost-iostreams-dev libtbb-dev zlib1g-dev \
  libopenexr-dev libfftw3-dev libcli11-dev catch2 libpng-dev libnifti2-dev \
  libegl-dev libgl-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri python3-glad \
  python3 python3-matplotlib teem-apps openexr

.PHONY: all deps build test demo bench tables clean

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

demo: build
	scripts/table4.sh --build $(BUILD)

bench: build
	scripts/bench.sh --build $(BUILD)

# Every table and figure of the paper, the stability study and the charts, then
# results/REPORT.md; QUICK=1 for the few-minute version.
tables: build
	scripts/reproduce.sh --build $(BUILD) $(if $(QUICK),--quick)

clean:
	rm -rf $(BUILD)
