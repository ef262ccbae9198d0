"""The real-device simulation (RK4 over designs x replicates) beside the linear streaming
Monte Carlo, in one run: samples (designs x replicates x steps) per second.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/nonlinear.py
    python benchmarks/nonlinear.py --quick        # a smoke run

The baseline is the linear streaming Monte Carlo of the quarter car
(:func:`isd_control.monte_carlo_rms`: the exact Van Loan recursion filtered in compiled code),
at the same step and the same replicates; the nonlinear route steps a Python loop over time,
each step vectorized over the batch, so its rate grows with the batch. The series strut runs
its written-out model by name, and as a car object its node equations (the route of every
other strut network: the cost of the generality).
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
import isd_control as isd  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the table into section 'nonlinear' of this page")
    ap.add_argument("--quick", action="store_true", help="short records (a smoke run)")
    args = ap.parse_args(argv)
    dt, reps = 1e-3, 8
    duration = 4.0 if args.quick else 20.0      # (the linear route needs 5 time constants)
    with docs_tables.tee_into_docs(args.docs, "nonlinear"):
        steps = int(round(duration / dt)) + 1
        t0 = time.perf_counter()
        isd.monte_carlo_rms("series", duration=duration, dt=dt, n_replicates=reps, seed=0)
        t_lin = time.perf_counter() - t0
        rate_lin = reps * steps / t_lin
        print(f"steps of {dt:g} s, {duration:g} s records, {reps} replicates")
        print()
        print("| route | designs x replicates | samples per second | vs linear streaming |")
        print("|---|---:|---:|---:|")
        print(f"| linear streaming Monte Carlo (baseline) | 1 x {reps} | {rate_lin:.3g} | 1x |")
        network = isd.as_car("series")           # the same strut by its node equations
        for layout, n_designs, device, label in (
                ("series", 1, isd.Device(), "ideal device"),
                ("series", 1, isd.Device(friction=75.0), "friction 75 N"),
                ("series", 16, isd.Device(friction=75.0), "friction 75 N"),
                ("series", 16, isd.Device(backlash=5e-4, coupling=2e6, smoothing=1e-4),
                 "backlash 0.5 mm"),
                (network, 16, isd.Device(friction=75.0), "node equations, friction 75 N"),
                (network, 16, isd.Device(clutch_force=300.0, friction_velocity=1e-2),
                 "node equations, clutch 300 N (Newton)")):
            c = np.linspace(1000.0, 1600.0, n_designs)
            t0 = time.perf_counter()
            nl = 1.0 if args.quick else duration          # (the smoke run: short records)
            isd.nonlinear_monte_carlo(layout, {"c": c}, device, duration=nl, dt=dt,
                                      seed=0, n_replicates=reps, settle=0.0)
            wall = time.perf_counter() - t0
            rate = n_designs * reps * (int(round(nl / dt)) + 1) / wall
            print(f"| nonlinear RK4, {label} | {n_designs} x {reps} | {rate:.3g} | "
                  f"{rate / rate_lin:.2g}x |")


if __name__ == "__main__":
    main()
