"""Baselines for the speed benchmarks (not part of the package).

``tf_algebra_rms`` is the way one computes the RMS values with python-control
alone: transfer-function algebra for the series layout, ``minreal`` and one
``control.norm`` call per output. It is the named baseline of the benchmarks.
``lyapunov_rms`` is this package's state space with ``control.lyap`` and nothing else;
``loop_monte_carlo`` is the Monte Carlo of version 0.1.0 (a Python loop keeping every
state), the baseline of the streaming simulation. ``half_car_integral_rms`` is the half
car's frequency-integral route (the delay by QUADPACK's Fourier integrals), the baseline
of the exact delayed-road H2 (and its independent check in tests/test_halfcar.py).
``general_route_rms`` is the batched fast path as it was before the compiled evaluator
(version 0.2.0 of this package): every value broadcast to an array, the model polynomials
formed and Åström's recursion run by the general tuple code, each value vouched for by
``variances_checked`` (exact route where it cannot), the baseline of the batch rows.
"""

import warnings

import control

import isd_control as isd
from isd_control.numerics.recursion import variances_checked

__all__ = ["tf_algebra_rms", "lyapunov_rms", "loop_monte_carlo", "general_route_rms"]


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


def general_route_rms(layout, params, road=None):
    """RMS values (n, 3) of a batch on the general array route, without the compiled evaluator."""
    import numpy as np
    car = isd.as_car(layout)
    road = road or isd.RoadModel()
    values = car.resolve(params)
    n = max(int(np.size(v)) for v in values.values())
    flat = {k: np.broadcast_to(v, (n,)) for k, v in values.items()}
    den, nums = car.polynomials(flat, road)
    var, suspect = variances_checked(den, nums)
    var = np.stack([np.broadcast_to(v, (n,)) for v in var], axis=-1).copy()
    for j in np.flatnonzero(np.broadcast_to(suspect, (n,))):
        one = {k: float(v[j]) for k, v in flat.items()}
        var[j] = isd.h2_rms(car, one, road, method="exact").as_array() ** 2
    return np.sqrt(var)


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


def half_car_integral_rms(car, params=None, road=None):
    """The half car's eight RMS values by (1/π) ∫ |G_f + G_r e^{-jωτ}|² dω.

    Split as |G_f|² + |G_r|² (plain adaptive quadrature) plus 2 Re(G_f conj(G_r) e^{jωτ})
    = 2 [Re P cos ωτ - Im P sin ωτ], by QUADPACK's Fourier integrals on [0, ∞): the delay
    exact, no rational approximation.
    """
    import numpy as np
    from scipy.integrate import quad
    from isd_control.models.halfcar import HALF_CAR_OUTPUTS, half_car_polynomials
    road = road if road is not None else isd.RoadModel()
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
