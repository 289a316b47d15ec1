# Two commands on a fresh machine: `make run` installs and serves on 127.0.0.1:8000; `make test`
# installs and runs every check. Each makes its own virtual environment.
PYTHON ?= python3
RUN_VENV := .venv
TEST_VENV := .venv-test
HOST ?= 127.0.0.1
PORT ?= 8000

.PHONY: run test bench openapi lint clean

$(RUN_VENV)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(RUN_VENV)
	$(RUN_VENV)/bin/pip install -q --upgrade pip
	$(RUN_VENV)/bin/pip install -q -c constraints.txt -e '.[service]'
	touch $@

$(TEST_VENV)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(TEST_VENV)
	$(TEST_VENV)/bin/pip install -q --upgrade pip
	$(TEST_VENV)/bin/pip install -q -c constraints.txt -e '.[service,test]'
	touch $@

run: $(RUN_VENV)/.installed
	$(RUN_VENV)/bin/python -m service --host $(HOST) --port $(PORT)

test: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/ruff check .
	$(TEST_VENV)/bin/ruff format --check .
	$(TEST_VENV)/bin/mypy
	$(TEST_VENV)/bin/python scripts/hadolint.py
	$(TEST_VENV)/bin/python -m pytest

bench: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/python bench/run_all.py

openapi: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/python scripts/write_openapi.py

clean:
	rm -rf $(RUN_VENV) $(TEST_VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis
