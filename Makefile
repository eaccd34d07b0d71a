# foonlogic: the single entry point.   `make help` lists the targets.
#
#   make run     set up, then run the main job on the embedded example FOONs
#   make test    set up, then every test: plunit, pytest on both bridges, the linters
#   make lint    only the linters: ruff check, ruff format --check and mypy
#
# Every target that needs the environment runs `make setup` first, which is
# fast when nothing is missing (scripts/setup.sh, docs/setup.md).

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
MAKEFLAGS += --no-print-directory

ROOT := $(CURDIR)
VENV := $(ROOT)/.venv
PY   := $(VENV)/bin/python
# The project's SWI-Prolog, when setup built one, comes first.
export PATH := $(ROOT)/.swipl/bin:$(PATH)

PLT   := $(sort $(wildcard tests/*.plt))
BENCH := $(sort $(wildcard benchmarks/bench_*.py))

# Extra arguments: `make test PYTEST_ARGS="-x -k reader"`, `make run ARGS="--json"`.
PYTEST_ARGS ?=
ARGS ?=
# Plunit files fail on printed errors and warnings (a test that leaves a
# choicepoint, a singleton variable); `PLUNIT_STRICT=` keeps only errors.
PLUNIT_STRICT ?= --on-warning=status

.PHONY: help setup run test test-prolog test-python lint format layers bench clean distclean install \
        _plunit _pytest-janus _pytest-pyswip _lint

help: ## list the targets
	@echo "foonlogic targets:"
	@grep -E '^[a-z][a-z-]*:.*## ' $(MAKEFILE_LIST) \
	    | awk 'BEGIN { FS = ":.*## " } { printf "  make %-12s %s\n", $$1, $$2 }'

setup: ## provide SWI-Prolog >= 9.1.12 and .venv/ (idempotent, fast when done)
	@bash scripts/setup.sh

run: setup ## set up, then run the main job on the embedded examples (ARGS=... passed on)
	@if $(VENV)/bin/foonlogic run --help >/dev/null 2>&1; then \
	    echo "==> foonlogic run $(ARGS)" >&2; $(VENV)/bin/foonlogic run $(ARGS); \
	else \
	    echo "==> foonlogic stats $(ARGS)" >&2; $(VENV)/bin/foonlogic stats $(ARGS); \
	fi

# -k: every step runs, whatever the others find; the target fails if any did.
test: setup ## set up, then plunit, pytest with FOONLOGIC_ENGINE=janus and =pyswip, and the linters
	@$(MAKE) -k _plunit _pytest-janus _pytest-pyswip _lint \
	    || { echo "make test: FAILED (see the messages above)" >&2; exit 1; }

test-prolog: setup ## only the plunit tests (tests/*.plt)
	@$(MAKE) _plunit

test-python: setup ## only pytest (tests/ and doctests in foonlogic/), on both bridges
	@$(MAKE) -k _pytest-janus _pytest-pyswip

lint: setup ## ruff check, ruff format --check and mypy (settings in pyproject.toml)
	@$(MAKE) _lint

format: setup ## rewrite the Python files: ruff's automatic fixes (import order...), then ruff format
	$(PY) -m ruff check --fix-only --quiet .
	$(PY) -m ruff format .

layers: ## redraw docs/layers.dot and docs/img/layers.svg from the code (docs/design.md)
	$(PY) scripts/layers.py

bench: setup ## run every benchmarks/bench_*.py (results go in benchmarks/RESULTS.md by hand)
	@if [ -z "$(BENCH)" ]; then echo "make bench: no benchmarks/bench_*.py yet"; exit 0; fi; \
	for f in $(BENCH); do echo "==> $(notdir $(PY)) $$f"; $(PY) "$$f"; done

install: ## nothing to build: SWI-Prolog's pack_install runs this (pack.pl, prolog/foonlogic.pl)
	@echo "foonlogic: the Prolog pack needs no build (kb/ is loaded as it is)"

clean: ## remove caches and generated files (keeps .venv/, .swipl/, .cache/ and logs/)
	rm -rf .pytest_cache .hypothesis .ruff_cache .mypy_cache build benchmarks/data
	find . \( -path ./.venv -o -path ./.swipl -o -path ./.cache -o -path ./.git \) -prune \
	    -o \( -name __pycache__ -o -name '*.qlf' \) -prune -exec rm -rf {} +

distclean: clean ## also remove what setup made: .venv/, .swipl/ and .cache/ (a rebuild takes minutes)
	rm -rf .venv .swipl .cache

# ---- internal steps of `make test` (no set-up of their own)

# One swipl process per file; `halt` (not halt(0)) lets --on-error=status
# turn printed errors, e.g. a load error in the file, into exit status 1.
_plunit:
	@if [ -z "$(PLT)" ]; then echo "make test: ERROR: no Prolog tests found (tests/*.plt)" >&2; exit 1; fi
	@failed=(); for f in $(PLT); do \
	    echo "==> plunit $$f"; \
	    swipl --on-error=status $(PLUNIT_STRICT) -g '(run_tests -> halt ; halt(1))' -t 'halt(1)' "$$f" </dev/null \
	        || failed+=("$$f"); \
	done; \
	if [ $${#failed[@]} -gt 0 ]; then echo "make test: plunit FAILED in: $${failed[*]}" >&2; exit 1; fi; \
	echo "==> plunit: all $(words $(PLT)) files passed"

# pytest exits 5 when it collected no test: that is an error here, not a pass.
_pytest-janus _pytest-pyswip:
	@engine=$(patsubst _pytest-%,%,$@); echo "==> pytest with FOONLOGIC_ENGINE=$$engine"; \
	set +e; FOONLOGIC_ENGINE=$$engine $(PY) -m pytest $(PYTEST_ARGS) tests foonlogic </dev/null; rc=$$?; set -e; \
	if [ $$rc -eq 5 ]; then echo "make test: ERROR: pytest ran no tests with FOONLOGIC_ENGINE=$$engine (exit 5)" >&2; exit 1; fi; \
	if [ $$rc -ne 0 ]; then echo "make test: pytest FAILED with FOONLOGIC_ENGINE=$$engine (exit $$rc)" >&2; fi; \
	exit $$rc

# All three run, whatever the first finds; the step fails if any of them did.
# `make format` fixes what ruff format --check (and the fixable part of ruff
# check) reports.
_lint:
	@failed=(); \
	echo "==> ruff check"; $(PY) -m ruff check . || failed+=("ruff check"); \
	echo "==> ruff format --check"; $(PY) -m ruff format --check . || failed+=("ruff format --check (run: make format)"); \
	echo "==> mypy"; $(PY) -m mypy || failed+=("mypy"); \
	if [ $${#failed[@]} -gt 0 ]; then printf 'make lint: FAILED: %s\n' "$${failed[@]}" >&2; exit 1; fi; \
	echo "==> lint: ruff and mypy passed"
