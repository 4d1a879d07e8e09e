# rebdyn: every target sets up .venv itself (idempotent, fast when up to date).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Numba's disk cache primed by `rebdyn warmup` (docs/dynamics.md, "Start-up and
# compile time"); redone when a source changes, as the cache is keyed by them
PRIMED := $(VENV)/.primed
# the benchmark extra (the compiled peers of benchmarks/bench_peers.py); not
# touched when numbalsoda failed to build, so that a later `make bench` retries
BENCHED := $(VENV)/.bench-installed
SOURCES := $(shell find src/rebdyn -name '*.py' -o -name '*.toml')
# the flexible benchmark's second venv (docs/flexible.md, "Benchmark against ROSS's own
# Newmark"): ROSS 3's robust Newmark needs Python >= 3.13, the project's venv stays on 3.11.
# PY313: the first python3.13 that runs (PATH, then pyenv's 3.13 versions), or PY313=...
VENV313 := .venv-ross3
STAMP313 := $(VENV313)/.installed
PY313 ?= $(shell for p in python3.13 $$(pyenv root 2>/dev/null || echo "$${PYENV_ROOT:-$$HOME/.pyenv}")/versions/3.13*/bin/python3.13; \
	do "$$p" -c 'import sys; assert sys.version_info[:2] == (3, 13); print(sys.executable)' \
	2>/dev/null && break; done)
export MPLBACKEND ?= Agg

.PHONY: install demo test test-thorough bench ross3-env lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,parallel,flexible]"
	touch $(STAMP)

$(PRIMED): $(STAMP) $(SOURCES)
	$(BIN)/rebdyn warmup --quiet
	touch $(PRIMED)

install: $(PRIMED)

demo: $(PRIMED)
	$(BIN)/rebdyn demo --out demo-output

# the tests on every core (pytest-xdist; tests/integration/cli_helpers.py's
# default_sigint for the children its workers would otherwise start deaf to Ctrl-C),
# without those marked slow (pyproject.toml), which test-thorough runs
test: $(PRIMED)
	$(BIN)/python -m pytest -q -n auto --dist worksteal --durations=30 -m "not slow"

# every test, the slow ones too, under the randomized hypothesis profile with ten times the
# examples (tests/hypothesis_profiles.py): run before a change lands; `make test` is
# derandomized
test-thorough: $(PRIMED)
	HYPOTHESIS_PROFILE=thorough $(BIN)/python -m pytest -q -n auto --dist worksteal --durations=30

$(BENCHED): $(STAMP)
	if $(BIN)/python -m pip install --quiet -e ".[bench]"; then touch $(BENCHED); else \
	  echo "make bench: numbalsoda did not build (it needs gfortran: apt-get install gfortran);" \
	    "installing the other peers, numbalsoda is skipped"; \
	  $(BIN)/python -m pip install --quiet -e ".[bench-no-fortran]"; fi

$(STAMP313): pyproject.toml
	test -x $(VENV313)/bin/python || "$(PY313)" -m venv $(VENV313)
	$(VENV313)/bin/python -m pip install --quiet --upgrade pip
	$(VENV313)/bin/python -m pip install --quiet -e ".[flexible]"
	touch $(STAMP313)

# bench_flexible runs whole in .venv-ross3 when it is there (REBDYN_ROSS3_PYTHON), the
# rest in .venv; without Python 3.13 it runs in .venv, ROSS 2.3's simple Newmark only.
# ross3-env's only recursive line is the sub-make, so `make -n bench` stays a dry run.
ross3-env:
	@if [ -z "$(PY313)" ]; then echo "make bench: no Python 3.13 found (PATH," \
	  "pyenv, or PY313=...): ROSS 3's robust Newmark is skipped"; \
	else $(MAKE) --no-print-directory $(STAMP313) || { rm -f $(STAMP313); \
	  echo "make bench: $(VENV313) did not install: ROSS 3's robust Newmark is skipped"; }; fi

bench: $(PRIMED) $(BENCHED) ross3-env
	@if [ -f $(STAMP313) ]; then export REBDYN_ROSS3_PYTHON="$(CURDIR)/$(VENV313)/bin/python"; \
	fi; $(BIN)/python -m benchmarks

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks

clean:
	rm -rf $(VENV) $(VENV313) demo-output .pytest_cache
