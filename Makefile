# Set-up and the two Quickstart commands. Every target that needs the package
# depends on `install`, which creates .venv on a fresh machine.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test lint typecheck pytest docs bench clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,video]"
	@touch $(STAMP)

install: $(STAMP)

demo: install
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/simplehands demo --out out

lint: install
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/lint-imports --no-cache

typecheck: install
	$(BIN)/mypy

pytest: install
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/pytest -q --durations=25

# The docs site (mkdocs.yml), built strict: a broken link or reference fails it.
# docs/results/ is regenerated from benchmarks/results/*.json first, so it cannot drift.
docs: install
	$(BIN)/python benchmarks/results_pages.py
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet --site-dir site

test: lint typecheck docs pytest

bench: install
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
