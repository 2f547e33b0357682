# RCC — the two commands:
#   make run    set up everything (Debian packages, .venv, build) and run the main job
#   make test   set up everything and run the whole suite (ctest, pytest with the slow tier and
#               the install check, the fuzz smoke); non-zero exit on any failure
# and the inner loop:
#   make check  the same build, then ctest and pytest without the slow tier (a few minutes)
# All are idempotent; a second run on a built tree only rebuilds what changed.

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
# pytest runs one worker more than the cores (pytest-xdist; each worker on its own LCM ports):
# an integration test waits on LCM, its executive and its logger part of the time (on 2 idle
# cores the parallel part took 7 min 25 s with 3 workers, 9 min 0 s with 2). Then the `serial`
# tests, which compare wall-clock behaviour, alone.
PYTEST_WORKERS ?= $(shell echo $$(( $$(nproc) + 1 )))
PYTEST = RCC_TEST_LCM_URL='$(TEST_LCM_URL)' RCC_INSTALL_CHECK='$(RCC_INSTALL_CHECK)' $(VENV)/bin/python -m pytest
# The suite installs this build's wheel into a fresh venv (tests/python/test_install.py);
# `make test RCC_INSTALL_CHECK=0` skips it.
RCC_INSTALL_CHECK ?= 1

SOURCES := $(shell git ls-files CMakeLists.txt pyproject.toml cmake cpp lcm_types python config tests/cpp 2>/dev/null; \
                   git ls-files --others --exclude-standard cmake cpp lcm_types python config tests/cpp 2>/dev/null)

.PHONY: run test check browser-check suite setup build debian debian-test venv lcm-route install-check clean help fuzz fuzz-smoke fuzz-build fuzz-atheris fuzz-supervisor test-sanitize

help:
	@echo "make run   - set up, build and run the main job"
	@echo "make test  - set up, build, run the whole suite (ctest, pytest, install check, fuzz smoke)"
	@echo "make check - set up, build, run ctest and pytest without the slow tier"
	@echo "make install-check - pip install a clean clone into a fresh venv, check rcc and rcc-executive"
	@echo "make fuzz FUZZ_TIME=S - run each libFuzzer target for S seconds (default 60)"
	@echo "make fuzz-supervisor FUZZ_RUNS=N - the supervisor's atheris harness for N inputs (default 10^6)"
	@echo "make browser-check - the headless-chromium checks of the viewers alone (make test runs them too)"
	@echo "make test-sanitize - build the C++ tests with ASan+UBSan (build/sanitize) and run them"

run: build lcm-route
	$(VENV)/bin/rcc build --lcm-url '$(LCM_URL)'

test: build lcm-route debian-test
	$(MAKE) --no-print-directory suite SUITE_BESIDE_PARALLEL='fuzz-build fuzz-atheris' SUITE_BESIDE_SERIAL=fuzz-smoke

check: build lcm-route
	$(MAKE) --no-print-directory suite SUITE_MARKS="not slow and not install and not browser"

# The browser checks (pytest marker `browser`, also in test): Debian's chromium, headless, against
# the viewers (software WebGL: about 100 s on 2 cores, the mission it opens included).
browser-check: build lcm-route debian-test
	$(PYTEST) -m browser $(PYTEST_ARGS)

# ctest, then pytest on every core, then the serial tests alone; SUITE_MARKS (a pytest marker
# expression) narrows both pytest parts. Called by test and check, after the build.
# SUITE_BESIDE_PARALLEL and SUITE_BESIDE_SERIAL name make targets run at nice 19 from the start of
# ctest until the serial tests begin, and while the serial tests run (those keep about one core
# busy): a nice-19 process takes the cycles the tests leave and yields at once when they wake.
# Their output follows the tests', and a failure fails the suite.
SUITE_MARKS ?=
SUITE_BESIDE_PARALLEL ?=
SUITE_BESIDE_SERIAL ?=
marks = $(if $(SUITE_MARKS),($(SUITE_MARKS)) and $(1),$(1))
suite:
	status=0
	$(if $(SUITE_BESIDE_PARALLEL),nice -n 19 $(MAKE) --no-print-directory $(SUITE_BESIDE_PARALLEL) > build/beside-parallel.log 2>&1 & early=$$!)
	echo "=== ctest ==="
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j2 $(CTEST_ARGS) || status=1
	echo "=== pytest (parallel)$(if $(SUITE_BESIDE_PARALLEL), and $(SUITE_BESIDE_PARALLEL) beside it at nice 19) ==="
	$(PYTEST) -n $(PYTEST_WORKERS) --dist worksteal --durations=15 -m "$(call marks,not serial)" $(PYTEST_ARGS) || status=1
	$(if $(SUITE_BESIDE_PARALLEL),echo "=== $(SUITE_BESIDE_PARALLEL) ==="; wait $$early || status=1; cat build/beside-parallel.log)
	echo "=== pytest (serial)$(if $(SUITE_BESIDE_SERIAL), and $(SUITE_BESIDE_SERIAL) beside it at nice 19) ==="
	$(if $(SUITE_BESIDE_SERIAL),nice -n 19 $(MAKE) --no-print-directory $(SUITE_BESIDE_SERIAL) > build/beside-serial.log 2>&1 & beside=$$!)
	$(PYTEST) -m "$(call marks,serial)" $(PYTEST_ARGS) || status=1
	$(if $(SUITE_BESIDE_SERIAL),echo "=== $(SUITE_BESIDE_SERIAL) ==="; wait $$beside || status=1; cat build/beside-serial.log)
	exit $$status

