# Two commands on a fresh machine: `make demo` and `make test`.
# The venv is (re)built only when the pinned dependencies or the package metadata change.
PYTHON ?= python3
VENV   := .venv
STAMP  := $(VENV)/.installed
PY     := $(VENV)/bin/python
export AMENT_PREFIX_PATH := $(CURDIR)/$(VENV)
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
# numba caches compiled code but does not notice when a function it inlined changed in
# another file: keep the cache in the venv and drop it whenever any source file changes
NUMBA_CACHE := $(VENV)/numba-cache
export NUMBA_CACHE_DIR := $(CURDIR)/$(NUMBA_CACHE)
SOURCES := $(shell find footstep_planner msg_adapters hrp3l_description -name '*.py' 2>/dev/null)

.PHONY: demo test bench pushes venv clean

venv: $(STAMP)

$(STAMP): requirements.txt constraints.txt setup.py setup.cfg package.xml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -c constraints.txt -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@# setup.cfg puts executables in lib/footstep_planner (for `ros2 run`); expose the CLI too
	ln -sf ../lib/footstep_planner/footstep-planner $(VENV)/bin/footstep-planner
	@touch $(STAMP)

# and compile the planner's kernels into it once, so that neither the demo's planner node nor
# the tests pay the compilation (cold: about 50 s of the planner's warm-up on 2 cores)
$(NUMBA_CACHE)/.sources: $(SOURCES) | $(STAMP)
	@rm -rf $(NUMBA_CACHE) && mkdir -p $(NUMBA_CACHE)
	$(PY) -c "from footstep_planner.config import load_param_file; \
	from footstep_planner.runtime.planner_runtime import PlannerRuntime; \
	PlannerRuntime(load_param_file()).warm_up()"
	@touch $@

demo: $(STAMP) $(NUMBA_CACHE)/.sources
	$(VENV)/bin/footstep-planner demo --out out/demo

test: $(STAMP) $(NUMBA_CACHE)/.sources
	$(PY) -m pytest -q

bench: $(STAMP) $(NUMBA_CACHE)/.sources
	$(VENV)/bin/footstep-planner bench

pushes: $(STAMP) $(NUMBA_CACHE)/.sources
	$(VENV)/bin/footstep-planner pushes

clean:
	rm -rf $(VENV) build install log out *.egg-info
