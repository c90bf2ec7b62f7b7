"""Shared pieces of bench/lp, bench/mip and bench/tsp (python3 standard library only).

Each benchmark times scanplan and one peer on the same instances in the same
run, interleaved (scanplan, peer, scanplan, peer, ... for --repeat N rounds),
checks both answers against the known optimum of tests/data/README.tsv and
prints one row per instance, the ratio scanplan/peer and geometric means.
"""
import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")


def known_optima(prefix):
    """file -> (value, unit) for README.tsv rows starting with prefix.

    Same reading as tests/support/known_answers.hpp: a C comment is dropped
    (greenbea, pilot), a figure in parentheses wins ("568.101 (568.1007)").
    unit is one unit in the last written decimal place (0 for integers):
    miplib3.cat writes some optima cut to that place (rgn 82.1999 for 82.19999...),
    so a match is |got - value| <= max(1e-6 * max(1, |value|), unit).
    """
    out = {}
    with open(os.path.join(DATA, "README.tsv")) as f:
        header = f.readline().rstrip("\n").split("\t")
        col = header.index("known_optimal")
        for line in f:
            fields = line.rstrip("\n").split("\t")
            if len(fields) <= col or not fields[0].startswith(prefix):
                continue
            v = re.sub(r"/\*.*?\*/", "", fields[col]).strip()
            m = re.search(r"\(([^)]*)\)", v)
            if m:
                v = m.group(1).strip()
            value = float(v)
            mant = v.lower().split("e")[0]
            unit = 0.0
            if "." in mant:
                decimals = len(mant.split(".")[1])
                exp = int(v.lower().split("e")[1]) if "e" in v.lower() else 0
                unit = 10.0 ** (exp - decimals) if decimals - exp > 0 else 0.0
            out[fields[0]] = (value, unit)
    return out


def matches(got, known):
    value, unit = known
    return got is not None and abs(got - value) <= max(1e-6 * max(1.0, abs(value)), unit)


def ensure_tool(program, package):
    """Installs the Debian package of a missing peer with apt-get (as root or via sudo)."""
    if shutil.which(program):
        return
    print(f"installing {package} (apt-get) for {program}", file=sys.stderr)
    prefix = [] if os.geteuid() == 0 else ["sudo"]
    subprocess.run(prefix + ["apt-get", "update", "-qq"], check=True)
    subprocess.run(prefix + ["apt-get", "install", "-y", "-qq", package], check=True)
    if not shutil.which(program):
        sys.exit(f"{program} still missing after installing {package}")


def scanplan_program(path):
    prog = path or os.environ.get("SCANPLAN") or os.path.join(ROOT, "build", "bin", "scanplan")
    if not (os.path.isfile(prog) and os.access(prog, os.X_OK)):
        sys.exit(f"no scanplan program at {prog} (build the target scanplan_cli, or pass --scanplan)")
    return prog


def run_timed(cmd, hard_limit, cwd=None):
    """Runs cmd, returns (wall seconds, stdout, stderr, killed). A run past hard_limit is killed."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=hard_limit, cwd=cwd)
        return time.perf_counter() - t0, p.stdout, p.stderr, False
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        return time.perf_counter() - t0, out, err, True


def base_args(description, default_limit):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--time-limit", type=float, default=default_limit,
                    help=f"seconds per solve, for both sides (default {default_limit:g})")
    ap.add_argument("--repeat", type=int, default=1, help="rounds per instance, interleaved; medians are reported")
    ap.add_argument("--scanplan", help="the scanplan program (default $SCANPLAN or build/bin/scanplan)")
    ap.add_argument("--tsv", help="also write the rows to this TSV file")
    ap.add_argument("--from-log", metavar="LOG",
                    help="run nothing: print the table again from the stderr log of an earlier run")
    ap.add_argument("instances", nargs="*", help="instance files (default: the whole set, see bench/README.md)")
    return ap


class Result:
    """One side's rounds on one instance."""

    def __init__(self):
        self.seconds, self.status, self.objective = [], [], []

    def add(self, seconds, status, objective):
        self.seconds.append(seconds)
        self.status.append(status)
        self.objective.append(objective)

    def median(self):
        return statistics.median(self.seconds)

    def solved(self, known, limit=None):
        """Every round optimal with the known optimum, and within the wall-clock limit.

        CBC's and CLP's -sec count CPU seconds, scanplan's --time-limit wall seconds:
        on a loaded machine a peer may go on past L wall seconds and still finish.
        Both sides are held to the same wall limit here (5 % and 1 s of slack for
        process start and file reading); such a late finish is listed as "late".
        """
        return all(s == "optimal" and matches(o, known) and (limit is None or t <= 1.05 * limit + 1.0)
                   for s, o, t in zip(self.status, self.objective, self.seconds))

    def late(self, known, limit):
        return self.solved(known) and not self.solved(known, limit)

    def wrong(self, known):
        """Some round claims optimal with another value: an error, printed loudly."""
        return any(s == "optimal" and not matches(o, known) for s, o in zip(self.status, self.objective))

    def label(self):
        st = sorted(set(self.status))
        return st[0] if len(st) == 1 else "/".join(st)

    def obj(self):
        o = [x for x in self.objective if x is not None]
        return o[-1] if o else None


def fmt_obj(v):
    return "-" if v is None else f"{v:.10g}"


def geomean(values):
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else float("nan")


