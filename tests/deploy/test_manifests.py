"""The deployment files: valid Kubernetes and compose, and consistent with the service they run
(its probes, port, limits) and with each other (names, labels, the proxy's upstream)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import httpx
import kubernetes_validate
import pytest
import yaml

from service.config import Settings
from service.main import create_app

ROOT = Path(__file__).resolve().parents[2]
DEPLOY = ROOT / "deploy"


def _load(name: str) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load((DEPLOY / name).read_text(encoding="utf-8"))
    return data


@pytest.fixture(scope="module")
def k8s() -> dict[str, dict[str, Any]]:
    docs = {}
    for path in sorted((DEPLOY / "k8s").glob("*.yaml")):
        for doc in yaml.safe_load_all(path.read_text(encoding="utf-8")):
            docs[doc["kind"]] = doc
    return docs


def test_every_manifest_is_valid_kubernetes_offline(k8s: dict[str, dict[str, Any]]) -> None:
    assert set(k8s) == {"Deployment", "Service", "HorizontalPodAutoscaler", "PodDisruptionBudget"}
    for doc in k8s.values():
        kubernetes_validate.validate(doc, "1.30.0", strict=True)


@pytest.mark.anyio
async def test_the_probes_are_the_services_own(k8s: dict[str, dict[str, Any]]) -> None:
    (container,) = k8s["Deployment"]["spec"]["template"]["spec"]["containers"]
    probes = [container[p]["httpGet"]["path"] for p in ("readinessProbe", "livenessProbe")]
    assert probes == ["/readyz", "/healthz"]
    transport = httpx.ASGITransport(app=create_app(Settings(api_keys=["k"])))
    async with httpx.AsyncClient(transport=transport, base_url="http://pod") as client:
        for path in probes:  # open even with API keys
            assert (await client.get(path)).status_code == 200
    assert container["resources"]["requests"]["cpu"]
    assert container["resources"]["requests"]["memory"]


def test_the_port_is_the_images(k8s: dict[str, dict[str, Any]]) -> None:
    dockerfile = (ROOT / "Dockerfile").read_text(encoding="utf-8")
    exposed = int(re.search(r"^EXPOSE (\d+)", dockerfile, re.MULTILINE).group(1))  # type: ignore[union-attr]
    (container,) = k8s["Deployment"]["spec"]["template"]["spec"]["containers"]
    (port,) = container["ports"]
    assert port["containerPort"] == exposed
    env = {e["name"]: e.get("value") for e in container["env"]}
    assert env["DRCORE_PORT"] == str(exposed)
    assert env["DRCORE_WORKERS"] == "1"
    assert k8s["Service"]["spec"]["ports"][0]["targetPort"] == port["name"]


def test_names_and_labels_agree(k8s: dict[str, dict[str, Any]]) -> None:
    deployment = k8s["Deployment"]
    labels = deployment["spec"]["template"]["metadata"]["labels"]
    assert deployment["spec"]["selector"]["matchLabels"].items() <= labels.items()
    assert k8s["Service"]["spec"]["selector"].items() <= labels.items()
    assert k8s["PodDisruptionBudget"]["spec"]["selector"]["matchLabels"].items() <= labels.items()
    target = k8s["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"]
    assert (target["kind"], target["name"]) == ("Deployment", deployment["metadata"]["name"])
    assert k8s["HorizontalPodAutoscaler"]["spec"]["minReplicas"] >= 2
    grace = deployment["spec"]["template"]["spec"]["terminationGracePeriodSeconds"]
    assert grace > Settings().shutdown_timeout_s


def test_compose_runs_two_replicas_behind_the_proxy() -> None:
    compose = _load("compose.yaml")
    drcore, proxy = compose["services"]["drcore"], compose["services"]["proxy"]
    assert drcore["deploy"]["replicas"] == 2
    assert "ports" not in drcore  # only the proxy is published
    assert proxy["depends_on"]["drcore"]["condition"] == "service_healthy"
    conf = (DEPLOY / "nginx.conf").read_text(encoding="utf-8")
    assert "server drcore:8000" in conf
    assert drcore["environment"]["DRCORE_PORT"] == "8000"
    mounted = [v.split(":")[0] for v in proxy["volumes"]]
    assert all((DEPLOY / m).exists() for m in mounted)


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def _directive(conf: str, name: str) -> str:
    (line,) = [ln.strip() for ln in conf.splitlines() if ln.strip().startswith(name + " ")]
    return line.removeprefix(name).strip().rstrip(";")


# What the service leaves to the proxy (docs/operations.md, "Slow clients"): uvicorn has no
# setting for a request head's time or size, and closes a connection at its client's end of
# stream before it answers.
PROXY_ONLY = {
    "client_header_timeout": "10s",
    "large_client_header_buffers": "4 16k",
    "proxy_ignore_client_abort": "on",
}


def test_the_proxy_states_the_bounds_the_service_leaves_to_it() -> None:
    conf = (DEPLOY / "nginx.conf").read_text(encoding="utf-8")
    assert {name: _directive(conf, name) for name in PROXY_ONLY} == PROXY_ONLY
    # Request bodies are read whole before they are sent on (a half-close in the middle of a
    # body is refused by the proxy): nothing turns that off.
    directives = [line.split()[0] for line in conf.splitlines() if line.strip()]
    assert "proxy_request_buffering" not in directives
    docs = (ROOT / "docs" / "operations.md").read_text(encoding="utf-8")
    for name, value in PROXY_ONLY.items():
        assert f"`{name} {value}`" in docs, name


def test_the_proxy_bounds_bodies_and_readers_as_the_service_does() -> None:
    conf = (DEPLOY / "nginx.conf").read_text(encoding="utf-8")
    s = Settings()
    assert _directive(conf, "client_body_timeout") == f"{s.body_timeout_s:g}s"
    assert _directive(conf, "send_timeout") == f"{s.write_timeout_s:g}s"
