# Set-up on a fresh machine: `make demo` and `make test` create .venv and install into it when needed.
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
SHARED_MENAGERIE := $(abspath ../shared/menagerie)

# The Panda model: the shared copy when it is there (no internet needed), else the package downloads it.
ifneq ($(wildcard $(SHARED_MENAGERIE)),)
export MENAGERIE_ROOT ?= $(SHARED_MENAGERIE)
endif
export MUJOCO_GL ?= egl

.PHONY: demo test lint bench install-check docs results examples clean

$(STAMP): pyproject.toml constraints.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -c constraints.txt -e '.[test,docs,ros,mcap]'
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/pushlab demo --out pushlab-demo

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks scripts examples

# Every core (pytest-xdist), the 15 slowest tests listed at the end.
test: lint
	$(PY) -m pytest -q -n auto --durations=15

# pushlab as a library: pip install . into a fresh venv beside the oldest numpy/scipy allowed, the demo from elsewhere.
install-check:
	bash scripts/check_install.sh

bench: $(STAMP)
	$(VENV)/bin/pushlab bench

# The documentation site into site/, warnings as errors; the results pages are rendered from their stored runs first.
docs: $(STAMP)
	$(PY) scripts/results.py render
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict

# Re-run every result of the docs' results pages (tens of minutes; nice) and render the pages.
results: $(STAMP)
	nice -n 10 $(PY) scripts/results.py run

# Rewrite the outputs the docs show beside each example (tests/test_examples.py compares them).
examples: $(STAMP)
	for f in examples/*.py; do $(PY) $$f > examples/output/$$(basename $$f .py).txt || exit 1; done

clean:
	rm -rf $(VENV) pushlab-demo site
