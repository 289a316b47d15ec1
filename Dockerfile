# syntax=docker/dockerfile:1

# --- build: a virtual environment with the dependencies, the package, and the compiled kernel --
FROM python:3.11-slim-bookworm AS build

ENV PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PYTHONDONTWRITEBYTECODE=1 \
    NUMBA_CACHE_DIR=/opt/numba-cache

WORKDIR /src
RUN python -m venv /opt/venv
ENV PATH=/opt/venv/bin:$PATH

# Dependencies first, from pyproject.toml and constraints.txt alone, so that this layer is
# rebuilt only when they change, not on every change to the source.
COPY pyproject.toml constraints.txt ./
RUN python -c "import tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; print('\n'.join(p['dependencies'] + p['optional-dependencies']['service']))" > requirements.txt \
    && pip install --no-cache-dir -c constraints.txt -r requirements.txt

COPY README.md ./
COPY src ./src
COPY service ./service
# The numba kernel compiled once, here, into NUMBA_CACHE_DIR: the service loads it at start.
RUN pip install --no-cache-dir --no-deps . \
    && python -c "import drcore; drcore.warmup()"

# --- runtime: the environment and the compiled kernel, run as an unprivileged user ------------
FROM python:3.11-slim-bookworm

# numba's OpenMP threading layer needs the GNU OpenMP runtime.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libgomp1=12.2.0-14+deb12u1 \
    && rm -rf /var/lib/apt/lists/*

ENV PATH=/opt/venv/bin:$PATH \
    PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    NUMBA_CACHE_DIR=/opt/numba-cache \
    DRCORE_PORT=8000 \
    DRCORE_WORKERS=1

RUN groupadd --system --gid 10001 drcore \
    && useradd --system --no-log-init --uid 10001 --gid drcore --no-create-home drcore
COPY --from=build /opt/venv /opt/venv
# Writable: a machine whose processor differs from the build's compiles the kernel again here.
COPY --from=build --chown=10001:10001 /opt/numba-cache /opt/numba-cache

USER 10001:10001
WORKDIR /app
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:' + os.environ.get('DRCORE_PORT', '8000') + '/healthz', timeout=4)"]

# Port, workers and limits come from DRCORE_* variables (e.g. docker run -e DRCORE_WORKERS=4).
CMD ["python", "-m", "service", "--host", "0.0.0.0"]
