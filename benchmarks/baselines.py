"""Baselines for the speed benchmarks (not part of the package).

``tf_algebra_rms`` is the way one computes the RMS values with python-control
alone: transfer-function algebra for the series layout, ``minreal`` and one
``control.norm`` call per output. It is the named baseline of the benchmarks.
``lyapunov_rms`` is this package's state space with ``control.lyap`` and nothing else;
``loop_monte_carlo`` is the Monte Carlo of version 0.1.0 (a Python loop keeping every
state), the baseline of the streaming simulation.
"""

import warnings

import control

import isd_control as isd

__all__ = ["tf_algebra_rms", "lyapunov_rms", "loop_monte_carlo"]


def tf_algebra_rms(c, b, ms=320.0, mu=45.0, k=22000.0, kt=190000.0, road=None):
    """Series-layout RMS values [m/s², m, N] by python-control transfer-function algebra."""
    road = road or isd.RoadModel()
    s = control.tf("s")
    Y = k / s + 1 / (1 / (b * s) + 1 / c)          # mechanical series of inerter and damper
    K = s * Y
    delta = ms * mu * s**4 + kt * ms * s**2 + K * ((ms + mu) * s**2 + kt)
    g_s = kt * K / delta
    g_u = kt * (ms * s**2 + K) / delta
    road_filter = control.tf([road.noise_gain], [1.0, road.pole])
    outputs = [s**2 * g_s * road_filter, (g_s - g_u) * road_filter, kt * (g_u - 1) * road_filter]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [control.norm(G.minreal(), 2) for G in outputs]


def lyapunov_rms(layout, params=None, road=None):
    """RMS values by the bare python-control route: this package's minimal state space and
    ``control.lyap``, without the cross-check that ``h2_rms(method="control")`` adds."""
    car = isd.as_car(layout)
    A, B, C, D = car.statespace_matrices(car.resolve(params, scalar=True), road)
    return isd.h2_variance_statespace(A, B, C, D) ** 0.5


def loop_monte_carlo(layout, params=None, road=None, duration=200.0, dt=0.01, *, seed=None,
                     n_replicates=20):
    """Monte Carlo RMS the way isd_control 0.1.0 did it (kept as the benchmark baseline):
    every state of every sample kept, the recursion a Python loop over time steps."""
    import numpy as np
    import scipy.linalg
    car = isd.as_car(layout)
    A, B, C, _ = car.statespace_matrices(car.resolve(params, scalar=True), road or isd.RoadModel())
    n_t = int(np.floor(duration / dt + 1e-9)) + 1
    n = A.shape[0]
    M = np.block([[-A, B @ B.T], [np.zeros((n, n)), A.T]])     # Van Loan (1978)
    E = scipy.linalg.expm(M * dt)
    Phi = E[n:, n:].T
    Qd = Phi @ E[:n, n:]

    def sqrt_psd(Q):
        lam, V = np.linalg.eigh(0.5 * (Q + Q.T))
        return V * np.sqrt(np.clip(lam, 0.0, None))

    L = sqrt_psd(Qd)
    L0 = sqrt_psd(control.lyap(A, B @ B.T))
    rng = np.random.default_rng(seed)
    n = A.shape[0]
    eps = rng.standard_normal((n_t, n_replicates, n))
    x = np.empty((n_t, n_replicates, n))
    x[0] = eps[0] @ L0.T
    noise = eps[1:] @ L.T
    PhiT = Phi.T
    for k in range(1, n_t):
        x[k] = x[k - 1] @ PhiT + noise[k - 1]
    y = x @ C.T
    return np.sqrt(np.mean(y ** 2, axis=(0, 1)))