def run_benchmark(title, instances, known, sides, args, extra_cols=None, notes=()):
    """sides: [(name, fn(instance) -> (seconds, status, objective))], scanplan first.

    Runs the rounds interleaved, prints the table and returns the exit code
    (1 when some side claims an optimum other than the known one).
    """
    limit = args.time_limit
    rows = []
    print(f"# {title}", flush=True)
    if getattr(args, "from_log", None):
        print(f"# re-tabulated from {args.from_log} (the runs' date and machine: see that run), time limit {limit:g} s")
    else:
        print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.uname().nodename}, {os.cpu_count()} cpus, "
              f"time limit {limit:g} s per solve, {args.repeat} round(s) interleaved, medians of wall seconds", flush=True)
    logged = {}
    if getattr(args, "from_log", None):
        pat = re.compile(r"^#   (\S+): (\S+) (\S+) (\S+) ([0-9.]+) s$")
        with open(args.from_log) as f:
            for line in f:
                m = pat.match(line.rstrip("\n"))
                if m:
                    key, name, status, obj, sec = m.groups()
                    logged.setdefault((key, name), []).append(
                        (float(sec), status, None if obj == "-" else float(obj)))
        instances = [i for i in instances if all((i["key"], n) in logged for n, _ in sides)]
    for inst in instances:
        key = inst["key"]
        res = [Result() for _ in sides]
        if logged:
            for (name, _), r in zip(sides, res):
                for sec, status, obj in logged[(key, name)]:
                    r.add(sec, status, obj)
            rows.append((inst, res))
            continue
        for _ in range(args.repeat):
            for (name, fn), r in zip(sides, res):
                sec, status, obj = fn(inst)
                r.add(sec, status, obj)
                print(f"#   {key}: {name} {status} {fmt_obj(obj)} {sec:.2f} s", file=sys.stderr, flush=True)
        rows.append((inst, res))

    k = [known[inst["key"]] for inst, _ in rows]
    names = [n for n, _ in sides]
    cols = ["instance", "known"]
    for n in names:
        cols += [f"{n} s", f"{n} status", f"{n} objective"]
    cols += [f"{names[0]}/{names[1]}"]
    extra_cols = extra_cols or []
    cols += [c for c, _ in extra_cols]
    table = [cols]
    both, at_limit, unsolved, wrong = [], [], [], []
    for (inst, res), kn in zip(rows, k):
        line = [inst["key"].split("/")[-1], fmt_obj(kn[0])]
        for r in res:
            label = r.label()
            if r.wrong(kn):
                label = "WRONG"
            elif r.late(kn, limit):
                label = "late"
            line += [f"{r.median():.2f}", label, fmt_obj(r.obj())]
        a, b = res[0], res[1]
        for n, r in zip(names, res):
            if r.wrong(kn):
                wrong.append(f"{inst['key']}: {n} claims optimal {fmt_obj(r.obj())}, known {fmt_obj(kn[0])}")
        if a.solved(kn, limit) and b.solved(kn, limit):
            ratio = a.median() / b.median()
            both.append(ratio)
            at_limit.append(ratio)
            line.append(f"{ratio:.2f}")
        else:
            sa = a.median() if a.solved(kn, limit) else limit
            sb = b.median() if b.solved(kn, limit) else limit
            at_limit.append(max(sa, 1e-3) / max(sb, 1e-3))
            line.append("-")
            def state(r):
                if r.solved(kn, limit):
                    return "solved"
                what = "WRONG optimum" if r.wrong(kn) else \
                    "optimal only past the wall limit (late)" if r.late(kn, limit) else r.label()
                return f"{what} after {r.median():.1f} s"
            unsolved.append(f"{inst['key']}: " + ", ".join(f"{n} {state(r)}" for n, r in zip(names, res)))
        line += [fn(inst) for _, fn in extra_cols]
        table.append(line)

    widths = [max(len(str(row[c])) for row in table) for c in range(len(cols))]
    for i, row in enumerate(table):
        print("| " + " | ".join(str(v).rjust(w) if i and j else str(v).ljust(w) for j, (v, w) in enumerate(zip(row, widths))) + " |")
        if i == 0:
            print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    print()
    print(f"geometric mean of {names[0]}/{names[1]} over the {len(both)} instances both solved to the known optimum: "
          f"{geomean(both):.2f}")
    print(f"geometric mean over all {len(at_limit)} instances, an unsolved side counted at the limit "
          f"({limit:g} s; a bound, not a measurement): {geomean(at_limit):.2f}")
    if unsolved:
        print(f"not solved to the known optimum within {limit:g} s by both (left out of the first mean):")
        for u in unsolved:
            print(f"  {u}")
    for n in notes:
        print(n)
    if wrong:
        print("!!! WRONG OPTIMUM (a solver claims optimal with another value than the known optimum):")
        for w in wrong:
            print(f"!!!   {w}")
    if args.tsv:
        with open(args.tsv, "w") as f:
            for row in table:
                f.write("\t".join(map(str, row)) + "\n")
    return 1 if wrong else 0


def scanplan_solve(prog, path, limit, command="solve", details=None):
    """Wall seconds of `scanplan solve FILE --json --quiet --time-limit L`, its status and objective.
    With `details` (a dict), its JSON object is also stored there under path."""
    cmd = [prog, command, path, "--json", "--quiet", "--time-limit", f"{limit:g}"]
    sec, out, err, killed = run_timed(cmd, limit * 1.5 + 30)
    if killed:
        return sec, "killed", None
    try:
        import json
        j = json.loads(out.strip().splitlines()[-1])
    except Exception:
        return sec, "error", None
    if details is not None:
        details[path] = j
    obj = j.get("objective") if command == "solve" else j.get("length")
    return sec, j.get("status", "error"), obj


def instances_with_optima(files, known):
    """The benchmark's instances: each file with its key in tests/data/README.tsv; exits on a file without a known optimum."""
    instances = []
    for f in files:
        key = os.path.relpath(os.path.abspath(f), DATA)
        if key not in known:
            sys.exit(f"{f}: no known optimum in tests/data/README.tsv")
        instances.append({"key": key, "path": os.path.abspath(f)})
    return instances
