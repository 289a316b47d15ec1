"""Clients generated from the committed ``openapi/openapi.json``, as a new user would make them,
build without warnings and work against the real server.

- Python: openapi-python-client (installed by ``make test`` into ``.venv-test/generators``, apart
  from the test environment because it pins httpx below the service's version); the typed
  client is imported and called for the single request, both batch forms, the sweep and a
  picture. It reads no ``image/svg+xml`` answer by itself: its documented
  ``content_type_overrides`` option (:data:`GENERATOR_CONFIG`, the committed configuration that
  docs/http.md gives users) reads the pictures as text.
- TypeScript: openapi-typescript's types, installed from the npm registry into a temporary
  directory, type-checked with ``tsc --strict`` together with a small program that uses them,
  which is then run by node against the server. Skipped, saying why, without npm or node.
- Every operation, typed: the programs of ``typed_clients/`` call each operation through the
  generated Python client (``mypy --strict``) and through openapi-fetch over the TypeScript
  types (``tsc --strict``), with no suppression and no cast, and get drcore's answers.
"""

from __future__ import annotations

import importlib
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import drcore
from tests.service.live import ROOT, LiveServer

SPEC = ROOT / "openapi" / "openapi.json"
GENERATORS = Path(os.environ.get("DRCORE_GENERATORS", ROOT / ".venv-test" / "generators"))
NPM_PACKAGES = ("openapi-typescript@7.13.0", "typescript@5.9.3")
GENERATOR_CONFIG = ROOT / "openapi" / "python-client.yaml"
"""openapi-python-client's configuration (``--config``): SVG answers read as text, and the
generated package formatted without the default hook's rewrites, so that all of it passes
``mypy --strict``."""

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def live() -> Iterator[LiveServer]:
    with LiveServer() as server:
        yield server


def _columns(rows: list[dict[str, Any]]) -> dict[str, list[float]]:
    flat = [
        {k: v for k, v in r.items() if k not in ("name", "units", "derivatives")} | r["derivatives"]
        for r in rows
    ]
    return {k: [f[k] for f in flat] for k in flat[0]}


@pytest.fixture(scope="module")
def python_client(tmp_path_factory: pytest.TempPathFactory) -> Any:
    if not (GENERATORS / "openapi_python_client").is_dir():
        pytest.skip(f"openapi-python-client is not installed in {GENERATORS} (make test does)")
    where = tmp_path_factory.mktemp("generated")
    env = {
        **os.environ,
        "PYTHONPATH": str(GENERATORS),
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }
    command = [sys.executable, "-m", "openapi_python_client", "generate", "--path", str(SPEC)]
    command += ["--meta", "none", "--output-path", str(where / "drcore_api")]
    command += ["--config", str(GENERATOR_CONFIG)]
    proc = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "Warning" not in output and "warning" not in output, output
    sys.path.insert(0, str(where))
    try:
        yield importlib.import_module("drcore_api")
    finally:
        sys.path.remove(str(where))
        for name in [m for m in sys.modules if m == "drcore_api" or m.startswith("drcore_api.")]:
            del sys.modules[name]


def test_the_python_client(python_client: Any, live: LiveServer) -> None:
    api = type("api", (), {
        name: importlib.import_module(f"drcore_api.api.dutch_roll.{name}")
        for name in ("evaluate_dutch_roll", "evaluate_dutch_roll_batch", "sweep_dutch_roll",
                     "dutch_roll_mode_shape_svg")
    })  # fmt: skip
    models = importlib.import_module("drcore_api.models")
    with python_client.Client(base_url=live.base) as client:
        jet, light = drcore.examples()["jet-transport"], drcore.examples()["light-airplane"]

        # One enum per concept, shared by every request.
        assert {m.value for m in models.Method} == set(drcore.METHODS)
        assert {u.value for u in models.Units} == {"imperial", "si"}

        single = api.evaluate_dutch_roll.sync(
            client=client, body=models.DutchRollRequest.from_dict({**jet, "methods": ["exact"]})
        )
        assert isinstance(single, models.DutchRollReport)
        exact = single.methods.exact
        want = drcore.evaluate(jet, ["exact"])["methods"]["exact"]
        # Required and nullable: a float, or None where the quantity does not exist; never Unset.
        assert exact.damping_ratio == want["damping_ratio"]
        assert exact.time_to_double_s is None
        assert exact.natural_frequency_rad_s == want["natural_frequency_rad_s"]

        rows = api.evaluate_dutch_roll_batch.sync(
            client=client, body=models.BatchRequest.from_dict({"aircraft": [jet, light]})
        )
        assert [r.name for r in rows.results] == [jet["name"], light["name"]]

        body = {"columns": _columns([jet, light]), "units": "imperial", "fields": ["damping_ratio"]}
        cols = api.evaluate_dutch_roll_batch.sync(
            client=client, body=models.BatchRequest.from_dict(body)
        )
        assert isinstance(cols, models.ColumnsResponse)
        assert cols.columns.exact.damping_ratio == [
            drcore.evaluate(a)["methods"]["exact"]["damping_ratio"] for a in (jet, light)
        ]
        assert cols.row_errors == []

        sweep = api.sweep_dutch_roll.sync(
            client=client,
            body=models.SweepRequest.from_dict(
                {"aircraft": jet, "parameter": "ixx", "values": [115000.0, 230000.0]}
            ),
        )
        assert isinstance(sweep, models.SweepResult)
        assert len(sweep.methods.exact.natural_frequency_rad_s) == 2

        # A picture: its own operation, its answer the SVG text.
        svg = api.dutch_roll_mode_shape_svg.sync(
            client=client, body=models.ModeShapeRequest.from_dict(jet)
        )
        assert isinstance(svg, str) and svg.startswith("<?xml") and "</svg>" in svg


