# Two commands on a fresh machine: `make demo` (set up, build, run the base attack) and `make test`.
# Set-up is idempotent: Debian packages are installed only when missing, the venv is made once, and the
# C++ build directory is kept so rebuilds are incremental.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
BUILD_DEBS := libeigen3-dev libfcl-dev libccd-dev
TEST_DEBS := chromium xvfb
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: demo test install debs test-debs test-python clean sanitize portable-test

# The shipped policy (trained by ES on this mission; its metadata says how) flies the paper's base attack.
DEMO_POLICY := policies/base_attack.npz
DEMO_REPLAY := runs/demo/base_attack.html

demo: install
	mkdir -p $(dir $(DEMO_REPLAY))
	$(BIN)/swarm-run missions/base_attack.xml --policy blue=$(DEMO_POLICY) --render $(DEMO_REPLAY)
	@echo "replay: $(DEMO_REPLAY) (open it in a browser)"

test: install test-debs test-python
	$(BIN)/python -m pytest -q

# Installs the listed Debian packages that are not installed yet.
define apt_install
	@missing=$$(for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
endef

debs:
	$(call apt_install,$(BUILD_DEBS))

test-debs:
	$(call apt_install,$(TEST_DEBS))

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" ninja cmake

# The test extra: pytest, pycma, Ray, the env extra (pettingzoo, gymnasium) and tensorboardX, so the
# optional sep-CMA baseline, the Ray backend, swarm_evolve.env and --tensorboard are tested too; then the
# rl extra as pyproject.toml lists it (torch CPU, Stable-Baselines3, SuperSuit, TorchRL), so the env's
# tests with those clients run too.
test-python: $(BIN)/activate
	$(BIN)/pip install -q "pytest>=7" "cma>=3.3" "ray>=2.9" "pettingzoo>=1.24" "gymnasium>=0.29" "tensorboardX>=2.6"
	$(BIN)/pip install -q $$($(BIN)/python -c "import tomllib; print(' '.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['rl']))")

install: debs $(BIN)/activate
	$(BIN)/pip install -q --no-build-isolation -Cbuild-dir=build/release .

# The route for wheels: a SWARM_PORTABLE build (baseline x86-64: no -march=native, so no FMA and SSE2
# packets) in its own venv and build folder, and the whole suite on it. The golden score has a value per
# instruction set (_core.BUILD_ISA); everything else holds on any build.
PORT_VENV := .venv-portable

portable-test: debs test-debs
	[ -x $(PORT_VENV)/bin/python ] || ($(PYTHON) -m venv $(PORT_VENV) && $(PORT_VENV)/bin/pip install -q \
	  "scikit-build-core>=0.10" "pybind11>=2.12" ninja cmake "pytest>=7" "cma>=3.3" "pettingzoo>=1.24" "gymnasium>=0.29")
	SWARM_PORTABLE=ON $(PORT_VENV)/bin/pip install -q --no-build-isolation -Cbuild-dir=build/portable .
	$(PORT_VENV)/bin/python -c "import swarm_evolve._core as c; assert c.BUILD_ISA == 'x86-64', c.BUILD_ISA"
	$(PORT_VENV)/bin/python -m pytest -q

# ASan + UBSan (float-cast-overflow included) build of the extension in its own venv and build folder,
# then the engine, combat, physics and policy tests and a few seconds of every mission (two seeds) under
# it. Its own target, not part of `make test` (see the README for its time). Python itself is not
# instrumented, so libasan is preloaded, and leak checking is off (CPython's arenas and interned objects
# live until exit). libstdc++ is preloaded with it: Python does not link it, so when libasan starts it
# finds no __cxa_throw to wrap, and the first C++ exception would stop the run in a failed CHECK. pytest
# captures at the sys level, so that a report written just before an abort reaches the terminal.
# Every UBSan check aborts on its first report (-fno-sanitize-recover), so a report
# fails the run. The build is a portable one (baseline x86-64, no FMA) at -O1: with no FMA instruction
# there is nothing to contract, so its episodes are bit-identical to `make portable-test`'s (the golden
# score's "x86-64" value), whatever the optimizer inlines.
SAN_VENV := .venv-sanitize
SAN_FLAGS := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
SAN_ENV = LD_PRELOAD="$$($(CXX) -print-file-name=libasan.so) $$($(CXX) -print-file-name=libstdc++.so)" ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The policy-file fuzzer is left out: it parses files in Python in forked children under an RLIMIT_AS,
# and ASan's shadow memory (terabytes of reserved address space) cannot start under any such limit.
SAN_TESTS := tests/engine tests/combat tests/physics tests/policy --ignore=tests/policy/test_fuzz.py

sanitize: debs
	[ -x $(SAN_VENV)/bin/python ] || ($(PYTHON) -m venv $(SAN_VENV) && $(SAN_VENV)/bin/pip install -q \
	  "scikit-build-core>=0.10" "pybind11>=2.12" ninja cmake "pytest>=7")
	SWARM_PORTABLE=ON $(SAN_VENV)/bin/pip install -q --no-build-isolation -Cbuild-dir=build/sanitize \
	  -Ccmake.build-type=RelWithDebInfo -Ccmake.define.CMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
	  -Ccmake.define.CMAKE_CXX_FLAGS="$(SAN_FLAGS)" -Ccmake.define.CMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" .
	$(SAN_ENV) $(SAN_VENV)/bin/python -c "import swarm_evolve._core as c; assert c.BUILD_SANITIZED, 'not a sanitized build'"
	$(SAN_ENV) $(SAN_VENV)/bin/python -m pytest -q --capture=sys $(SAN_TESTS)
	for m in missions/*.xml missions/*.yaml; do for seed in 1 2; do \
	  $(SAN_ENV) $(SAN_VENV)/bin/swarm-run $$m --seed $$seed -O run.duration=5 >/dev/null || exit 1; done; done

clean:
	rm -rf build $(VENV) $(SAN_VENV) $(PORT_VENV)
