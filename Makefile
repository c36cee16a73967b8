# seatopt: every target sets up its own virtual environment from nothing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup run test test-all lint bench charts reports clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

## The main job on a shipped problem.
run: $(STAMP)
	$(BIN)/seatopt solve problems/min-peak-transport-80.toml --out out/min-peak-transport-80

## The quick test run (slow tests excluded), then ruff and mypy.
test: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow"
	$(BIN)/ruff check seatopt tests benchmarks
	$(BIN)/mypy seatopt

## Every test, the slow ones included (what CI runs), then ruff and mypy.
test-all: $(STAMP)
	$(BIN)/python -m pytest -q
	$(BIN)/ruff check seatopt tests benchmarks
	$(BIN)/mypy seatopt

lint: $(STAMP)
	$(BIN)/ruff check seatopt tests benchmarks
	$(BIN)/mypy seatopt

## Regenerate the NACA Report 1332 reproduction (reports/naca1332/).
charts: $(STAMP)
	$(BIN)/seatopt charts --out reports/naca1332

## Regenerate the report of every shipped sizing problem (reports/<problem>/): 8-point fronts, 2 processes.
reports: $(STAMP)
	@failed=""; for p in problems/*.toml; do \
	  if $(BIN)/python -c "import sys; from seatopt.problem import is_sizing; sys.exit(not is_sizing(sys.argv[1]))" $$p; then \
	    echo "== $$p"; \
	    $(BIN)/seatopt report $$p --out reports/$$(basename $$p .toml) --workers 2 --points 8 || failed="$$failed $$p"; \
	  fi; \
	done; test -z "$$failed" || { echo "make reports: failed:$$failed"; exit 1; }

## Every benchmark in benchmarks/, each writing its JSON to benchmarks/results/, then the
## table of their figures, benchmarks/RESULTS.md.
bench: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test,bench]'
	mkdir -p benchmarks/results
	for b in benchmarks/bench_*.py; do \
	  echo "== $$b"; \
	  $(BIN)/python $$b > benchmarks/results/$$(basename $$b .py).json.part || exit 1; \
	  mv benchmarks/results/$$(basename $$b .py).json.part benchmarks/results/$$(basename $$b .py).json; \
	done
	$(BIN)/python benchmarks/results_table.py > benchmarks/RESULTS.md

clean:
	rm -rf $(VENV) out
