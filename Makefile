# tsreg: every target sets up what it needs itself.
SHELL := /bin/bash
comma := ,
.DEFAULT_GOAL := help

VENV ?= .venv
PY := $(VENV)/bin/python
TSREG := $(VENV)/bin/tsreg
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: help lock setup system-deps demo builtin-demo demo-figure test lint typecheck docs unit bench schema sample clean

help:
	@echo "make demo        - set up and run the rope straightening on the shipped sample data"
	@echo "make test        - set up and run lint, type checks, the docs build and the whole test suite"
	@echo "make experiments - the paper's experiments, both spaces (straighten, knot, unfold, fold),"
	@echo "                   written to docs/results/experiments.md and fold.md"
	@echo "make bench       - benchmarks (ratios against baselines measured in the same run),"
	@echo "                   written to docs/results/benchmarks.md"

# open3d needs libusb-1.0 at import time; install it when missing (we run as root on Debian).
system-deps:
	@if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then \
	  echo "installing libusb-1.0-0 (needed by open3d)"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0) \
	    || { echo "could not install libusb-1.0-0; install it as root" >&2; exit 1; }; \
	fi

# The venv is installed from the lock (exact versions, with hashes), never from the ranges in
# pyproject.toml: a fresh machine gets the same tools as CI. `make lock` updates the lock.
LOCK := requirements-dev.txt
LOCK_PYTHON := 3.11

$(STAMP): $(LOCK) pyproject.toml | system-deps
	@python3 -c 'import sys; sys.exit(sys.version_info[:2] != ($(subst .,$(comma),$(LOCK_PYTHON))))' \
	  || { echo "$(LOCK) is locked for Python $(LOCK_PYTHON); python3 is $$(python3 -V)" >&2; exit 1; }
	rm -rf $(VENV) && python3 -m venv $(VENV)
	$(PY) -m pip install -q --require-hashes -r $(LOCK)
	$(PY) -m pip install -q --no-deps --no-build-isolation -e .
	@touch $(STAMP)

setup: $(STAMP)

# Re-resolve every dependency (the dev tools included) to its newest release within pyproject's
# ranges, for the Python and platform CI runs; review the diff, run make test, commit both files.
lock: setup
	$(VENV)/bin/uv pip compile pyproject.toml --extra dev --generate-hashes --upgrade \
	  --python-version $(LOCK_PYTHON) --python-platform x86_64-unknown-linux-gnu \
	  --custom-compile-command 'make lock' -o $(LOCK)

DEMO_TRAIN := sample_data/rope_straighten/train.bag
DEMO_TEST := sample_data/rope_straighten/test_1

demo: setup
	@rm -f $(OUT)/demo/summary.json
	$(TSREG) run $(DEMO_TRAIN) $(DEMO_TEST) --space both --out $(OUT)/demo || test -s $(OUT)/demo/summary.json  # exit 1: the Cartesian space fails
	$(TSREG) report $(OUT)/demo --out $(OUT)/demo/REPORT.md
	@echo "every intermediate file, the programs and the report are in $(OUT)/demo/"

# docs/demo.png, the README's figure: the run figure `make demo`'s report links (its last image).
demo-figure: demo
	@figure=$$(sed -n 's/^!\[[^]]*\](\([^)]*\.png\))$$/\1/p' $(OUT)/demo/REPORT.md | tail -n 1); \
	  test -n "$$figure" || { echo "$(OUT)/demo/REPORT.md links no figure" >&2; exit 1; }; \
	  cp $(OUT)/demo/$$figure docs/demo.png && echo "docs/demo.png <- $(OUT)/demo/$$figure"

builtin-demo: setup
	$(TSREG) demo --out $(OUT)/builtin-demo

lint: setup
	$(PY) tools/conflict_markers.py
	$(VENV)/bin/ruff check tsreg_cli tests benchmarks tools
	$(VENV)/bin/ruff format --check tsreg_cli tests benchmarks tools

typecheck: setup
	$(VENV)/bin/mypy

unit: setup
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(VENV)/bin/pytest -n 2 -q

# The documentation site (mkdocs.yml, docs/), built where nothing is tracked; --strict fails on
# a broken link or anchor, or a page missing from the nav (not with --quiet: it drops the warnings
# strict counts).
docs: setup
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict -d $(abspath $(OUT))/site

test: lint typecheck docs unit

# Every benchmarks/bench_*.py (each sets and names the cores and threads it runs on), then
# docs/results/benchmarks.md from what they print; BENCH='--only cpd -- --quick' for a part.
bench: setup
	$(PY) benchmarks/run_benchmarks.py $(BENCH)

schema: setup
	$(TSREG) schema --out schemas

sample: setup
	$(TSREG) sample --out sample_data

include pipelines.mk

clean:
	rm -rf $(VENV) $(OUT) .mypy_cache .ruff_cache .pytest_cache