# libFuzzer targets (tests/fuzz): their own clang build over the main build's generated headers.
FUZZ_DIR     := build/fuzz
FUZZ_TIME    ?= 60
FUZZ_TARGETS := fuzz_command_admission fuzz_toml_config fuzz_fault_command
FUZZ_CORPUS_fuzz_command_admission := tests/fuzz/corpus/command_admission
FUZZ_CORPUS_fuzz_toml_config       := tests/fuzz/corpus/toml_config
FUZZ_CORPUS_fuzz_fault_command     := tests/fuzz/corpus/fault_command

fuzz-build: $(STAMPS)/build
	lcm_include=$$($(PY) -c "import lcm, os; print(os.path.dirname(os.path.dirname(os.path.abspath(lcm.__file__))) + '/include')")
	test -f $(FUZZ_DIR)/build.ninja || cmake -S tests/fuzz -B $(FUZZ_DIR) -G Ninja \
	    -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja \
	    -DCMAKE_CXX_COMPILER=clang++-14 -DRCC_LCMGEN_DIR=$(abspath $(BUILD_DIR))/lcmgen \
	    -DRCC_LCM_INCLUDE=$$lcm_include >/dev/null
	cmake --build $(FUZZ_DIR) -j2 >/dev/null

# Each target for FUZZ_TIME seconds from the seed corpus (a working copy in build/fuzz/corpus-*);
# prints the executions; any crash, leak, hang (> 10 s per input) or sanitizer report fails.
fuzz: fuzz-build
	for target in $(FUZZ_TARGETS); do
	  case $$target in fuzz_command_admission) seeds=$(FUZZ_CORPUS_fuzz_command_admission);; \
	                   fuzz_fault_command) seeds=$(FUZZ_CORPUS_fuzz_fault_command);; \
	                   *) seeds=$(FUZZ_CORPUS_fuzz_toml_config);; esac
	  work=$(FUZZ_DIR)/corpus-$$target; mkdir -p $$work $(FUZZ_DIR)/artifacts
	  $(FUZZ_DIR)/$$target -max_total_time=$(FUZZ_TIME) -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
	      -artifact_prefix=$(FUZZ_DIR)/artifacts/$$target- $$work $$seeds > $(FUZZ_DIR)/$$target.log 2>&1 \
	      || { tail -40 $(FUZZ_DIR)/$$target.log; echo "$$target: FAILED (see $(FUZZ_DIR)/$$target.log)"; exit 1; }
	  echo "$$target: $$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' $(FUZZ_DIR)/$$target.log | grep -o '[0-9]*$$') executions in $(FUZZ_TIME) s, no crash"
	done

# The CI smoke: every libFuzzer target, 5 s each (15 s in all), then the supervisor's atheris
# harness for FUZZ_SMOKE_RUNS inputs.
FUZZ_SMOKE_RUNS ?= 20000
fuzz-smoke:
	$(MAKE) --no-print-directory fuzz FUZZ_TIME=5
	$(MAKE) --no-print-directory fuzz-supervisor FUZZ_RUNS=$(FUZZ_SMOKE_RUNS)

# The supervisor's decoders and verifiers under atheris (tests/fuzz/fuzz_supervisor_inbox.py):
# raw bytes on every channel through the real handlers, FUZZ_RUNS inputs (the offline run:
# `nice -n 19 make fuzz-supervisor FUZZ_RUNS=1000000`, docs/design.md "Fuzzing") from a corpus kept in
# build/fuzz/corpus-supervisor (the harness seeds an empty one with every type's encoding). Prints the executions and the seconds; a crash (an exception out
# of a handler) fails, its input in build/fuzz/artifacts/.
ATHERIS    ?= atheris==3.0.0
FUZZ_RUNS  ?= 1000000
fuzz-atheris: $(STAMPS)/build
	$(PY) -c "import atheris" 2>/dev/null || $(PY) -m pip install --quiet '$(ATHERIS)'
