"""The half car's exact delayed-road H2 against the frequency-integral route, in one run.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/halfcar.py

Per design: `h2_rms(HalfCar(...))` (one Lyapunov solution and one matrix exponential,
the delay exact) one by one and over a batch of designs (a loop: the half car has no
vectorized route yet), against the baseline of the same eight RMS values by adaptive
quadrature of |G_f + G_r e^{-jωτ}|² (plain part plus QUADPACK Fourier integrals), the
agreement reported beside the times.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import time

import numpy as np
from scipy.integrate import quad

import isd_control as isd
from isd_control.halfcar import HALF_CAR_OUTPUTS, half_car_polynomials


def integral_rms(car, params, road):
    body, front, rear = car.resolve(params)
    tau = (body["lf"] + body["lr"]) / road.v
    den, nf, nr = half_car_polynomials(car, body, front, rear, road)
    out = []
    for k in range(len(HALF_CAR_OUTPUTS)):
        def parts(w, k=k):
            s = 1j * w
            d = np.polyval(den, s)
            gf, gr = np.polyval(nf[k], s) / d, np.polyval(nr[k], s) / d
            return abs(gf) ** 2 + abs(gr) ** 2, gf * np.conj(gr)
        edges = [0.0, 1.0, 5.0, 20.0, 60.0, 200.0, 2000.0, 2e4, np.inf]
        plain = sum(quad(lambda w: parts(w)[0], a, b, limit=400, epsabs=0, epsrel=1e-12)[0]
                    for a, b in zip(edges, edges[1:]))
        cos = quad(lambda w: parts(w)[1].real, 0, np.inf, weight="cos", wvar=tau, limlst=200)[0]
        sin = quad(lambda w: parts(w)[1].imag, 0, np.inf, weight="sin", wvar=tau, limlst=200)[0]
        out.append(np.sqrt((plain + 2 * (cos - sin)) / np.pi))
    return np.array(out)


def main():
    road = isd.RoadModel()
    car = isd.HalfCar("series", "series")
    isd.h2_rms(car)
    n = 200
    t0 = time.perf_counter()
    for _ in range(n):
        exact = isd.h2_rms(car).as_array()
    t_exact = (time.perf_counter() - t0) / n
    rng = np.random.default_rng(0)
    designs = [{"front_c": float(c), "rear_c": float(r)} for c, r in rng.uniform(500, 3000, (100, 2))]
    t0 = time.perf_counter()
    for p in designs:
        isd.h2_rms(car, p)
    t_batch = (time.perf_counter() - t0) / len(designs)
    t0 = time.perf_counter()
    ref = integral_rms(car, None, road)
    t_int = time.perf_counter() - t0
    print("| route | per design | speed-up vs integral | max rel. diff to integral |")
    print("|---|---:|---:|---:|")
    diff = float(np.max(np.abs(exact / ref - 1)))
    print(f"| exact, one design | {t_exact * 1e3:.2f} ms | {t_int / t_exact:.0f}x | {diff:.1e} |")
    print(f"| exact, 100 designs (loop) | {t_batch * 1e3:.2f} ms | {t_int / t_batch:.0f}x | |")
    print(f"| frequency integral (baseline) | {t_int * 1e3:.0f} ms | 1x | |")


if __name__ == "__main__":
    main()