TYPED = Path(__file__).parent / "typed_clients"


def test_every_operation_through_the_python_client_type_checks_and_answers(
    python_client: Any, live: LiveServer
) -> None:
    """``typed_clients/use_client.py`` calls every operation through the generated client:
    ``mypy --strict`` passes on it, and on the whole generated package it imports, without a
    ``type: ignore``, a cast or a module left unchecked, and its answers are drcore's."""
    script = TYPED / "use_client.py"
    text = script.read_text()
    assert "type: ignore" not in text and "cast(" not in text
    assert (TYPED / "mypy.ini").read_text().split() == ["[mypy]", "strict", "=", "True"]
    where = str(Path(python_client.__file__).parent.parent)
    env = {**os.environ, "MYPYPATH": where, "PYTHONPATH": where}
    check = [sys.executable, "-m", "mypy", "--config-file", str(TYPED / "mypy.ini")]
    check += ["--no-incremental", "--cache-dir", os.devnull, str(script)]
    proc = subprocess.run(check, capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    run = [sys.executable, str(script), live.base]
    proc = subprocess.run(run, capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout) == _every_operation()


def _every_operation() -> dict[str, Any]:
    """What the programs of ``typed_clients`` print: drcore's answers."""
    jet = drcore.examples()["jet-transport"]
    exact = drcore.evaluate(jet, ["exact", "improved"])["methods"]["exact"]
    sweep = drcore.sweep(jet, "ixx", [115000.0, 230000.0])["methods"]["exact"]
    return {
        "health": ["ok", "ready"],
        "metrics": True,
        "examples": list(drcore.examples()),
        "single_exact_damping_ratio": exact["damping_ratio"],
        "example_as_is_exact_damping_ratio": drcore.evaluate(jet)["methods"]["exact"][
            "damping_ratio"
        ],
        "rows": 2,
        "columns_exact_damping_ratio": [exact["damping_ratio"]] * 2,
        "columns_exact_d_damping_ratio_d_ixx": drcore.evaluate_columns(
            _columns([jet, jet]), jacobian=["ixx"], fields=["d_damping_ratio_d_ixx"]
        )["exact"]["d_damping_ratio_d_ixx"].tolist(),
        "sweep_exact_frequency": sweep["natural_frequency_rad_s"],
        "sensitivity_parameters": drcore.sensitivity(jet)["parameters"],
        "sensitivity_exact_damping_ratio_ixx": drcore.sensitivity(jet)["methods"]["exact"][
            "damping_ratio"
        ]["ixx"],
        "mode_shape_method": "exact",
        "response_t_s": drcore.response(jet, num=3)["t_s"],
    }


def test_every_operation_through_typescript_type_checks_and_answers(
    tmp_path: Path, live: LiveServer
) -> None:
    """``typed_clients/use_client.mts`` calls every operation through openapi-fetch over
    openapi-typescript's types: ``tsc --strict`` passes with no cast (``as``), no non-null
    assertion and no ``any``, and node's run of it gets drcore's answers."""
    bin_ = _npm_install(tmp_path, (*NPM_PACKAGES, OPENAPI_FETCH))
    _generate_types(bin_, tmp_path)
    source = (TYPED / "use_client.mts").read_text()
    code = "\n".join(line.split("//")[0] for line in source.splitlines())
    assert " as " not in code and "!." not in code and "any" not in code.replace("many", "")
    (tmp_path / "use_client.mts").write_text(source)
    jet = drcore.examples()["jet-transport"]
    flat = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    columns = {k: [v, v] for k, v in (flat | jet["derivatives"]).items()}
    (tmp_path / "columns.mts").write_text(
        'import type { components } from "./api.js";\n\n'
        "// The jet twice, as columns (written by the test from drcore.examples()).\n"
        f'export const columns: components["schemas"]["Columns"] = {json.dumps(columns)};\n'
    )
    (tmp_path / "node.d.ts").write_text("declare const process: { argv: string[] };\n")
    tsc = [str(bin_ / "tsc"), "--strict", "--target", "es2022", "--lib", "es2022,dom"]
    tsc += ["--module", "nodenext", "--moduleResolution", "nodenext", "--outDir", "out"]
    tsc += ["use_client.mts", "columns.mts", "api.d.ts", "node.d.ts"]
    proc = subprocess.run(tsc, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    node = shutil.which("node")
    assert node is not None
    run = subprocess.run(
        [node, "out/use_client.mjs", live.base], cwd=tmp_path, capture_output=True, text=True,
        timeout=60,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == _every_operation()


OPENAPI_FETCH = "openapi-fetch@0.17.0"


def _npm_install(where: Path, packages: tuple[str, ...]) -> Path:
    """``packages`` installed from the npm registry into ``where``: its ``.bin`` folder (the
    test is skipped, saying why, without npm or node or the registry)."""
    npm, node = shutil.which("npm"), shutil.which("node")
    if npm is None or node is None:
        pytest.skip("npm and node are needed to generate and check the TypeScript types")
    install = [npm, "install", "--no-audit", "--no-fund", "--silent", *packages]
    proc = subprocess.run(install, cwd=where, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        pytest.skip(f"the npm registry could not be reached: {proc.stderr[-300:]}")
    return where / "node_modules" / ".bin"


def _generate_types(bin_: Path, where: Path) -> None:
    """openapi-typescript's ``api.d.ts`` from the committed spec, without a warning."""
    gen = subprocess.run(
        # Request fields with a default (ixz, CY_pbar, methods) stay optional: openapi-typescript
        # would otherwise type every field with a default as always present.
        [str(bin_ / "openapi-typescript"), str(SPEC), "-o", "api.d.ts",
         "--default-non-nullable", "false"],
        cwd=where, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert gen.returncode == 0, gen.stdout + gen.stderr
    assert "warn" not in (gen.stdout + gen.stderr).lower(), gen.stdout + gen.stderr


def test_the_typescript_types(tmp_path: Path, live: LiveServer) -> None:
    bin_ = _npm_install(tmp_path, NPM_PACKAGES)
    _generate_types(bin_, tmp_path)
    node = shutil.which("node")
    assert node is not None
    jet = drcore.examples()["jet-transport"]
    (tmp_path / "use.ts").write_text(
        f"""import type {{ components, paths }} from "./api";
type Req = paths["/v1/dutch-roll"]["post"]["requestBody"]["content"]["application/json"];
type Report = components["schemas"]["DutchRollReport"];
const methods: components["schemas"]["Method"][] = ["exact", "improved"];
const body: Req = {{ ...{json.dumps(jet)}, units: "imperial", methods }};
async function main(base: string): Promise<void> {{
  const response = await fetch(base + "/v1/dutch-roll", {{
    method: "POST",
    headers: {{ "content-type": "application/json" }},
    body: JSON.stringify(body),
  }});
  const report = (await response.json()) as Report;
  const exact = report.methods["exact"];
  // damping_ratio is required (number | null): one check, no undefined.
  const zeta: number | null = exact === undefined ? null : exact.damping_ratio;
  // A picture's own operation: its 200 is a string (SVG), not a union with the numbers.
  type Shape = paths["/v1/dutch-roll/mode-shape/svg"]["post"];
  type Picture = Shape["responses"][200]["content"];
  const shape: Shape["requestBody"]["content"]["application/json"] = {{
    ...{json.dumps(jet)}, units: "imperial", method: "improved"
  }};
  const picture = await fetch(base + "/v1/dutch-roll/mode-shape/svg", {{
    method: "POST",
    headers: {{ "content-type": "application/json" }},
    body: JSON.stringify(shape),
  }});
  const svg: Picture["image/svg+xml"] = await picture.text();
  const drawn = picture.status === 200 && svg.startsWith("<?xml");
  console.log(JSON.stringify({{ status: response.status, zeta, drawn }}));
}}
main(process.argv[2]);
"""
    )
    (tmp_path / "node.d.ts").write_text("declare const process: { argv: string[] };\n")
    tsc = [str(bin_ / "tsc"), "--strict", "--target", "es2022", "--lib", "es2022,dom"]
    tsc += ["--module", "commonjs", "--outDir", "out", "use.ts", "api.d.ts", "node.d.ts"]
    proc = subprocess.run(tsc, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    run = subprocess.run(
        [node, "out/use.js", live.base], cwd=tmp_path, capture_output=True, text=True, timeout=60
    )
    assert run.returncode == 0, run.stderr
    answer = json.loads(run.stdout)
    assert answer == {
        "status": 200,
        "zeta": drcore.evaluate(jet, ["exact"])["methods"]["exact"]["damping_ratio"],
        "drawn": True,
    }


def test_the_docs_give_the_configuration_the_tests_generate_with() -> None:
    """docs/http.md's command for the Python client names the committed configuration."""
    doc = (ROOT / "docs" / "http.md").read_text()
    command = "openapi-python-client generate --path openapi/openapi.json --config "
    assert command + str(GENERATOR_CONFIG.relative_to(ROOT)) in doc
