# rodbead top-level Makefile.  `make figures` and `make test` work on a fresh Debian 12 machine
# as root: they install only the Debian packages that are missing, configure, build and run.
SHELL := /bin/bash
BUILD ?= build
JOBS  ?= $(shell nproc)
PRESET ?= smoke

# Every Debian package the build, the tests and the figures need.
PACKAGES := cmake make g++ pkg-config git \
  libeigen3-dev libhdf5-dev hdf5-tools libsqlite3-dev sqlite3 libfftw3-dev nlohmann-json3-dev \
  libgtest-dev libopenmpi-dev openmpi-bin librandom123-dev libssl-dev libcairo2-dev gnuplot-nox

.PHONY: deps configure build test test-long figures bench format clean

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing missing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The default suite (every test not labelled `long`); must stay well under ten minutes on 2 cores.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE long

# Long physics validations (single-rod propulsion statistics, convergence studies).
test-long: build
	cd $(BUILD) && ctest --output-on-failure -L long

figures: build
	@bash paper/make_figures.sh $(BUILD) $(PRESET)

bench: build
	$(BUILD)/bin/rodbead bench

format:
	find core pipeline analyses tests -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
