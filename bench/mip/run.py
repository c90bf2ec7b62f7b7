"""bench/mip: scanplan's branch-and-cut against CBC 2.10 (one thread) on MIPLIB 3.

Per instance: wall seconds of `scanplan solve FILE --json --quiet --time-limit L`
and of `cbc FILE -sec L -threads 1 -solve -quit`, interleaved; both proven
objectives checked against tests/data/README.tsv.
"""
import glob
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import peers_common as pc  # noqa: E402


def cbc_solve(path, limit):
    sec, out, err, killed = pc.run_timed(["cbc", path, "-sec", f"{limit:g}", "-threads", "1", "-solve", "-quit"],
                                         limit * 1.5 + 30)
    if killed:
        return sec, "killed", None
    m = re.search(r"^Objective value:\s+(\S+)", out, re.M)
    obj = float(m.group(1)) if m else None
    if "Result - Optimal solution found" in out:
        return sec, "optimal", obj
    if "Result - Stopped on time" in out:
        return sec, "time_limit", obj
    if "infeasible" in out.lower():
        return sec, "infeasible", None
    return sec, "error", obj


def main():
    ap = pc.base_args(__doc__.splitlines()[0], 60)
    args = ap.parse_args()
    prog = pc.scanplan_program(args.scanplan)
    pc.ensure_tool("cbc", "coinor-cbc")
    known = pc.known_optima("miplib3/")
    files = args.instances or sorted(glob.glob(os.path.join(pc.DATA, "miplib3", "*.mps.gz")))
    instances = pc.instances_with_optima(files, known)
    # scanplan's nodes and root bound (of its last run per instance) go to two more columns, and to the log
    # as "#   KEY: scanplan-search nodes N root_bound R" lines, read back by --from-log.
    details = {}
    if args.from_log:
        pat = re.compile(r"^#   (\S+): scanplan-search nodes (\S+) root_bound (\S+)$")
        with open(args.from_log) as f:
            for line in f:
                m = pat.match(line.rstrip("\n"))
                if m:
                    details[os.path.join(pc.DATA, m.group(1))] = {"nodes": m.group(2), "root_bound": m.group(3)}

    def scanplan_side(i):
        r = pc.scanplan_solve(prog, i["path"], args.time_limit, details=details)
        j = details.get(i["path"], {})
        print(f"#   {i['key']}: scanplan-search nodes {j.get('nodes', '-')} root_bound {fmt_bound(j.get('root_bound'))}",
              file=sys.stderr, flush=True)
        return r

    def detail(name):
        return lambda i: str(details.get(i["path"], {}).get(name, "-"))

    sides = [("scanplan", scanplan_side), ("cbc", lambda i: cbc_solve(i["path"], args.time_limit))]
    extra = [("scanplan nodes", detail("nodes")), ("scanplan root bound", lambda i: fmt_bound(details.get(i["path"], {}).get("root_bound")))]
    return pc.run_benchmark("bench/mip: scanplan solve (branch-and-cut) vs CBC 2.10 (cbc FILE -sec L -threads 1 -solve)",
                            instances, known, sides, args, extra_cols=extra)


def fmt_bound(v):
    """A root bound as the table prints it: 10 significant digits, '-' when absent."""
    if v is None or v == "-":
        return "-"
    return f"{float(v):.10g}"


if __name__ == "__main__":
    sys.exit(main())
