# Two commands do all the set-up on a fresh machine with Python 3.11 and make:
#   make run    install runlab into .venv and reproduce both papers (--fast) into
#               results/report/index.html
#   make test   install runlab with its dev extra into .venv and run the test suite
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python

.PHONY: run test test-all lint bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --upgrade pip >/dev/null

# Installing ends with `runlab warmup`: numba compiles every kernel once into the cache
# next to the sources, which `make run` and `make test` then share.
$(VENV)/.installed: pyproject.toml | $(PY)
	$(PY) -m pip install -e .
	$(VENV)/bin/runlab warmup
	touch $@

$(VENV)/.installed-dev: pyproject.toml | $(PY)
	$(PY) -m pip install -e '.[dev]'
	$(VENV)/bin/runlab warmup
	touch $@ $(VENV)/.installed

run: $(VENV)/.installed
	$(VENV)/bin/runlab reproduce --fast --out results
	@echo "open $(CURDIR)/results/report/index.html"

test: $(VENV)/.installed-dev
	$(VENV)/bin/ruff check src tests benchmarks tools examples
	$(PY) -m pytest

test-all: $(VENV)/.installed-dev
	$(PY) -m pytest -m ''

lint: $(VENV)/.installed-dev
	$(VENV)/bin/ruff check src tests benchmarks tools examples

# Every benchmark at its full size (tests/test_benchmarks.py runs each with --smoke);
# bench_fast_path also writes its ratios (issue 22's speed targets) to results/.
bench: $(VENV)/.installed
	$(PY) benchmarks/bench_slip.py
	$(PY) benchmarks/bench_biped.py
	$(PY) benchmarks/bench_bid.py
	$(PY) benchmarks/bench_templates.py
	$(PY) benchmarks/bench_coldstart.py
	$(PY) benchmarks/bench_mujoco.py
	$(PY) benchmarks/bench_world.py
	$(PY) benchmarks/bench_animate.py
	mkdir -p results
	$(PY) benchmarks/bench_fast_path.py --json results/fast_path.json

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
