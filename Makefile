# Two commands for a fresh machine: `make demo` (the main job) and `make test`.
# Both create .venv and install the project into it when pyproject.toml changed.

PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
RUN    ?= runs/demo
# Locally `make test` runs the fast suite; under CI (CI=true) the slow-marked tests run too.
MARKERS ?= $(if $(filter true,$(CI)),,not slow)
# CI also installs the optional Ray extra, so the test that runs a campaign through a local Ray instance
# runs there (it skips with a message where Ray is missing).
EXTRAS ?= $(if $(filter true,$(CI)),dev$(COMMA)ray,dev)
COMMA  := ,
# Test processes (pytest-xdist): one per core; `make test TEST_WORKERS=0` runs the suite in one process. Work
# stealing keeps a module's tests, and so its module-scoped fixtures, mostly on one worker.
TEST_WORKERS ?= auto

.PHONY: demo test test-all diagrams bench system-deps clean

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "error: $(PYTHON) not found (this project needs Python 3.11)"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[$(EXTRAS)]'
	@touch $@

# Graphviz renders diagram pictures; without it the SVG step says so and the rest works.
system-deps:
	@command -v dot >/dev/null || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    (apt-get update -qq && apt-get install -y -qq graphviz >/dev/null) \
	      || echo "warning: could not install graphviz; diagram pictures will be skipped"; \
	  else echo "warning: graphviz ('dot') missing and not root; diagram pictures will be skipped"; fi; }

demo: $(STAMP) system-deps
	$(BIN)/icub-drake demo --out $(RUN)

test: $(STAMP) system-deps
	$(BIN)/python -m pytest -m "$(MARKERS)" -q -n $(TEST_WORKERS) --dist worksteal

test-all: MARKERS :=
test-all: test

diagrams: $(STAMP) system-deps
	$(BIN)/icub-drake diagram --out diagrams/station.svg

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_station.py

clean:
	rm -rf $(VENV) .cache build *.egg-info
