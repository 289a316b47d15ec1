# Two commands on a fresh machine: `make run` installs and serves on 127.0.0.1:8000; `make test`
# installs and runs every check. Each makes its own virtual environment.
PYTHON ?= python3
RUN_VENV := .venv
TEST_VENV := .venv-test
HOST ?= 127.0.0.1
PORT ?= 8000

.PHONY: run test test-generic bench load audit openapi lint clean

$(RUN_VENV)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(RUN_VENV)
	$(RUN_VENV)/bin/pip install -q --upgrade pip
	$(RUN_VENV)/bin/pip install -q -c constraints.txt -e '.[service]'
	touch $@

$(TEST_VENV)/.installed: pyproject.toml constraints.txt generators.txt
	$(PYTHON) -m venv $(TEST_VENV)
	$(TEST_VENV)/bin/pip install -q --upgrade pip
	$(TEST_VENV)/bin/pip install -q -c constraints.txt -e '.[service,test,client,dask,openmdao]'
	$(TEST_VENV)/bin/pip install -q --no-deps --target $(TEST_VENV)/generators -r generators.txt
	touch $@

run: $(RUN_VENV)/.installed
	$(RUN_VENV)/bin/python -m service --host $(HOST) --port $(PORT)

test: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/ruff check .
	$(TEST_VENV)/bin/ruff format --check .
	$(TEST_VENV)/bin/mypy
	$(TEST_VENV)/bin/python scripts/hadolint.py
	$(TEST_VENV)/bin/yamllint --strict deploy .yamllint.yaml
	$(TEST_VENV)/bin/kubernetes-validate --strict --quiet deploy/k8s/*.yaml
	$(TEST_VENV)/bin/python -m pytest

# The core tests again with numba compiling for its baseline CPU (no AVX, no FMA), in a cache of
# their own: a decision that turned on the host's last bits would show here, not on another
# machine. (OPENBLAS_CORETYPE is left as the machine sets it.)
test-generic: $(TEST_VENV)/.installed
	NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=.numba-generic $(TEST_VENV)/bin/python -m pytest -q tests/core src/drcore

bench: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/python bench/run_all.py

# The bounded load test of the real server (loopback, --workers 2, 3 rounds of 30 s): a JSON
# summary of throughput, latency, errors and memory per round.
load: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/python bench/load.py

# Known vulnerabilities in the pinned dependencies (constraints.txt), from PyPI's per-release
# JSON API. Strict: a release it cannot look up fails the audit rather than pass unchecked. Not
# part of `make test`, as it needs the network and its answer changes as advisories appear.
audit: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/pip-audit -r constraints.txt --no-deps --disable-pip --strict --progress-spinner off

openapi: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/python scripts/write_openapi.py

clean:
	rm -rf $(RUN_VENV) $(TEST_VENV) .numba-generic .pytest_cache .mypy_cache .ruff_cache .hypothesis
	find src -name '*.nbi' -o -name '*.nbc' | xargs rm -f
