"""Speed of this tree against a baseline revision, measured in one run (A/B, interleaved).

Usage (from the repository root)::

    python benchmarks/ab.py                   # against the last release tag, or HEAD~1
    python benchmarks/ab.py --baseline 317b15b --rounds 5

The baseline revision is checked out into a temporary git worktree; each workload is then
timed in fresh interpreters that import either tree (``PYTHONPATH``), alternating baseline
and this tree for `rounds` rounds, one BLAS thread, best of several repetitions within
each interpreter. Printed: per workload the median over rounds of each side, their ratio
(this tree / baseline: > 1 is slower) and the spread of the ratio over the rounds (the
noise), and whether the values of both trees are equal bit for bit. Used to show that a
refactoring kept the speed (issue 27).
"""

import argparse
import itertools
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402

#: name -> (setup, statement, value): timed as ``statement`` after ``setup``; ``value`` an
#: expression whose float bytes are compared between the trees.
WORKLOADS = {
    "h2_rms, one design (lean route)": (
        "p = {'e': 0.046, 'c': 1317.0, 'p': 0.015}",
        "isd.h2_rms('series', p)", "isd.h2_rms('series', p).as_array()"),
    "h2_rms, one design of ints (resolve)": (
        "p = {'e': 0.046, 'c': 1317, 'p': 0.015}",
        "isd.h2_rms('series', p)", "isd.h2_rms('series', p).as_array()"),
    "h2_rms, batch of 10^4 (pipeline)": (
        "rng = np.random.default_rng(0); n = 10**4\n"
        "p = {'e': rng.uniform(0, .1, n), 'c': rng.uniform(1, 4000, n), "
        "'p': rng.uniform(.005, .03, n)}",
        "isd.h2_rms('series', p)", "isd.h2_rms('series', p).as_array()"),
    "h2_rms, batch of 10^5, parallel layout": (
        "rng = np.random.default_rng(1); n = 10**5\n"
        "p = {'e': rng.uniform(0, .1, n), 'c': rng.uniform(1, 4000, n), "
        "'p': rng.uniform(.005, .03, n)}",
        "isd.h2_rms('parallel', p)", "isd.h2_rms('parallel', p).as_array()"),
    "h2_rms, method='control'": (
        "p = {'e': 0.046, 'c': 1317.0, 'p': 0.015}",
        "isd.h2_rms('series', p, method='control')",
        "isd.h2_rms('series', p, method='control').as_array()"),
    "half car, one design": (
        "car = isd.HalfCar('series', 'parallel')",
        "isd.h2_rms(car, {'c': 1200.0})", "isd.h2_rms(car, {'c': 1200.0}).as_array()"),
    "half car, batch of 10^4 (eigenbasis)": (
        "car = isd.HalfCar('series', 'series'); rng = np.random.default_rng(3); n = 10**4\n"
        "p = {'c': rng.uniform(500, 4000, n), 'b': rng.uniform(50, 800, n)}",
        "isd.h2_rms(car, p, workers=1)", "isd.h2_rms(car, p, workers=1).as_array()"),
    "full car, one design": (
        "car = isd.FullCar('series', 'passive')",
        "isd.h2_rms(car, {'c': 1200.0})", "isd.h2_rms(car, {'c': 1200.0}).as_array()"),
    "full car, batch of 10^3 (eigenbasis)": (
        "car = isd.FullCar('series', 'series'); rng = np.random.default_rng(4); n = 10**3\n"
        "p = {'c': rng.uniform(500, 4000, n), 'b': rng.uniform(50, 800, n)}",
        "isd.h2_rms(car, p, workers=1)", "isd.h2_rms(car, p, workers=1).as_array()"),
    "UnifiedObjective, 1,000 designs": (
        "J = isd.UnifiedObjective('series'); rng = np.random.default_rng(2)\n"
        "X = np.column_stack([rng.uniform(0, .1, 1000), rng.uniform(1, 4000, 1000), "
        "rng.uniform(.005, .03, 1000)])",
        "J(X)", "J(X)"),
    "sweep, 100 x 100 grid": (
        "e = np.linspace(0, .1, 100); pp = np.linspace(.005, .03, 100)",
        "isd.sweep('series', {'c': 1317.0}, e=e, p=pp)",
        "np.asarray(isd.sweep('series', {'c': 1317.0}, e=e, p=pp)['body_acceleration'])"),
    "frequency_peaks": (
        "p = {'e': 0.046, 'c': 1317.0, 'p': 0.015}",
        "isd.frequency_peaks('series', p)",
        "[(q.low.gain, q.high.gain) for q in isd.frequency_peaks('series', p).values()]"),
}

_CHILD = r"""
import os, sys, time, json
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np
import isd_control as isd
setup, stmt, value = json.loads(sys.argv[1])
ns = {"isd": isd, "np": np}
exec(setup, ns)
code = compile(stmt, "<workload>", "eval")
eval(code, ns)
times = []
total = 0.0
while total < 1.0 or len(times) < 5:
    t0 = time.perf_counter(); eval(code, ns); dt = time.perf_counter() - t0
    times.append(dt); total += dt
    if len(times) >= 20000:
        break
v = np.ascontiguousarray(np.asarray(eval(value, ns), dtype=float))
print(json.dumps({"best": min(times), "where": isd.__file__, "value": v.tobytes().hex()}))
"""


def worktree(rev):
    """Check `rev` out into a temporary git worktree; its path (remove it with ``git worktree
    remove --force``)."""
    path = tempfile.mkdtemp(prefix="isd-baseline-")
    subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", "-f", path, rev],
                   check=True, capture_output=True)
    return path


def _run(tree, workload):
    env = dict(os.environ, PYTHONPATH=tree, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(workload)], env=env,
                         capture_output=True, text=True, check=True, cwd=tempfile.gettempdir())
    res = json.loads(out.stdout)
    if not res["where"].startswith(tree):
        raise SystemExit(f"the child imported {res['where']}, not {tree}")
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="HEAD~1", help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    ap.add_argument("--quick", action="store_true", help="the first workload only (a smoke run)")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the table into section 'ab' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, "ab"):
        _compare(args.baseline, args.rounds,
                 dict(itertools.islice(WORKLOADS.items(), 1 if args.quick else None)))


def _compare(baseline, rounds, workloads):
    base = worktree(baseline)
    try:
        rev = subprocess.run(["git", "-C", base, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        print(f"baseline {baseline} ({rev}) against this tree; {rounds} rounds, "
              "each side in fresh interpreters, alternating; one BLAS thread\n")
        print("| workload | baseline | this tree | ratio | ratio spread | values |")
        print("|---|---:|---:|---:|---:|---|")
        for name, workload in workloads.items():
            a, b, ratios, same = [], [], [], True
            for _ in range(rounds):
                ra, rb = _run(base, workload), _run(ROOT, workload)
                a.append(ra["best"])
                b.append(rb["best"])
                ratios.append(rb["best"] / ra["best"])
                same &= ra["value"] == rb["value"]
            spread = max(ratios) - min(ratios)
            print(f"| {name} | {statistics.median(a) * 1e6:,.1f} us | "
                  f"{statistics.median(b) * 1e6:,.1f} us | {statistics.median(ratios):.3f} | "
                  f"{spread:.3f} | {'identical' if same else 'DIFFER'} |", flush=True)
    finally:
        subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", base],
                       capture_output=True)


if __name__ == "__main__":
    main()
