# syntax=docker/dockerfile:1

# --- build: a virtual environment with the dependencies, then the package -------------------
# The full image, for its C compiler: drcore's batch writer has a small C helper
# (src/drcore/_splice.c). Same Python and Debian release as the runtime image below.
FROM python:3.11-bookworm AS build

ENV PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PYTHONDONTWRITEBYTECODE=1

WORKDIR /src
RUN python -m venv /opt/venv
ENV PATH=/opt/venv/bin:$PATH

# Dependencies first, from pyproject.toml and constraints.txt alone, so that this layer is
# rebuilt only when they change, not on every change to the source.
COPY pyproject.toml constraints.txt ./
RUN python -c "import tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; print('\n'.join(p['dependencies'] + p['optional-dependencies']['service']))" > requirements.txt \
    && pip install --no-cache-dir -c constraints.txt -r requirements.txt

COPY setup.py ./
COPY src ./src
COPY service ./service
RUN pip install --no-cache-dir --no-deps . \
    && python -c "import drcore._splice"

# --- runtime: the environment only, run as an unprivileged user -------------------------------
FROM python:3.11-slim-bookworm

ENV PATH=/opt/venv/bin:$PATH \
    PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    DRCORE_PORT=8000 \
    DRCORE_WORKERS=1

RUN groupadd --system --gid 10001 drcore \
    && useradd --system --no-log-init --uid 10001 --gid drcore --no-create-home drcore
COPY --from=build /opt/venv /opt/venv

USER 10001:10001
WORKDIR /app
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:' + os.environ.get('DRCORE_PORT', '8000') + '/healthz', timeout=4)"]

# Port, workers and limits come from DRCORE_* variables (e.g. docker run -e DRCORE_WORKERS=4).
CMD ["python", "-m", "service", "--host", "0.0.0.0"]
