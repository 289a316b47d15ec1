"""Every operation of the service through the client generated from its spec, typed throughout:
``mypy --strict`` passes on this file with no suppression and no cast, and run against a server
it prints what it got as JSON (compared with drcore's own answers by the test)."""

from __future__ import annotations

import json
import sys

from drcore_api import Client
from drcore_api.api.dutch_roll import (
    dutch_roll_mode_shape,
    dutch_roll_response,
    dutch_roll_sensitivity,
    evaluate_dutch_roll,
    evaluate_dutch_roll_batch,
    sweep_dutch_roll,
)
from drcore_api.api.examples import get_example, list_examples
from drcore_api.api.health import healthz, readyz
from drcore_api.api.operations import metrics
from drcore_api.models import (
    Aircraft,
    BatchRequest,
    BatchResponse,
    ColumnsResponse,
    DutchRollReport,
    DutchRollRequest,
    ExampleList,
    FreeResponse,
    Health,
    Method,
    ModeShape,
    ModeShapeRequest,
    Readiness,
    ResponseRequest,
    SensitivityResult,
    SweepRequest,
    SweepResult,
)
from drcore_api.types import Unset


def main(base: str) -> dict[str, object]:
    out: dict[str, object] = {}
    with Client(base_url=base) as client:
        health = healthz.sync(client=client)
        assert isinstance(health, Health)
        ready = readyz.sync(client=client)
        assert isinstance(ready, Readiness)
        out["health"] = [health.status, ready.status]
        text = metrics.sync(client=client)
        assert isinstance(text, str)
        out["metrics"] = "drcore_http_requests_total" in text

        examples = list_examples.sync(client=client)
        assert isinstance(examples, ExampleList)
        out["examples"] = [e.id for e in examples.examples]
        jet = get_example.sync("jet-transport", client=client)
        assert isinstance(jet, Aircraft)

        # The example, posted as it came, with the methods set.
        single = evaluate_dutch_roll.sync(
            client=client,
            body=DutchRollRequest.from_dict({**jet.to_dict(), "methods": ["exact", "improved"]}),
        )
        assert isinstance(single, DutchRollReport)
        exact = single.methods.exact  # a property per method, sent when asked for
        assert not isinstance(exact, Unset)
        out["single_exact_damping_ratio"] = exact.damping_ratio

        # The example's Aircraft posted as it is (every option at its default): the body of
        # each operation an Aircraft alone is a request of is the request or an Aircraft.
        as_is = evaluate_dutch_roll.sync(client=client, body=jet)
        assert isinstance(as_is, DutchRollReport)
        as_is_exact = as_is.methods.exact
        assert not isinstance(as_is_exact, Unset)
        out["example_as_is_exact_damping_ratio"] = as_is_exact.damping_ratio

        rows = evaluate_dutch_roll_batch.sync(
            client=client, body=BatchRequest(aircraft=[jet, jet], methods=[Method.EXACT])
        )
        assert isinstance(rows, BatchResponse)
        out["rows"] = len(rows.results)

        flat = {k: v for k, v in jet.to_dict().items() if k not in ("name", "derivatives")}
        flat.update(jet.derivatives.to_dict())
        units = flat.pop("units")
        columns = {k: [v, v] for k, v in flat.items()}
        body = {"columns": columns, "units": units, "fields": ["damping_ratio"]}
        cols = evaluate_dutch_roll_batch.sync(client=client, body=BatchRequest.from_dict(body))
        assert isinstance(cols, ColumnsResponse)
        exact_columns = cols.columns.exact
        assert not isinstance(exact_columns, Unset)
        out["columns_exact_damping_ratio"] = exact_columns.damping_ratio

        # A jacobian column alone: a typed property of the method's columns.
        body = {"columns": columns, "units": units, "jacobian": ["ixx"],
                "fields": ["d_damping_ratio_d_ixx"]}  # fmt: skip
        grads = evaluate_dutch_roll_batch.sync(client=client, body=BatchRequest.from_dict(body))
        assert isinstance(grads, ColumnsResponse)
        exact_grads = grads.columns.exact
        assert not isinstance(exact_grads, Unset)
        out["columns_exact_d_damping_ratio_d_ixx"] = exact_grads.d_damping_ratio_d_ixx

        sweep = sweep_dutch_roll.sync(
            client=client,
            body=SweepRequest.from_dict(
                {"aircraft": jet.to_dict(), "parameter": "ixx", "values": [115000.0, 230000.0]}
            ),
        )
        assert isinstance(sweep, SweepResult)
        series = sweep.methods.exact
        assert not isinstance(series, Unset)
        out["sweep_exact_frequency"] = series.natural_frequency_rad_s

        sens = dutch_roll_sensitivity.sync(client=client, body=jet)
        assert isinstance(sens, SensitivityResult)
        out["sensitivity_parameters"] = sens.parameters
        by_input = sens.methods.exact
        assert not isinstance(by_input, Unset)
        out["sensitivity_exact_damping_ratio_ixx"] = by_input.damping_ratio.ixx

        shape = dutch_roll_mode_shape.sync(
            client=client, body=ModeShapeRequest.from_dict({**jet.to_dict(), "method": "exact"})
        )
        assert isinstance(shape, ModeShape)
        shape = dutch_roll_mode_shape.sync(client=client, body=jet)
        assert isinstance(shape, ModeShape)
        out["mode_shape_method"] = shape.method

        response = dutch_roll_response.sync(
            client=client, body=ResponseRequest.from_dict({**jet.to_dict(), "num": 3})
        )
        assert isinstance(response, FreeResponse)
        out["response_t_s"] = response.t_s
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1])))