fuzz-supervisor: fuzz-atheris
	work=$(FUZZ_DIR)/corpus-supervisor; mkdir -p $$work $(FUZZ_DIR)/artifacts
	log=$(FUZZ_DIR)/fuzz_supervisor_inbox.log; start=$$(date +%s.%N)
	$(PY) tests/fuzz/fuzz_supervisor_inbox.py -atheris_runs=$(FUZZ_RUNS) -max_len=4096 -len_control=0 \
	    -artifact_prefix=$(FUZZ_DIR)/artifacts/fuzz_supervisor_inbox- $$work > $$log 2>&1 \
	    || { tail -40 $$log; echo "fuzz_supervisor_inbox: FAILED (see $$log)"; exit 1; }
	seconds=$$($(PY) -c "import time; print(round(time.time() - $$start, 1))")
	echo "fuzz_supervisor_inbox: $$(grep -m1 -o '^Done [0-9]* in [0-9]* second' $$log | grep -o '^Done [0-9]*' | grep -o '[0-9]*') executions in $$seconds s (start-up included), no crash"

# The C++ tests built with ASan + UBSan (gcc) in build/sanitize, then ctest there (the test
# executables and what they link; not the Python module).
SANITIZE_DIR   := build/sanitize
test-sanitize: $(STAMPS)/build
	test -f $(SANITIZE_DIR)/build.ninja || cmake -S . -B $(SANITIZE_DIR) -G Ninja \
	    -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DPython_EXECUTABLE=$(abspath $(PY)) -Dpybind11_DIR=$$($(PY) -m pybind11 --cmakedir) \
	    -DRCC_BUILD_TESTS=ON -DCMAKE_UNITY_BUILD=OFF \
	    "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
	    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
	    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null
	cmake --build $(SANITIZE_DIR) -j2 --target rcc_cpp_tests  # every rcc_add_gtest (tests/cpp)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j2 $(CTEST_ARGS)

setup: debian venv

debian: $(STAMPS)/debian
# The browser checks' own packages (a headless browser), for `make test` and `make browser-check`.
debian-test: $(STAMPS)/debian-test
$(STAMPS)/debian-test: tools/debian-packages-test.txt tools/install-debian-packages.sh
	bash tools/install-debian-packages.sh tools/debian-packages-test.txt
	mkdir -p $(STAMPS) && touch $@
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
# and builds the GoogleTest suites (a plain `pip install .` does neither: pyproject.toml); the
# wheel it makes (build/wheel) installs what a user's install does, no test in it, and the install
# check installs that same wheel into a fresh venv instead of compiling everything again.
WHEEL_DIR := build/wheel
# One compile per core: ninja's own default (cores + 2) made the clean build on 2 cores 116 s
# instead of 79 s (the unity batches are large; four at once only share two cores' caches).
BUILD_JOBS ?= $(shell nproc)
# The run-time dependencies (every extra) install while the C++ compiles: pip is mostly download
# and unpack, the compiler is CPU; the wheel's own install then finds them satisfied.
$(STAMPS)/build: $(STAMPS)/venv $(SOURCES) tools/project_requirements.py
	rm -rf $(WHEEL_DIR)
	mkdir -p build
	$(PY) tools/project_requirements.py all test > build/requirements-run.txt
	$(PY) -m pip install --quiet -r build/requirements-run.txt > build/pip-dependencies.log 2>&1 & deps=$$!
	CMAKE_BUILD_PARALLEL_LEVEL=$(BUILD_JOBS) $(PY) -m pip wheel --quiet --no-deps --no-build-isolation -C build-dir=$(BUILD_DIR) \
	    -C cmake.define.RCC_BUILD_TESTS=ON -w $(WHEEL_DIR) . || { wait $$deps; exit 1; }
	wait $$deps || { cat build/pip-dependencies.log; echo "pip could not install the dependencies (above)"; exit 1; }
	wheel=$$(ls $(WHEEL_DIR)/rcc_supervisor-*.whl)
	$(PY) -m pip install --quiet "$$wheel[all,test]"               # its dependencies, every extra
	$(PY) -m pip install --quiet --force-reinstall --no-deps "$$wheel"  # this build, same version or not
	$(VENV)/bin/rcc keygen  # the shared HMAC key at the default path (kept if it exists)
	mkdir -p $(STAMPS) && touch $@

# What a user gets from `pip install <clone>`: a clean clone of HEAD built with build isolation in
# a fresh venv (the C++ compiled again, minutes). The suite's install test (tests/python/
# test_install.py) checks the same things on the wheel of this build (tools/check-install.sh --wheel).
install-check: setup lcm-route
	bash tools/check-install.sh 'udpm://239.255.76.67:8697?ttl=0'

lcm-route:
	bash tools/lcm-multicast-route.sh

clean:
	rm -rf build
