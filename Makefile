# Two entry points for a fresh machine: `make run` and `make test`.
# Both create .venv and install the package (editable) on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

.PHONY: run test lint slow bench
run: $(STAMP)
	$(BIN)/fkmujoco demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

lint: $(STAMP)
	$(BIN)/ruff check fkmujoco tests && $(BIN)/ruff format --check fkmujoco tests

bench: $(STAMP)
	$(BIN)/fkmujoco bench
