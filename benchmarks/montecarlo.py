"""Analytic H2 RMS against Monte Carlo simulation, side by side in one run.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/montecarlo.py            # full tables, about half a minute
    python benchmarks/montecarlo.py --quick    # a smoke run

For each layout (the paper's designs): the relative error and standard error
of the Monte Carlo RMS against the exact H2 value as the simulated time grows
(the standard error times √T stays constant: the 1/√T law), with the wall
time of each run; then the simulated time and wall time Monte Carlo needs for
a 1 % relative standard error on all three responses, against the time of
one H2 evaluation (scalar call) and of one evaluation within a batch of 10⁴.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd

LAYOUTS = ("passive", "series", "parallel")
N_REP = 20
DT = 0.01


def _timed(fn, reps=1):
    best = np.inf
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def _h2_times(layout):
    _, t1 = _timed(lambda: isd.h2_rms(layout), reps=200)
    p = {"c": np.full(10**4, float(dict(isd.get_layout(layout).defaults)["c"]))}
    _, tb = _timed(lambda: isd.h2_rms(layout, p), reps=5)
    return t1, tb / 10**4


def convergence(layout, totals):
    ref = isd.h2_rms(layout).as_array()
    rows = []
    for total in totals:
        mc, wall = _timed(lambda: isd.monte_carlo_rms(layout, duration=total / N_REP, dt=DT,
                                                      seed=1, n_replicates=N_REP))
        rel_err = np.abs(mc.as_array() / ref - 1)
        rel_se = mc.standard_error.as_array() / ref
        rows.append((total, rel_err, rel_se, rel_se * np.sqrt(total), wall))
    return rows


def to_one_percent(layout, pilot_total=400.0):
    ref = isd.h2_rms(layout).as_array()
    pilot = isd.monte_carlo_rms(layout, duration=pilot_total / N_REP, dt=DT, seed=2,
                                n_replicates=N_REP)
    worst = np.max(pilot.standard_error.as_array() / ref)
    need = pilot_total * (worst / 0.01) ** 2 * 1.1          # 1/sqrt(T) law, 10 % margin
    for _ in range(5):                                       # the pilot SE is itself noisy
        mc, wall = _timed(lambda: isd.monte_carlo_rms(layout, duration=need / N_REP, dt=DT,
                                                      seed=3, n_replicates=N_REP), reps=3)
        achieved = np.max(mc.standard_error.as_array() / ref)
        if achieved <= 0.01:
            break
        need *= (achieved / 0.01) ** 2 * 1.1
    return need, achieved, wall


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the tables into section 'montecarlo' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, 'montecarlo'):
        totals = [100.0, 400.0] if args.quick else [100.0, 400.0, 1600.0, 6400.0]
        isd.monte_carlo_rms("passive", duration=20.0, seed=0)        # warm up imports and caches
        print(f"Monte Carlo: {N_REP} independent replicates, dt = {DT} s, exact discretization\n")
        print("| layout | simulated time [s] | rel. error BA / SWS / DTL [%] | rel. SE [%] "
              "| SE x sqrt(T) (BA / SWS / DTL) | wall [s] |")
        print("|---|---:|---|---|---|---:|")
        for layout in LAYOUTS:
            for total, err, se, law, wall in convergence(layout, totals):
                print(f"| {layout} | {total:,.0f} | " + " / ".join(f"{100 * e:.2f}" for e in err)
                      + " | " + " / ".join(f"{100 * e:.2f}" for e in se) + " | "
                      + " / ".join(f"{x:.3f}" for x in law) + f" | {wall:.3f} |")
        print("\n| layout | MC time for 1 % SE: simulated [s] | wall [s] | achieved SE [%] "
              "| H2 scalar call [us] | speed-up | H2 in a 10^4 batch [us] | speed-up |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
        for layout in LAYOUTS:
            need, achieved, wall = to_one_percent(layout, 100.0 if args.quick else 400.0)
            t1, tb = _h2_times(layout)
            print(f"| {layout} | {need:,.0f} | {wall:.3f} | {100 * achieved:.2f} | {t1 * 1e6:.1f} "
                  f"| {wall / t1:,.0f}x | {tb * 1e6:.3f} | {wall / tb:,.0f}x |")


if __name__ == "__main__":
    main()
