"""The cost of each rung of the ladder, against the passive car's H2 value, in one run.

Usage (from the repository root)::

    python benchmarks/active.py [--quick] [--docs docs/performance.md]

Each rung's computation for the paper's car and road (eq. (11)), timed in one process:
the passive car's `h2_rms` (one design: the named baseline, the best of many calls), the
active designs with given weights (one LQR or LQG design and its closed-loop evaluation),
the full-state design with its weights searched, the preview design, the clipped
semi-active damper by simulation, the positive-real bound of degree 1 and the atlas of up
to three elements. The ratio is each time over the baseline's.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd  # noqa: E402

W3 = {"body_acceleration": 1.0, "suspension_working_space": 1.0, "dynamic_tire_load": 1.0}


def _best(fn, repeat):
    """The least time of `repeat` calls [s] (the machine's noise is one-sided)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats, short simulations")
    ap.add_argument("--docs", metavar="PATH", help="also write the table into section 'ladder' "
                    "of this page")
    args = ap.parse_args(argv)
    rep = 2 if args.quick else 5
    sim = {"duration": 10.0, "n_replicates": 2} if args.quick else {}
    isd.active_suspension("passive", weights=W3)            # imports and first calls
    base = _best(lambda: isd.h2_rms("passive", {"c": 1000.0}), 50 if args.quick else 500)
    work = [
        ("active, full state (given weights)", "LQR + closed-loop Lyapunov",
         lambda: isd.active_suspension("passive", weights=W3), rep),
        ("active, output feedback (given weights)", "Kalman + LQR + closed-loop Lyapunov",
         lambda: isd.active_suspension("passive", weights=W3, feedback="output"), rep),
        ("active, 0.2 s preview (given weights)", "LQR on delay chains + exact-delay Lyapunov",
         lambda: isd.active_suspension("passive", weights=W3, preview=0.2), rep),
        ("active, full state (weights searched)", "Nelder-Mead over the LQ weights, 4 starts",
         lambda: isd.active_suspension("passive"), 1),
        ("clipped semi-active (given weights)", "RK4 simulation, nonlinear_monte_carlo",
         lambda: isd.semi_active_suspension(weights=W3, **sim), 1),
        ("positive-real bound, degree 1", "differential evolution + 32 local starts",
         lambda: isd.optimize_positive_real(degree=1, **({"maxiter": 20, "starts": 2}
                                                         if args.quick else {})), 1),
        ("atlas, <= 3 elements", "every structure optimized and certified",
         lambda: isd.atlas(2 if args.quick else 3), 1),
    ]
    with docs_tables.tee_into_docs(args.docs, "ladder"):
        print("| rung | route | time [s] | time / passive h2_rms |")
        print("|---|---|---:|---:|")
        print(f"| passive car, h2_rms (baseline) | the compiled closed form | {base:.2e} | 1 |")
        for name, route, fn, n in work:
            t = _best(fn, n)
            print(f"| {name} | {route} | {t:.3g} | {t / base:.3g} |")
        print()
        print("Each row's time is the least of its repeats in this run; the baseline is one "
              "design of the passive car's exact RMS values.")


if __name__ == "__main__":
    main()
