"""Speed of the batched H2 evaluation against python-control, measured in one run.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/run.py            # full table, about a minute
    python benchmarks/run.py --quick    # small sizes, a smoke run

Every time is per parameter set, on one core (BLAS threads pinned to 1),
best of several repetitions. Baselines, measured in the same run:

* ``tf-algebra``: python-control transfer-function algebra + ``minreal`` +
  three ``control.norm`` calls (benchmarks/baselines.py), the way one would do
  it with python-control alone;
* ``control path``: ``h2_rms(..., method="control")``, this package's
  python-control state space and ``control.lyap`` (slycot);
* ``general route``: the batched fast path without the compiled evaluator (the array
  route of version 0.2.0, ``baselines.general_route_rms``), for the batch rows; the
  designs whose values differ (those float64 cannot vouch for: the general route takes them
  to the exact route, the fast path first to the wider float) are counted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import platform
import sys
import time
import tracemalloc

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd  # noqa: E402
from baselines import general_route_rms, tf_algebra_rms  # noqa: E402


def _params(n, seed=0):
    rng = np.random.default_rng(seed)
    # the paper's bounds: e in [0, 0.1] m, c in (0, 4000] N s/m, p in [0.005, 0.03] m
    p = {"e": rng.uniform(0.0, 0.1, n), "c": 4000.0 * (1.0 - rng.random(n)),
         "p": rng.uniform(0.005, 0.03, n)}
    if n == 1:
        p = {k: float(v[0]) for k, v in p.items()}
    return p


def _best_time(fn, min_total=0.3, min_reps=3, max_reps=10000):
    fn()                                   # warm up
    times = []
    total = 0.0
    while (total < min_total or len(times) < min_reps) and len(times) < max_reps:
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        times.append(dt)
        total += dt
    return min(times)


def _peak_memory(fn):
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def run(sizes, n_baseline):
    rows = []
    one = _params(1)
    b = isd.inertance(one["e"], one["p"])
    t_tf = _best_time(lambda: tf_algebra_rms(one["c"], b), min_total=0.5, max_reps=n_baseline)
    t_ctrl = _best_time(lambda: isd.h2_rms("series", one, method="control"), min_total=0.5)
    ref = isd.h2_rms("series", one).as_array()
    agree_tf = float(np.max(np.abs(np.array(tf_algebra_rms(one["c"], b)) / ref - 1)))
    agree_ctrl = float(np.max(np.abs(isd.h2_rms("series", one, method="control").as_array()
                                     / ref - 1)))
    for n in sizes:
        p = _params(n, seed=1)
        t = _best_time(lambda: isd.h2_rms("series", p), min_total=0.5 if n < 10**6 else 0.0,
                       min_reps=3 if n < 10**6 else 2) / n
        peak = _peak_memory(lambda: isd.h2_rms("series", p)) if n >= 10**4 else None
        row = {"batch": n, "fast_us": t * 1e6, "vs_tf_algebra": t_tf / t,
               "vs_control_path": t_ctrl / t, "general_us": None, "vs_general": None,
               "peak_MiB": None if peak is None else peak / 2**20}
        if n > 1:
            t_gen = _best_time(lambda: general_route_rms("series", p),
                               min_total=0.5 if n < 10**6 else 0.0,
                               min_reps=3 if n < 10**6 else 2) / n
            gen, fast = general_route_rms("series", p), isd.h2_rms("series", p).as_array()
            # equal bit for bit, except designs float64 cannot vouch for: the general route
            # takes them to the exact route, the fast path first to the wider float
            differ = int(np.sum(np.any(gen != fast, axis=-1)))
            row.update(general_us=t_gen * 1e6, vs_general=t_gen / t, general_differ=differ,
                       general_max_rel_diff=float(np.max(np.abs(fast / gen - 1))))
        rows.append(row)
    return {"machine": f"{platform.machine()}, {os.cpu_count()} cores, "
                       f"Python {platform.python_version()}, numpy {np.__version__}",
            "tf_algebra_us": t_tf * 1e6, "control_path_us": t_ctrl * 1e6,
            "tf_algebra_max_rel_diff": agree_tf, "control_path_max_rel_diff": agree_ctrl,
            "rows": rows}


def format_table(res):
    lines = [f"machine: {res['machine']}; series layout, one core",
             f"baseline tf-algebra (python-control TF algebra + control.norm): "
             f"{res['tf_algebra_us']:.0f} us per set (max rel. diff to fast: "
             f"{res['tf_algebra_max_rel_diff']:.1e})",
             f"control path (h2_rms method='control', control.lyap): "
             f"{res['control_path_us']:.0f} us per set (max rel. diff to fast: "
             f"{res['control_path_max_rel_diff']:.1e})",
             "",
             "| batch | fast path [us/set] | speed-up vs tf-algebra | speed-up vs control path "
             "| general route [us/set] | speed-up vs general route | peak memory [MiB] |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    for r in res["rows"]:
        peak = "" if r["peak_MiB"] is None else f"{r['peak_MiB']:.0f}"
        gen = ("", "") if r["general_us"] is None else (
            f"{r['general_us']:.3f}",
            f"{r['vs_general']:.2f}x" + ("" if not r["general_differ"] else
                                          f" ({r['general_differ']} designs differ, by at most "
                                          f"{r['general_max_rel_diff']:.0e})"))
        lines.append(f"| {r['batch']:,} | {r['fast_us']:.3f} | {r['vs_tf_algebra']:,.0f}x "
                     f"| {r['vs_control_path']:,.0f}x | {gen[0]} | {gen[1]} | {peak} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    ap.add_argument("--json", action="store_true", help="print JSON instead of a table")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the tables into section 'run' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, 'run'):
        sizes = [1, 100, 1000] if args.quick else [1, 100, 10**4, 10**6]
        res = run(sizes, n_baseline=3 if args.quick else 30)
        print(json.dumps(res, indent=2) if args.json else format_table(res))


if __name__ == "__main__":
    main()
