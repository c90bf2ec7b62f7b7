#!/usr/bin/env bash
# Peer benchmark: scanplan OneStep against CBC and HiGHS on the exported OneStep
# model of each test scene with at most MAX_CANDIDATES candidates; prints a table.
#
# usage: bench/peers/run.sh [SCENE.geojson ...]
# env:   T               time limit per solver run, seconds (default 600)
#        SCANPLAN        the scanplan program (default build/bin/scanplan)
#        MAX_CANDIDATES  scenes of tests/data/scenes/README.tsv up to this many (default 660)
#        SCENES          how many of them, smallest first (default all)
#        OUT             work directory (default bench/peers/out)
#        PLAN_FLAGS      extra flags for every scanplan plan call, e.g. "--grid-size 3"
#        HARD            kill a peer still running after this many seconds (default T + max(60, T/2))
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
T=${T:-600}
SCANPLAN=${SCANPLAN:-$root/build/bin/scanplan}
MAX_CANDIDATES=${MAX_CANDIDATES:-660}
OUT=${OUT:-$here/out}
mkdir -p "$OUT"

[ -x "$SCANPLAN" ] || { echo "run.sh: no scanplan program at $SCANPLAN (build scanplan_cli, or set SCANPLAN)" >&2; exit 2; }
if ! command -v cbc >/dev/null; then
    echo "run.sh: installing coinor-cbc" >&2
    if [ "$(id -u)" = 0 ]; then apt-get update -qq && apt-get install -y -qq coinor-cbc >&2
    else sudo apt-get update -qq && sudo apt-get install -y -qq coinor-cbc >&2; fi
fi
if [ ! -d "$here/node_modules/highs" ]; then
    echo "run.sh: installing the npm package highs into bench/peers/node_modules" >&2
    (cd "$here" && npm install --no-audit --no-fund --silent >&2)
fi

