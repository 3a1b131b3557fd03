# Two entry points for a fresh machine: `make run` and `make test`.
# Both create .venv on first use and install into it exactly the versions in
# uv.lock (hash-checked), the package itself editable. uv is brought in by pip
# from bootstrap.lock (exact version, hash-checked too); nothing else is
# downloaded outside the lock. Bytecode is compiled at install time: a first
# `make run` would otherwise spend about 9 s compiling the imported modules'
# sources, on every run where PYTHONDONTWRITEBYTECODE is set.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LATEST := .venv-latest
# uv finds the project's environment here and never downloads a Python
export UV_PROJECT_ENVIRONMENT := $(VENV)
export UV_PYTHON_DOWNLOADS := never

$(STAMP): pyproject.toml uv.lock bootstrap.lock
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --disable-pip-version-check --require-hashes --no-deps -r bootstrap.lock
	$(BIN)/uv sync -q --locked --extra dev --compile-bytecode --python $(BIN)/python
	$(BIN)/python -m compileall -q fkmujoco
	touch $(STAMP)

.PHONY: run test lint slow bench upgrade validated test-latest
run: $(STAMP)
	$(BIN)/fkmujoco demo

# the linters first (CI runs `make test` through .ci/run, so CI lints too)
test: lint
	$(BIN)/python -m pytest -q

slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

# the package, the tests, and the studies once they have a folder
LINTED := fkmujoco tests $(wildcard studies)
lint: $(STAMP)
	$(BIN)/ruff check $(LINTED) && $(BIN)/ruff format --check $(LINTED)

bench: $(STAMP)
	$(BIN)/fkmujoco bench

# Refresh the lock: the newest releases that pyproject.toml's ranges admit,
# and the uv that installs them. Review `git diff uv.lock`, run `make test`,
# and rerun or replay the study (docs/reports/reproduction.md) before committing.
upgrade: $(STAMP)
	$(BIN)/uv lock --upgrade
	$(MAKE) validated
	$(BIN)/uv export -q --no-hashes --all-extras --format requirements-txt | grep -E '^uv==' \
	  | $(BIN)/uv pip compile -q --universal --generate-hashes --no-header - -o bootstrap.lock

# The versions the package says it was validated on (fkmujoco/data/validated.json,
# shipped; every command warns when the installed ones differ): copied from uv.lock
validated: $(STAMP)
	$(BIN)/python -c "from fkmujoco.provenance import write_validated; write_validated('uv.lock')"

# The test suite on the newest releases of the day (ignoring uv.lock), in a
# venv of its own, so that the next breaking release is seen before users see it,
# with the [rl] extra and moviepy (the tests marked rl). torch comes first, through
# pip: where a CPU build lies on disk pip takes it (uv would download a CUDA build of
# several GB); then uv installs the newest of everything else around it (a fresh venv:
# no --upgrade, which would replace torch). The suite validates the versions it
# installed (FKMUJOCO_VALIDATING names them: fkmujoco/provenance.py), so commands do
# not warn that they differ from the lock's. Elsewhere, e.g.:
#   make test-latest TORCH='torch --index-url https://download.pytorch.org/whl/cpu'
TORCH ?= torch==2.13.0
test-latest: $(STAMP)
	rm -rf $(LATEST)
	$(BIN)/uv venv -q --seed --python $(BIN)/python $(LATEST)
	$(LATEST)/bin/python -m pip install -q $(TORCH)
	VIRTUAL_ENV=$(LATEST) $(BIN)/uv pip install -q -e '.[dev,rl]' moviepy
	VIRTUAL_ENV=$(LATEST) $(BIN)/uv pip list --format freeze | grep -iE '^(mujoco|dm-control|numpy|scikit-learn|numba|rerun-sdk|gymnasium|ray|torch|stable-baselines3|moviepy)=='
	$(LATEST)/bin/python -c "from fkmujoco.provenance import write_installed; write_installed('$(LATEST)/validating.json')"
	FKMUJOCO_VALIDATING=$(CURDIR)/$(LATEST)/validating.json NUMBA_CACHE_DIR=$(CURDIR)/$(LATEST)/numba-cache $(LATEST)/bin/python -m pytest -q -p no:cacheprovider
