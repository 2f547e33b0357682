# RCC — the two commands:
#   make run    set up everything (Debian packages, .venv, build) and run the main job
#   make test   set up everything and run ctest and pytest; non-zero exit on any failure
# Both are idempotent; a second run on a built tree only rebuilds what changed.

SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -eu -o pipefail -c

VENV       := .venv
PY         := $(VENV)/bin/python
BUILD_DIR  := build/skbuild
STAMPS     := build/stamps
LCM_URL    ?= udpm://239.255.76.67:7667?ttl=0
# Tests use their own port so that parallel runs and a live `make run` never cross-talk.
TEST_LCM_URL ?= udpm://239.255.76.67:7669?ttl=0
CTEST_ARGS ?=
PYTEST_ARGS ?=

SOURCES := $(shell git ls-files CMakeLists.txt pyproject.toml cmake cpp lcm_types python config tests/cpp 2>/dev/null; \
                   git ls-files --others --exclude-standard cmake cpp lcm_types python config tests/cpp 2>/dev/null)

.PHONY: run test setup build debian venv lcm-route install-check clean help

help:
	@echo "make run   - set up, build and run the main job"
	@echo "make test  - set up, build, run ctest and pytest"
	@echo "make install-check - pip install a clean clone into a fresh venv, check rcc and rcc-executive"

run: build lcm-route
	$(VENV)/bin/rcc run --lcm-url '$(LCM_URL)'

test: build lcm-route
	status=0
	echo "=== ctest ==="
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j2 $(CTEST_ARGS) || status=1
	echo "=== pytest ==="
	RCC_TEST_LCM_URL='$(TEST_LCM_URL)' $(VENV)/bin/python -m pytest $(PYTEST_ARGS) || status=1
	exit $$status

setup: debian venv

debian: $(STAMPS)/debian
$(STAMPS)/debian: tools/debian-packages.txt tools/install-debian-packages.sh
	bash tools/install-debian-packages.sh tools/debian-packages.txt
	mkdir -p $(STAMPS) && touch $@

venv: $(STAMPS)/venv
$(STAMPS)/venv: pyproject.toml tools/requirements-build.txt $(STAMPS)/debian
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r tools/requirements-build.txt
	mkdir -p $(STAMPS) && touch $@

build: $(STAMPS)/build
# No build isolation: the build tree in build/skbuild stays valid between runs (same compiler,
# same pybind11 and lcm paths), so a rebuild is incremental. The dev build keeps its build dir
# and builds the GoogleTest suites; a plain `pip install .` does neither (pyproject.toml).
$(STAMPS)/build: $(STAMPS)/venv $(SOURCES)
	$(PY) -m pip install --quiet --no-build-isolation -C build-dir=$(BUILD_DIR) \
	    -C cmake.define.RCC_BUILD_TESTS=ON '.[test]'
	$(VENV)/bin/rcc keygen  # the shared HMAC key at the default path (kept if it exists)
	mkdir -p $(STAMPS) && touch $@

# What a user gets from `pip install <clone>` (rebuilds the C++ in a temporary dir, minutes).
# pytest runs the same script when CI=true (tests/python/test_install.py); developers skip it.
install-check: setup lcm-route
	bash tools/check-install.sh 'udpm://239.255.76.67:8697?ttl=0'

lcm-route:
	bash tools/lcm-multicast-route.sh

clean:
	rm -rf build