if [ $# -gt 0 ]; then
    scenes=("$@")
else
    mapfile -t scenes < <(awk -F'\t' -v max="$MAX_CANDIDATES" 'NR > 1 && $5 + 0 <= max { print $5 "\t" $1 }' \
        "$root/tests/data/scenes/README.tsv" | sort -n | cut -f2 | sed "s|^|$root/tests/data/scenes/|")
    [ -n "${SCENES:-}" ] && scenes=("${scenes[@]:0:$SCENES}")
fi

now() { date +%s.%N; }
# A peer that overruns its own limit (CBC's -sec is not checked inside a long
# root LP) is killed HARD seconds after its start and counted as "fail".
HARD=${HARD:-$((T + (T > 120 ? T / 2 : 60)))}
results="$OUT/results.tsv"
: > "$results"
for scene in "${scenes[@]}"; do
    name=$(basename "$scene" .geojson)
    d="$OUT/$name"
    mkdir -p "$d"
    echo "run.sh: $name: exporting the model" >&2
    "$SCANPLAN" plan "$scene" ${PLAN_FLAGS:-} --quiet --export-mps "$d/model.mps" --export-lp "$d/model.lp"
    W=$(sed -n 's/^\* objective: .*W = \([0-9.e+]*\)$/\1/p' "$d/model.mps")
    header=$(sed -n 's/^\* candidates: \([0-9]*\), fixed: \([0-9]*\),.*/\1 \2/p' "$d/model.mps")
    read -r candidates fixed <<<"$header"

    echo "run.sh: $name: scanplan plan --method onestep (T=$T s)" >&2
    "$SCANPLAN" plan "$scene" ${PLAN_FLAGS:-} --method onestep --time-limit "$T" --json --quiet > "$d/onestep.json" || true

    echo "run.sh: $name: scanplan solve model.mps" >&2
    "$SCANPLAN" solve "$d/model.mps" --time-limit "$T" --json --quiet > "$d/solve.json" || true

    echo "run.sh: $name: cbc (1 thread)" >&2
    t0=$(now)
    timeout -k 5 "$HARD" cbc "$d/model.mps" -sec "$T" -threads 1 -solve -solu "$d/cbc.sol" > "$d/cbc.log" 2>&1 || true
    t1=$(now)
    echo "$t0 $t1" | awk '{ printf "%.3f\n", $2 - $1 }' > "$d/cbc.seconds"
    "$SCANPLAN" plan "$scene" ${PLAN_FLAGS:-} --quiet --json --import-solution "$d/cbc.sol" > "$d/cbc.plan.json" 2> "$d/cbc.import.err" || true

    echo "run.sh: $name: HiGHS (npm highs, 1 thread)" >&2
    timeout -k 5 "$HARD" node "$here/highs_solve.mjs" "$d/model.lp" "$T" "$d/highs.sol" > "$d/highs.json" 2> "$d/highs.err" || true
    "$SCANPLAN" plan "$scene" ${PLAN_FLAGS:-} --quiet --json --import-solution "$d/highs.sol" > "$d/highs.plan.json" 2> "$d/highs.import.err" || true

    printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$candidates" "$fixed" "$W" "$d" >> "$results"
done

python3 - "$results" <<'PY'
import json, math, os, sys

def load(path):
    try:
        with open(path) as f:
            return json.loads(f.read().strip().splitlines()[-1])
    except Exception:
        return None

def decode(obj, W, fixed):
    if obj is None or W is None:
        return None, None
    k = math.floor(obj / W + 1e-6)
    return fixed + k, obj - W * k

def cell(sec, proven, sp, tour):
    s = "-" if sec is None else f"{sec:.1f}"
    return f"{s:>7} {proven:>5} {'-' if sp is None else sp:>4} {'-' if tour is None else f'{tour:.2f}':>9}"

rows = []
for line in open(sys.argv[1]):
    name, cand, fixed, W, d = line.rstrip("\n").split("\t")
    fixed, W = int(fixed), float(W)
    res = {}
    j = load(os.path.join(d, "onestep.json"))
    if j:
        ok = j.get("standpoints", 0) > 0
        res["onestep"] = (j.get("time_s"), "yes" if j.get("optimal") else "gap",
                          j.get("standpoints") if ok else None, j.get("tour_length") if ok else None)
    j = load(os.path.join(d, "solve.json"))
    if j:
        sp, tour = decode(j.get("objective"), W, fixed)
        res["solve"] = (j.get("time_s"), "yes" if j.get("status") == "optimal" else "gap", sp, tour)
    try:
        first = open(os.path.join(d, "cbc.sol")).readline()
        obj = float(first.split("objective value")[1]) if "objective value" in first else None
        if "infeasible" in first.lower() or "no integer" in first.lower():
            obj = None
        sp, tour = decode(obj, W, fixed)
        res["cbc"] = (float(open(os.path.join(d, "cbc.seconds")).read()), "yes" if first.startswith("Optimal") else "gap", sp, tour)
    except Exception:
        res["cbc"] = (None, "fail", None, None)
    j = load(os.path.join(d, "highs.json"))
    if j:
        sp, tour = decode(j.get("objective"), W, fixed)
        res["highs"] = (j.get("seconds"), "yes" if j.get("optimal") else "gap", sp, tour)
    else:
        res["highs"] = (None, "fail", None, None)
    checked = {}
    for peer in ("cbc", "highs"):
        p = load(os.path.join(d, f"{peer}.plan.json"))
        checked[peer] = "ok" if p and p.get("standpoints", 0) > 0 else "no"
    rows.append((name, cand, res, checked))

solvers = [("onestep", "scanplan OneStep"), ("solve", "scanplan solve MPS"), ("cbc", "CBC 1 thread"), ("highs", "HiGHS (npm)")]
print("per solver: seconds, proven (yes/gap), standpoints, tour length [m]; ratio = peer seconds / OneStep seconds;")
print("checked = the peer's solution read back by plan --import-solution and verified")
print(f"{'scene':<15} {'cand':>5} | " + " | ".join(f"{t:^28}" for _, t in solvers) + " | ratios solve/cbc/highs | checked cbc/highs")
for name, cand, res, checked in rows:
    base = res.get("onestep", (None,))[0]
    cells = [cell(*res.get(k, (None, "fail", None, None))) for k, _ in solvers]
    ratios = []
    for k in ("solve", "cbc", "highs"):
        t = res.get(k, (None,))[0]
        ratios.append("-" if not t or not base else f"{t / base:.2f}")
    print(f"{name:<15} {cand:>5} | " + " | ".join(cells) + " | " + "/".join(ratios) + " | " + "/".join(checked[p] for p in ("cbc", "highs")))
PY
