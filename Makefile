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
export MPLBACKEND ?= Agg

.PHONY: install demo test bench lint clean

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
# default_sigint for the children its workers would otherwise start deaf to Ctrl-C)
test: $(PRIMED)
	$(BIN)/python -m pytest -q -n auto --dist worksteal

$(BENCHED): $(STAMP)
	if $(BIN)/python -m pip install --quiet -e ".[bench]"; then touch $(BENCHED); else \
	  echo "make bench: numbalsoda did not build (it needs gfortran: apt-get install gfortran);" \
	    "installing the other peers, numbalsoda is skipped"; \
	  $(BIN)/python -m pip install --quiet -e ".[bench-no-fortran]"; fi

bench: $(PRIMED) $(BENCHED)
	$(BIN)/python -m benchmarks

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks

clean:
	rm -rf $(VENV) demo-output .pytest_cache
