// Solves a CPLEX LP file (scanplan plan --export-lp) with HiGHS from the npm
// package `highs` (WebAssembly, one thread); writes a HiGHS-style solution file.
//
// usage: node highs_solve.mjs MODEL.lp TIME_LIMIT_S OUT.sol
// prints one JSON line: {"status", "optimal", "objective", "seconds"}
import loadHighs from "highs";
import { readFileSync, writeFileSync } from "node:fs";

const [model, limit, out] = process.argv.slice(2);
if (!model || !limit || !out) {
  console.error("usage: node highs_solve.mjs MODEL.lp TIME_LIMIT_S OUT.sol");
  process.exit(2);
}
const highs = await loadHighs();
const text = readFileSync(model, "utf8");
const start = process.hrtime.bigint();
// Zero gaps: the objective is W * standpoints + tour length with W a power of
// ten, so HiGHS's default relative gap (1e-4) would accept a longer tour.
const r = highs.solve(text, {
  time_limit: Number(limit),
  mip_rel_gap: 0,
  mip_abs_gap: 1e-6,
  threads: 1,
  output_flag: false,
});
const seconds = Number(process.hrtime.bigint() - start) / 1e9;
const names = Object.keys(r.Columns ?? {});
const feasible = names.length > 0 && Number.isFinite(r.ObjectiveValue) && r.Status !== "Infeasible";
const lines = ["Model status", r.Status, "", "# Primal solution values", feasible ? "Feasible" : "None"];
if (feasible) {
  lines.push(`Objective ${r.ObjectiveValue}`, `# Columns ${names.length}`);
  for (const n of names) lines.push(`${n} ${r.Columns[n].Primal}`);
}
writeFileSync(out, lines.join("\n") + "\n");
console.log(JSON.stringify({ status: r.Status, optimal: r.Status === "Optimal", objective: feasible ? r.ObjectiveValue : null, seconds }));
