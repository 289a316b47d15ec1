// Every operation of the service through openapi-fetch over the types openapi-typescript
// generates from the spec: `tsc --strict` passes with no cast (no `as`, no `!`, no `any`), and
// run against a server it prints what it got as JSON (compared with drcore's by the test).
import createClient from "openapi-fetch";
import type { components, paths } from "./api.js";
import { columns } from "./columns.mjs";

type Aircraft = components["schemas"]["Aircraft"];

async function main(base: string): Promise<Record<string, unknown>> {
  const client = createClient<paths>({ baseUrl: base });
  const out: Record<string, unknown> = {};

  const health = await client.GET("/healthz");
  const ready = await client.GET("/readyz");
  out.health = [health.data?.status, ready.data?.status];
  const metrics = await client.GET("/metrics", { parseAs: "text" });
  out.metrics = (metrics.data ?? "").includes("drcore_http_requests_total");

  const examples = await client.GET("/v1/examples");
  out.examples = (examples.data?.examples ?? []).map((e) => e.id);
  const example = await client.GET("/v1/examples/{id}", {
    params: { path: { id: "jet-transport" } },
  });
  if (example.data === undefined) throw new Error("no example");
  const jet: Aircraft = example.data;

  const single = await client.POST("/v1/dutch-roll", {
    body: { ...jet, methods: ["exact", "improved"] },
  });
  out.single_exact_damping_ratio = single.data?.methods.exact?.damping_ratio;

  // The example posted as it is (every option at its default).
  const asIs = await client.POST("/v1/dutch-roll", { body: jet });
  out.example_as_is_exact_damping_ratio = asIs.data?.methods.exact?.damping_ratio;

  const rows = await client.POST("/v1/dutch-roll/batch", {
    body: { aircraft: [jet, jet], methods: ["exact"] },
  });
  out.rows = rows.data !== undefined && "results" in rows.data ? rows.data.results.length : null;

  const cols = await client.POST("/v1/dutch-roll/batch", {
    body: { columns, units: "imperial", fields: ["damping_ratio"] },
  });
  out.columns_exact_damping_ratio =
    cols.data !== undefined && "columns" in cols.data ? cols.data.columns.exact?.damping_ratio : null;

  const grads = await client.POST("/v1/dutch-roll/batch", {
    body: { columns, units: "imperial", jacobian: ["ixx"], fields: ["d_damping_ratio_d_ixx"] },
  });
  out.columns_exact_d_damping_ratio_d_ixx =
    grads.data !== undefined && "columns" in grads.data
      ? grads.data.columns.exact?.d_damping_ratio_d_ixx
      : null;

  const sweep = await client.POST("/v1/dutch-roll/sweep", {
    body: { aircraft: jet, parameter: "ixx", values: [115000.0, 230000.0] },
  });
  out.sweep_exact_frequency =
    typeof sweep.data === "object" ? sweep.data.methods.exact?.natural_frequency_rad_s : null;

  const sensitivity = await client.POST("/v1/dutch-roll/sensitivity", { body: jet });
  out.sensitivity_parameters = sensitivity.data?.parameters;
  out.sensitivity_exact_damping_ratio_ixx = sensitivity.data?.methods.exact?.damping_ratio.ixx;

  const shape = await client.POST("/v1/dutch-roll/mode-shape", { body: jet });
  out.mode_shape_method = typeof shape.data === "object" ? shape.data.method : null;

  const response = await client.POST("/v1/dutch-roll/response", { body: { ...jet, num: 3 } });
  out.response_t_s = typeof response.data === "object" ? response.data.t_s : null;
  return out;
}

main(process.argv[2]).then((out) => console.log(JSON.stringify(out)));
