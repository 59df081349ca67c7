# Set-up and entry points.  `make reproduce` and `make test` are README's two commands.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
STAMP := $(VENV)/.installed-stamp
OUT ?= results/paper
# pytest-xdist processes for the tests (each test file runs whole in one of them)
TEST_WORKERS ?= 2

.PHONY: setup reproduce test test-slow clean

$(STAMP): pyproject.toml
	$(PYTHON) -c 'import sys; assert sys.version_info[:2] == (3, 11), "Python 3.11 is needed, found " + sys.version'
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

reproduce: $(STAMP)
	$(VENV)/bin/python experiments/reproduce_paper.py --out $(OUT) $(ARGS)

test: $(STAMP)
	$(VENV)/bin/lint-imports --no-cache
	$(VENV)/bin/python -m pytest -m "not slow" -n $(TEST_WORKERS) --dist loadfile

test-slow: $(STAMP)
	$(VENV)/bin/python -m pytest -m slow -n $(TEST_WORKERS) --dist loadfile

clean:
	rm -rf $(VENV) results
