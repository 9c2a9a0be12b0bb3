# The two commands of the README: `make run` (the main job) and `make test`.
# Both create .venv with every dependency pinned when it is missing.
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
PKGS := src/mujoco_bridge src/tfs_pattern_gen src/tfs_controller src/tfs_learning
# DDS never leaves this machine; a caller's own choice is kept.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export PYTHONUNBUFFERED := 1

# The editable installs are built with the pinned setuptools and wheel (PEP 660: entry points land
# in $(BIN) whatever pip the system's python brings; an older pip's legacy `setup.py develop` put
# them under .venv/lib/<package>, as colcon's setup.cfg asks). A failed pip fails the target.
PIP := $(BIN)/python -m pip install -q --disable-pip-version-check
# pip's output without its find-links noise, and pip's own exit status.
PIP_FILTERED := 2>&1 | { grep -v "is ignored: it is neither a file nor a directory" || true; }; exit $${PIPESTATUS[0]}

.PHONY: venv run test lint typecheck clean soak

venv: $(VENV)/.installed

$(VENV)/.installed: requirements.lock requirements-build.lock $(foreach p,$(PKGS),$(p)/setup.py)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) -r requirements-build.lock $(PIP_FILTERED)
	$(PIP) -r requirements.lock $(PIP_FILTERED)
	$(PIP) --no-deps --use-pep517 --no-build-isolation $(foreach p,$(PKGS),-e $(p)) $(PIP_FILTERED)
	$(BIN)/python -c "import rclpy, mujoco, rosbags, mujoco_bridge, tfs_controller"
	test -x $(BIN)/tfs || { echo "make venv: $(BIN)/tfs was not installed (the packages' entry points are missing)" >&2; exit 1; }
	touch $@

run: venv
	$(BIN)/tfs run

test: venv
	$(BIN)/python -m pytest

lint: venv
	$(BIN)/ruff check src tests docs
	$(BIN)/mypy

clean:
	rm -rf $(VENV)

# 30 simulated minutes of the recorded walking graph, watched (not part of `make test`; about
# 45-80 min wall here): the report lands in soak/<UTC time>/ (soak.md, soak.json, soak_rss.png).
soak: venv
	$(BIN)/tfs soak --minutes 30
