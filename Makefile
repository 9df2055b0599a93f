# Two commands for a user: `make demo` and `make test`. Both create .venv if missing.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Keep DDS discovery on this machine and away from other runs (tests, demos, CI).
ROS_ENV := ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=$${ROS_DOMAIN_ID:-42} \
	AMENT_PREFIX_PATH=$(abspath $(VENV)) RMW_IMPLEMENTATION=rmw_fastrtps_cpp MPLBACKEND=Agg

.PHONY: setup demo test test-all slow soak lint bench clean

$(STAMP): requirements.txt requirements-dev.txt setup.py
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q --no-compile -r requirements-dev.txt   # .pyc written on first import
	$(BIN)/python -m pip install -q --no-deps -e .
	$(BIN)/python -m sliding_force.core.warmup   # compile the kernel into its cache
	touch $@

setup: $(STAMP)

demo: setup
	$(ROS_ENV) $(BIN)/sliding-force demo

# The default suite (minutes): every test but those marked `slow`; its soak is 12 s.
test: setup
	$(BIN)/ruff check .
	$(ROS_ENV) $(BIN)/python -m pytest -q -rR -m "not slow" test

# Everything, the slow real-process DDS tests included (the soak still 12 s).
test-all: setup
	$(BIN)/ruff check .
	$(ROS_ENV) $(BIN)/python -m pytest -q -rR test

# Only the tests marked `slow`.
slow: setup
	$(ROS_ENV) $(BIN)/python -m pytest -q -m slow test

# The 10-minute lockstep soak (docs/reliability.md "Soak"), with its report.
soak: setup
	$(ROS_ENV) SLIDING_FORCE_SOAK_S=600 $(BIN)/python -m pytest -q -s test/test_faults_plant.py -k soak

lint: setup
	$(BIN)/ruff check .

bench: setup
	$(ROS_ENV) $(BIN)/python bench/core_speed.py

clean:
	rm -rf $(VENV) build install log .pytest_cache
