# glbench: the two commands of the README (`make bench`, `make test`) set everything up
# by themselves on a fresh machine.
PYTHON ?= python3.11
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.glbench-installed
OUT ?= results

.PHONY: bench test lint format study assets clean

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -e ".[dev]"
	@touch $(STAMP)

## The main job: the GL-Robot design report and the default benchmark suite's report.
bench: $(STAMP)
	@mkdir -p $(OUT)
	$(PY) -m glbench mechanism --json $(OUT)/mechanism.json
	$(PY) -m glbench bench --out $(OUT)/bench

## Lint, type-check, then the test suite on both cores (slow studies excluded); a core that
## runs out of tests takes the other's (worksteal): the long ones no longer end the run alone.
test: $(STAMP) lint
	$(PY) -m pytest -n 2 --dist worksteal -m "not slow"

lint: $(STAMP)
	$(PY) -m ruff check glbench tests benchmarks examples
	$(PY) -m ruff format --check glbench tests benchmarks examples
	$(PY) -m mypy

format: $(STAMP)
	$(PY) -m ruff format glbench tests benchmarks examples
	$(PY) -m ruff check --fix glbench tests benchmarks examples

## Slow studies (minutes), reported in the CHANGELOG and the issues.
study: $(STAMP)
	$(PY) -m pytest -m slow -s

## Regenerate the committed assets from GLRobotParams.
assets: $(STAMP)
	$(PY) -m glbench assets

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache
