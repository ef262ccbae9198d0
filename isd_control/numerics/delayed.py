"""Vehicles whose road inputs are one road delayed: exact H2, gains and Monte Carlo.

A vehicle with several road inputs (``Vehicle.road_inputs``; the
half car's rear wheel follows the front on the same track, z_rr(t) = z_rf(t - τ)) is
driven by one shaping-filter road q/(s + a) of unit white noise w, each input j delayed by
τ_j. An output is y = Σ_j g_j * w(t - τ_j); realized on one state matrix A driven by e1
(the controllable form of every numerator over the one denominator), its stationary
variance is exactly

    Var y = Σ_j c_j X c_jᵀ + 2 Σ_{j<l} c_j e^{A(τ_l - τ_j)} X c_lᵀ,   A X + X Aᵀ + e1 e1ᵀ = 0,

one Lyapunov solution and one matrix exponential per pair of delays: no rational
approximation of the delay. The white-velocity road (``cutoff=0``, a = 0) is not
stationary: refused.
"""

import dataclasses
from dataclasses import dataclass
import warnings

import numpy as np

from ..errors import (AccuracyWarning, ParameterError, ParameterTypeError, UnsupportedError,
                      check_batch, check_choice, check_count, check_finite, check_mapping,
                      check_memory, check_number, check_seed)
from ..models.comfort import weighting_coefficients
from ..models.realization import simo_statespace
from ..models.vehicle import Output, Vehicle, process_realizations, statespace
from .mc_stats import two_sided_p
from .streaming import Simulation, check_samples, stream_outputs
from .workers import map_chunks, resolve_workers

__all__ = ["delayed_h2", "delayed_variances", "vouched_variances", "delayed_frequency_response",
           "vehicle_modes", "statespace_variances", "eig_variances",
           "EIG_COND_MAX", "EIG_ROUNDING_MAX", "ROUNDING_LIMIT", "strut_element_variances", "flat_batch", "half_car_h2",
           "half_car_monte_carlo", "VehicleMonteCarlo", "delayed_monte_carlo", "delayed_simulation"]


def delayed_variances(den, nums, delays, lyap, names=None):
    """Var of Σ_j g_j w(t - τ_j) per output, by one Lyapunov solution and e^{A(τ_l - τ_j)}.

    Parameters
    ----------
    den : ndarray
        The common denominator (highest power first).
    nums : list of list of ndarray
        Per road input, each output's numerator.
    delays : sequence of float
        τ_j [s], nondecreasing.
    lyap : callable
        ``lyap(A, Q)`` -> X with A X + X Aᵀ + Q = 0.
    names : list of str, optional
        The outputs' names (for a warning).

    Returns
    -------
    ndarray
        One variance per output; ``inf`` where unstable; vouched for by
        :func:`vouched_variances`.
    """
    var = vouched_variances([_realized(den, nums)], delays, lyap,
                            names or [f"output {i}" for i in range(len(nums[0]))])
    return var


def _realized(den, nums):
    """One realization (A, B, Cs) of the outputs per road input over `den`."""
    n = len(den)
    k = len(nums[0])
    rows = [np.concatenate([np.zeros(max(0, n - len(x))), x]) for part in nums for x in part]
    A, B, C, D = simo_statespace(den, rows)
    if np.any(D != 0):
        raise ParameterError("road", None, "an output is not strictly proper: its variance "
                             "under white noise is unbounded")
    return A, B, [C[j * k:(j + 1) * k] for j in range(len(nums))]


def vouched_variances(parts, delays, lyap, names):
    """The variances of independent realizations' outputs added, each vouched for: float64
    (:func:`statespace_variances`, balanced) where its rounding check holds, else the same
    realizations in high precision (:func:`~isd_control.numerics.exact.statespace_variances_exact`).

    The accuracy rule of every vehicle: vouched by a rounding check, else recomputed on a
    wider route, else the value with an :class:`~isd_control.AccuracyWarning` (never a raise,
    never NaN).

    Parameters
    ----------
    parts : list of tuple
        ``(A, B, Cs)`` for every row, or ``(A, B, Cs, rows)`` for the rows it gives.
    delays : sequence of float
        τ_j [s] of the output matrices Cs.
    lyap : callable
        The float64 Lyapunov solver.
    names : list of str
        The rows' names (for the warning).

    Returns
    -------
    ndarray
        One variance per row, >= 0; ``inf`` where unstable.
    """
    var, scale, level = (np.zeros(len(names)) for _ in range(3))
    for part in parts:
        rows_of = list(part[3]) if len(part) > 3 else slice(None)
        v, c, lv = statespace_variances(*part[:3], delays, lyap, with_scale=True)
        var[rows_of] += v
        scale[rows_of] += c
        level[rows_of] += lv
    bad, bound = _unvouched(var, scale, level)
    if not bad.size and not np.all(np.isfinite(var)) and any(_marginal(part[0]) for part in parts):
        # float64 puts a mode on or past the imaginary axis by less than its rounding's
        # reach: an undamped mode (c = 0), or a lightly damped one float64 cannot resolve
        # (a pitch of 2e8 rad/s beside wheel hops at 65 rad/s: Re λ = +2e-8). Unbounded is
        # the answer float64 can give; said so, not silently (the 40-digit eigenvalues that
        # would tell cost seconds a design)
        warnings.warn("a mode lies on the imaginary axis to float64's precision (|Re λ| <= "
                      "1e-6 of the largest |λ|): the variance is reported unbounded (inf); it "
                      "is, if the mode is undamped, else a very lightly damped mode float64 "
                      "cannot resolve (a stiff element beside slow ones)", AccuracyWarning,
                      stacklevel=4)
        return np.maximum(var, 0.0)
    if bad.size:
        from .exact import statespace_variances_exact
        try:
            wide = np.zeros(len(names))
            for part in parts:
                rows_of = list(part[3]) if len(part) > 3 else slice(None)
                wide[rows_of] += statespace_variances_exact(*part[:3], delays)
        except ZeroDivisionError:        # a defective A: no eigenbasis even in high precision
            wide = None
        if wide is not None and np.all(wide[np.isfinite(var)] >= 0) and not np.any(np.isnan(wide)):
            return wide
        i = bad[np.argmax(bound[bad])]
        warnings.warn(f"{names[i]}'s terms cancel by a factor {scale[i] / abs(var[i]):.2g}: "
                      f"its rounding in float64 may reach {bound[i]:.1g} of its value "
                      f"(> {ROUNDING_LIMIT:g}) and the high-precision route could not solve it "
                      "(a defective state matrix); the float64 value is returned", AccuracyWarning,
                      stacklevel=4)
    return np.maximum(var, 0.0)


def statespace_variances(A, B, Cs, delays, lyap, *, with_scale=False):
    """Var of Σ_j C_j x(t - τ_j) per output row, x' = A x + B w for unit white noise w.

    Parameters
    ----------
    A, B : ndarray
        The realization (B one column per noise, all independent).
    Cs : list of ndarray
        One output matrix per delay (the same rows: one output each).
    delays : sequence of float
        τ_j [s].
    lyap : callable
        ``lyap(A, Q)`` -> X with A X + X Aᵀ + Q = 0.
    with_scale : bool
        Also return each row's scale Σ_j |C_j| |X| |C_j|ᵀ (the size of the terms whose
        sum the variance is: scale / variance is what rounding is amplified by) and its
        level Σ_j ‖C_j‖² ‖X‖ (the Lyapunov solution's rounding seen through the row: a
        variance below eps times it is a rounded zero); the variances then as computed
        (a rounded zero may be slightly negative).

    Returns
    -------
    var : ndarray
        One variance per row; ``inf`` where A is not stable.
    scale, level : ndarray
        With `with_scale`.
    """
    import scipy.linalg
    k = Cs[0].shape[0]
    if not np.all(np.linalg.eigvals(A).real < 0):
        return (np.full(k, np.inf),) * 3 if with_scale else np.full(k, np.inf)
    # balanced first (a diagonal similarity T, exact: powers of 2): the Lyapunov solution's
    # error follows the spread of A's entries, which a stiff element (a seat of 1e9 N/m on
    # a body of 1e3 kg) makes 1e12; balanced, the stiff seat's RMS agrees with the
    # frequency integral to 5e-8, unbalanced it was 4e-3 off
    _, (T, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    A = A * (1.0 / T)[:, None] * T[None, :]
    B = B / T[:, None]
    Cs = [C * T[None, :] for C in Cs]
    with warnings.catch_warnings(record=True) as caught:
        # scipy perturbs a Lyapunov equation with an eigenvalue pair summing to ~0 and says
        # so: such a solution is not vouched for (its scale made infinite below)
        warnings.simplefilter("always", RuntimeWarning)
        X = lyap(A, B @ B.T)
    perturbed = any(issubclass(w.category, RuntimeWarning) for w in caught)
    var = np.einsum("ij,jk,ik->i", Cs[0], X, Cs[0])
    for j in range(1, len(Cs)):
        var = var + np.einsum("ij,jk,ik->i", Cs[j], X, Cs[j])
    for j in range(len(Cs)):
        for m in range(j + 1, len(Cs)):
            E = scipy.linalg.expm(A * (delays[m] - delays[j]))
            var = var + 2 * np.einsum("ij,jk,ik->i", Cs[j], E @ X, Cs[m])
    if with_scale:
        # the terms' size, and the Lyapunov solution's own rounding level ‖C‖² ‖X‖
        absX, normX = np.abs(X), np.linalg.norm(X)       # Frobenius: >= the 2-norm, cheap
        scale = sum(np.einsum("ij,jk,ik->i", np.abs(C), absX, np.abs(C)) for C in Cs)
        return (var, np.full(k, np.inf) if perturbed else scale,
                sum(np.sum(C * C, axis=1) * normX for C in Cs))
    if perturbed:
        for w in caught:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return np.maximum(var, 0.0)


#: A batch design whose eigenvector matrix is worse conditioned than this (or whose filter
#: poles nearly coincide) goes to the exact route on its own: the eigenbasis route's error
#: grows with cond(V) times the rounding, and 1e6 keeps it under 1e-10 of the exact value.
EIG_COND_MAX = 1e6

#: The largest eigenvalue rounding the batched route accepts, relative to the eigenvalue's
#: distance from the imaginary axis (κ_i eps max|λ| / |Re λ_i|): beyond it a design goes to
#: the one-design route. Measured errors of the batch against that route are below 5e-3 of
#: this estimate (stiff struts of 1e8 to 1e10 N/m on the half and full car; random series
#: struts below 2e-4 of it), so below 5e-7 at the limit, inside :data:`ROUNDING_LIMIT`.
EIG_ROUNDING_MAX = 1e-4

#: The largest relative rounding error the float64 realization route accepts: an output whose
#: terms cancel so that 4 eps (scale / variance) exceeds it (a very stiff element: struts of
#: 1e10 N/m, say) is recomputed in high precision (:func:`vouched_variances`). (4 eps times
#: the cancellation: the error measured on a stiff seat, 5e-4 at a cancellation of 3.5e12.)
ROUNDING_LIMIT = 1e-6

#: Designs per chunk of the batched route: a few complex (n x n) arrays per design, kept
#: small enough for the processor's caches (larger chunks are memory-bound, not faster).
EIG_CHUNK = 128


def eig_variances(A, B, C, D, poles, processes, groups, tau, *, workers=1):
    """Var of a delayed-road vehicle's outputs for a batch of designs, in the eigenbasis.

    For each independent road process σ (a filter Σ_j r_j/(s - μ_j) of unit white noise,
    weights w at the road inputs) and each delay group g (the inputs τ_g behind), the car
    x' = A x + B r, y = C x + D r is driven by (B w_g) ρ(t - τ_g). With A = V Λ V⁻¹ the
    joint state (x_0, x_1, x_f) of the two groups' responses and the filter is block
    triangular, so its stationary covariance P and e^{Fτ} P come element by element:

        P_ff = -1/(μ_i + μ̄_j),  P_gf = -(G_g P_ff)/(λ_i + μ̄_j),
        P_gh = -(G_g P_hf + P_gf G_hᴴ)/(λ_i + λ̄_j),
        e^{Fτ}: e^{Λτ}, e^{Mτ} and G_g (e^{λ_i τ} - e^{μ_j τ})/(λ_i - μ_j)

    (G_g = V⁻¹ B w_g r), and Var y = Σ_σ [Σ_g y_g P y_gᴴ + 2 Re y_0 e^{Fτ}P y_1ᴴ] — the
    half car's delayed formula with the Lyapunov solution and the exponential from one
    eigendecomposition, vectorized over the batch.

    Parameters
    ----------
    A, B, C, D : ndarray
        (S, n, n), (S, n, inputs), (S, k, n), (S, k, inputs).
    poles : ndarray
        (S, m) the filters' poles (distinct).
    processes : list of (ndarray, ndarray)
        (S, m) residues and (inputs,) weights per process.
    groups : sequence of ndarray
        Two 0/1 masks over the inputs: undelayed, delayed by `tau`.
    tau : ndarray
        (S,) [s].
    workers : int
        Threads over the chunks of :data:`EIG_CHUNK` designs (:func:`.map_chunks`; the
        values are the same bit for bit for any number).

    Returns
    -------
    var : ndarray
        (S, k); inf where A is not stable.
    ok : ndarray of bool
        (S,): False where the eigenbasis is too ill-conditioned (or the filter's poles too
        close, or an eigenvalue's rounding too large against its damping:
        :data:`EIG_ROUNDING_MAX`); those rows are to be computed by the one-design route.
    """
    S = A.shape[0]
    poles = np.broadcast_to(poles, (S, np.shape(poles)[-1]))
    processes = [(np.broadcast_to(r, poles.shape), w) for r, w in processes]
    tau = np.broadcast_to(np.asarray(tau, dtype=float), (S,))
    var, ok = np.empty(C.shape[:2]), np.empty(S, bool)

    def chunk(a):                         # its own rows of var and ok: chunks never overlap
        b = slice(a, a + EIG_CHUNK)
        var[b], ok[b] = _eig_chunk(A[b], B[b], C[b], D[b], poles[b],
                                   [(r[b], w) for r, w in processes], groups, tau[b])

    map_chunks(chunk, range(0, S, EIG_CHUNK), workers)
    return var, ok


def _eig_chunk(A, B, C, D, poles, processes, groups, tau):
    n = A.shape[1]
    lam, V = np.linalg.eig(A)
    stable = np.all(lam.real < 0, axis=1)
    mu = poles.astype(complex)                          # (S, m): eig_variances broadcast it
    # the eigenvectors' norms ‖x_i‖ and the left ones' ‖y_i‖ (rows of V⁻¹), taken once:
    # cond(V) estimated by ‖V‖_F ‖V⁻¹‖_F (an upper bound, within a factor n of it)
    Vinv = np.linalg.inv(V)
    col, row = np.linalg.norm(V, axis=1), np.linalg.norm(Vinv, axis=2)
    ok = np.sqrt(np.sum(col * col, axis=1)) * np.sqrt(np.sum(row * row, axis=1)) <= EIG_COND_MAX
    # each eigenvalue's rounding, κ_i eps max|λ| (κ_i = ‖x_i‖ ‖y_i‖, its condition number),
    # against its distance |Re λ_i| from the axis that the variance's terms 1/(λ_i + λ̄_j)
    # divide by: a stiff element beside slow modes (struts of 1e10 N/m: 0.19, the batch then
    # 8e-4 off) goes to the one-design route
    kappa = col * row
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = np.max(kappa * np.max(np.abs(lam), axis=1)[:, None] / np.abs(lam.real), axis=1)
    ok &= np.finfo(float).eps * spread <= EIG_ROUNDING_MAX
    if mu.shape[1] > 1:
        gap = np.abs(mu[:, 0] - mu[:, 1])
        ok &= gap > 1e-6 * np.max(np.abs(mu), axis=1)
    if not ok.all():                      # those designs' values are not used: kept finite
        V = np.where(ok[:, None, None], V, np.eye(n))
        Vinv = np.where(ok[:, None, None], Vinv, np.eye(n))
    Ct = C @ V                                                      # (S, k, n)
    conj = np.conj
    Pff = -1.0 / (mu[:, :, None] + conj(mu)[:, None, :])          # (S, m, m)
    den_lf = lam[:, :, None] + conj(mu)[:, None, :]                 # (S, n, m)
    den_ll = lam[:, :, None] + conj(lam)[:, None, :]               # (S, n, n)
    el = np.exp(lam * tau[:, None])
    em = np.exp(mu * tau[:, None])
    z = (lam[:, :, None] - mu[:, None, :]) * tau[:, None, None]
    with np.errstate(all="ignore"):
        phi = np.where(np.abs(z) < 1e-8, 1 + z / 2, np.expm1(z) / np.where(z == 0, 1, z))
    dd = em[:, None, :] * tau[:, None, None] * phi                  # (e^{λτ}-e^{μτ})/(λ-μ)

    def outer(X, Y):                       # X Yᴴ for (S, n, m) factors (batched matmul)
        return X @ conj(Y).transpose(0, 2, 1)

    def form(X, Y, Z):                     # Σ_ij X_si Y_ij conj(Z)_sj per row of X and Z
        return np.sum((X @ Y) * conj(Z), axis=-1)

    var = np.zeros(C.shape[:2])
    left, right, left01, right01, fl, fr = [], [], [], [], [], []
    for residues, weights in processes:
        r = residues.astype(complex)
        G, d = [], []
        for mask in groups:
            w = weights * mask
            G.append((Vinv @ (B @ w)[:, :, None]) * r[:, None, :])          # (S, n, m)
            d.append((D @ w)[:, :, None] * r[:, None, :])           # (S, k, m)
        Pgf = [-(g @ Pff) / den_lf for g in G]
        # the n x n parts' numerators as factors: P00 + P11 = -(Σ X Yᴴ)/den_ll over
        # X = [G0, Pgf0, G1, Pgf1], Y = [Pgf0, G0, Pgf1, G1]; P01 likewise; every process's
        # factors side by side, so that one matmul and one division serve them all
        left += [G[0], Pgf[0], G[1], Pgf[1]]
        right += [Pgf[0], G[0], Pgf[1], G[1]]
        left01 += [G[0], Pgf[0]]
        right01 += [Pgf[1], G[1]]
        F0 = G[0] * dd
        fl.append(F0)
        fr.append(Pgf[1])
        # the terms with the filter's states: (n x m) and (m x m) factors only
        L0f = el[:, :, None] * Pgf[0] + F0 @ Pff
        Lff = em[:, :, None] * Pff
        mixed = (form(Ct, Pgf[0], d[0]) + form(Ct, Pgf[1], d[1]) + form(Ct, L0f, d[1])
                 + np.sum((d[0] @ conj(em[:, None, :] * Pgf[1]).transpose(0, 2, 1))
                          * conj(Ct), axis=-1))
        filt = (form(d[0], Pff, d[0]) + form(d[1], Pff, d[1]) + 2 * form(d[0], Lff, d[1]))
        var += (2 * mixed + filt).real
    cat = np.concatenate
    inv_ll = 1.0 / den_ll
    P = -outer(cat(left, axis=2), cat(right, axis=2)) * inv_ll             # Σ P00 + P11
    L01 = (-el[:, :, None] * inv_ll) * outer(cat(left01, axis=2), cat(right01, axis=2)) \
        + outer(cat(fl, axis=2), cat(fr, axis=2))                           # Σ L01
    Xtot = P + L01 + conj(np.swapaxes(L01, 1, 2))
    var += np.sum((Ct @ Xtot) * conj(Ct), axis=-1).real
    # the main quadratic form's cancellation: a design rounding may take beyond 1e-10
    # (4 eps times it, as ROUNDING_LIMIT's) goes to the exact route
    # (a rounded zero, below eps ‖C‖² ‖X‖_F, is no loss: roll on coherent tracks)
    eps = np.finfo(float).eps
    aCt = np.abs(Ct)
    scale = np.sum((aCt @ np.abs(Xtot)) * aCt, axis=-1)
    level = np.sum(aCt * aCt, axis=-1) * np.linalg.norm(Xtot, axis=(1, 2))[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ok &= np.all((np.abs(var) <= 64 * eps * level) | ~(4 * eps * scale > 1e-10 * var), axis=1)
    var = np.where(stable[:, None], np.maximum(var, 0.0), np.inf)
    return var, ok


def _lyap_scipy(A, Q):
    import scipy.linalg
    return scipy.linalg.solve_continuous_lyapunov(A, -Q)


def _lyap_control(A, Q):
    import control
    return control.lyap(A, Q)


def _weighted(den, nums, name):
    wn, wd = weighting_coefficients(name)
    return np.convolve(den, wd), [np.convolve(n, wn) for n in nums]


def _check_vehicle(car):
    if not isinstance(car, Vehicle) or car.closed_form:
        raise ParameterTypeError("car", car, "must be a vehicle with delayed road inputs "
                                 "(a HalfCar)")


def _stationary_road(car, road):
    road = car.road_model(road)
    if not road.pole > 0:
        raise ParameterError("road", road, f"the {car.kind} needs a stationary road (cutoff > 0): "
                             "the white-velocity road has no stationary variance with a delay")
    return road


def delayed_h2(car, params=None, road=None, *, method="fast", points=None, weighting=None,
               workers=None):
    """RMS responses of any vehicle whose road inputs are one road delayed, exactly: the
    route :func:`isd_control.h2_rms` sends every such
    :class:`~isd_control.models.vehicle.Vehicle` (the half and the full car) to.

    Parameters
    ----------
    car : Vehicle
        Not of closed form (:attr:`~isd_control.models.vehicle.Vehicle.closed_form`).
    params : mapping, optional
        Scalars, or arrays: a batch on the eigenbasis route (:func:`eig_variances`; each
        design it cannot vouch for on the one-design route).
    road : RoadModel or TwoTrackRoad, optional
        Default ISO 8608 class C at 20 m/s; needs ``cutoff > 0`` (a stationary road).
    method : {"fast", "control"}
        The Lyapunov solution by scipy (fast) or by python-control (``control.lyap``,
        slycot); the delay is exact in both (a matrix exponential). A design float64
        cannot vouch for is recomputed in high precision on either
        (:func:`vouched_variances`).
    points : mapping, optional
        Label -> x [m] ahead of the centre of mass (the full car: (x, y)): RMS vertical
        acceleration of those body points in the result's ``points``.
    weighting : {None, "iso"}
        ``"iso"``: the accelerations ISO 2631-1 weighted, exactly (the filter appended),
        each output by the vehicle's ``weighting_of`` (Wk vertical, We pitch and roll);
        working spaces and tire loads unchanged.
    workers : int, optional
        Threads for a batch on the eigenbasis route (its chunks side by side; the values
        the same bit for bit for any number); None: :func:`isd_control.get_workers`.

    Returns
    -------
    car.result_type
        A :class:`isd_control.HalfCarRMS` or :class:`isd_control.FullCarRMS`.

    Examples
    --------
    >>> import isd_control as isd
    >>> r = delayed_h2(isd.HalfCar("series", "series"))
    >>> round(r.delay, 4)
    0.13
    """
    _check_vehicle(car)
    check_choice("method", method, ("fast", "control", "exact"))
    if method == "exact":
        raise UnsupportedError("method", method, f"the {car.kind} has 'fast' (scipy) and "
                               "'control' (control.lyap); a design float64 cannot vouch for is "
                               "recomputed in high precision on either")
    if workers is not None:               # checked here; the default is looked up by a batch
        check_count("workers", workers, 1)
    road = _stationary_road(car, road)
    points = car.check_points(check_mapping("points", points))
    weighting = car.check_weighting(weighting)
    params = check_mapping("params", params)
    # a batch's memory before any work: each parameter, each output's variance and RMS
    check_batch(params, 8 * (len(params) + 2 * (len(car.outputs) + len(points))))
    # every value a real number or an array of them (a complex body mass, a ragged list: a
    # named error), and a batch of at least one design
    params = {k: check_finite(k, v) for k, v in params.items()}
    for k, v in params.items():
        if np.size(v) == 0:
            raise ParameterError(k, v, "is an empty array: a batch needs at least one design")
    outputs = car.outputs
    rows = car.row_outputs                # the model's responses (outputs = rows + combined)
    if any(np.ndim(v) for v in params.values()):
        # a batch: the eigenbasis route where the vehicle gives its road processes
        shape, flat = flat_batch(params)
        size = int(np.prod(shape))
        one = lambda i: delayed_h2(car, {k: float(v[i]) for k, v in flat.items()}, road,  # noqa: E731
                                   method=method, points=points, weighting=weighting)
        var = _batched(car, flat, size, road, points, one, resolve_workers(workers)) \
            if (method, weighting) == ("fast", None) else None
        if var is None:                   # every design on the exact route, one by one
            var = np.array([_row_variances(car, one(i), points) for i in range(size)])
        rms = np.sqrt(car.combine(var))
        k = len(outputs)
        arr = rms[:, :k].reshape(shape + (k,))
        pts = {lab: rms[:, k + j].reshape(shape) for j, lab in enumerate(points)}
        tau = car.road_delays(car.resolve({key: v[0] for key, v in flat.items()}), road.v)[-1]
        return car.result_type(*[arr[..., i] for i in range(k)], points=pts, delay=float(tau),
                               method=method, weighting=weighting)
    resolved = car.resolve(params)
    delays = car.road_delays(resolved, road.v)
    lyap = _lyap_scipy if method == "fast" else _lyap_control
    names = list(rows) + [f"point {p}" for p in points]
    realized = car.noise_realizations(resolved, road, points=points, weighting=weighting)
    if realized is not None:
        # independent road processes, each realized with its delays: the variances add
        parts, delays = realized            # (A, B, Cs) for every row, or (A, B, Cs, rows)
        var = vouched_variances(parts, delays, lyap, names)
    elif weighting is None:
        den, nums = car.model(resolved, road, points=points)
        var = delayed_variances(den, nums, delays, lyap, names)
    else:
        # one realization per weighting: its poles join only the outputs it weighs
        den, nums = car.model(resolved, road, points=points)
        var = np.empty(len(names))
        groups = {}
        for i, name in enumerate(names):
            groups.setdefault(car.weighting_of(name), []).append(i)
        for w, idx in groups.items():
            parts = [[part[i] for i in idx] for part in nums]
            if w is not None:
                weighted = [_weighted(den, part, w) for part in parts]
                d, parts = weighted[0][0], [x[1] for x in weighted]
            else:
                d = den
            var[idx] = delayed_variances(d, parts, delays, lyap, [names[i] for i in idx])
    rms = np.sqrt(car.combine(var))
    k = len(outputs)
    return car.result_type(*[float(x) for x in rms[:k]],
                           points={lab: float(v) for lab, v in zip(points, rms[k:])},
                           delay=float(delays[-1]), method=method, weighting=weighting)


def flat_batch(params):
    """A batch of parameters broadcast together and flattened.

    Parameters
    ----------
    params : mapping
        Scalars or arrays that broadcast.

    Returns
    -------
    shape : tuple
        The batch's shape (``()`` for scalars).
    flat : dict
        Each parameter as a 1-D float array of ``prod(shape)`` designs.

    Examples
    --------
    >>> shape, flat = flat_batch({"c": [1000.0, 2000.0], "k": 3e4})
    >>> shape, flat["k"].tolist()
    ((2,), [30000.0, 30000.0])
    """
    try:
        shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    except ValueError:
        raise ParameterError("params", {k: np.shape(v) for k, v in params.items()},
                             "arrays do not broadcast together") from None
    return shape, {k: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1)
                   for k, v in params.items()}


def _marginal(A):
    """Whether A's eigenvalues that float64 puts on or right of the imaginary axis are there
    within rounding of the largest (|Re λ| <= 1e-6 max |λ|): possibly stable."""
    lam = np.linalg.eigvals(A)
    top = np.max(np.abs(lam)) if lam.size else 0.0
    right = lam[lam.real >= 0]
    return right.size > 0 and bool(np.all(right.real <= 1e-6 * top))


def _unvouched(var, scale, level):
    """The rows whose rounding may exceed :data:`ROUNDING_LIMIT` of their value (4 eps
    scale / var: the cancellation of its terms), and each row's bound.

    An output below the Lyapunov solution's rounding (|var| <= 64 eps level) is a rounded
    zero (roll on coherent tracks of a car symmetric left to right): vouched, as computed; a
    variance negative beyond that is not (a nearly undamped mode)."""
    eps = np.finfo(float).eps
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = 4 * eps * scale / np.abs(var)
    zero = np.abs(var) <= 64 * eps * level
    return np.flatnonzero(np.isfinite(var) & ~zero & ((bound > ROUNDING_LIMIT) | (var < 0))), bound


def _row_variances(car, rms, points):
    """The variances of the row outputs and the points of an RMS record."""
    return np.array([getattr(rms, o) ** 2 for o in car.row_outputs]
                    + [rms.points[p] ** 2 for p in points])


def _batched(car, flat, size, road, points, one, workers):
    """Variances of the row outputs and points of a batch of designs by the eigenbasis route
    (:func:`eig_variances`), or None where the vehicle has no road processes to give (its
    own route then, one by one). A design the eigenbasis cannot vouch for, or whose strut
    loses a degree, is computed by `one` (the exact route for that design)."""
    from ..models.vehicle import statespace_batch
    resolved = car.resolve(flat, scalar=False)
    processes = car.noise_processes(resolved, road)
    if processes is None:
        return None
    mirror = car.mirror_parts(resolved, road, points)
    if mirror is not None:
        # a car symmetric left to right: each road process on its own half (smaller
        # eigenproblems), the variances of the independent processes added
        parts, poles, groups, tau = mirror
        var, ok, good = 0.0, np.ones(size, bool), np.ones(size, bool)
        for desc, procs in parts:
            A, B, C, D, ok1 = statespace_batch(desc, size)
            v, g = eig_variances(A, B, C, D, poles, procs, groups, tau, workers=workers)
            var, ok, good = var + v, ok & ok1, good & g
    else:
        A, B, C, D, ok = statespace_batch(car.assembly(*resolved, points), size)
        poles, procs, groups, tau = processes
        var, good = eig_variances(A, B, C, D, poles, procs, groups, tau, workers=workers)
    for i in np.flatnonzero(~(ok & good)):
        var[i] = _row_variances(car, one(i), points)
    return var


def half_car_h2(car, params=None, road=None, *, method="fast", points=None, weighting=None,
                workers=None):
    """Deprecated: :func:`isd_control.h2_rms` takes every vehicle (with the same keywords,
    ``points=`` included).

    Parameters
    ----------
    car : HalfCar or FullCar
    params : mapping, optional
    road : RoadModel or TwoTrackRoad, optional
    method : {"fast", "control"}
    points : mapping, optional
    weighting : {None, "iso"}
    workers : int, optional
        As ``delayed_h2``'s.

    Returns
    -------
    HalfCarRMS or FullCarRMS

    Examples
    --------
    >>> import isd_control as isd
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     r = half_car_h2(isd.HalfCar("series", "series"), points={"driver": 0.3})
    >>> round(r.delay, 4), sorted(r.points)
    (0.13, ['driver'])
    """
    warnings.warn("half_car_h2 is deprecated: h2_rms takes every vehicle", DeprecationWarning,
                  stacklevel=2)
    return delayed_h2(car, params, road, method=method, points=points, weighting=weighting,
                      workers=workers)


def delayed_frequency_response(car, params, omega, *, v=20.0, tracks=None, weighting=None):
    """Complex responses of a delayed-road vehicle's outputs per unit road displacement (the
    route of :func:`isd_control.frequency_response` for the half and the full car): the
    realization at jω, each road input weighted and delayed by e^{-jωτ}, exact at every ω.

    Parameters
    ----------
    car : Vehicle
        With delayed road inputs.
    params : mapping
        Scalars (one design).
    omega : ndarray
        [rad/s].
    v : float
        Speed [m/s] (sets τ).
    tracks : {None, "common", "difference", "left"}
        The full car's tracks (:meth:`isd_control.FullCar.frequency_inputs`; None:
        ``"common"``); the half car: None.
    weighting : {None, "iso"}
        Each output's ISO 2631-1 weighting (:meth:`~isd_control.HalfCar.weighting_of`)
        applied exactly, W(jω) times the response.

    Returns
    -------
    response : dict
        Row output -> complex response (per unit road displacement).
    combined : dict
        Combined output (the seat's a_v) -> its gain, the root sum of its rows' squared
        gains, weighted.
    tau : float
        The delay of the last road input [s].
    """
    _check_vehicle(car)
    resolved = car.resolve(params)
    delays = car.road_delays(resolved, check_number("v", v, low=0.0, unit="m/s"))
    s = 1j * np.asarray(omega, dtype=float)
    realized = car.frequency_inputs(resolved, tracks)
    rows = car.row_outputs
    if realized is not None:
        (A, B, C, D), weights = realized
        H = C[:len(rows)] @ np.linalg.solve(s[:, None, None] * np.eye(len(A)) - A, B) + D[:len(rows)]
        u = weights * np.exp(-np.outer(s, delays))              # (ω, inputs)
        response = dict(zip(rows, np.einsum("fki,fi->kf", H, u)))
    else:
        den, nums = car.model(resolved)
        d = np.polyval(den, s)
        factors = [np.ones_like(s) if tau == 0 else np.exp(-s * tau) for tau in delays]
        response = {name: sum(np.polyval(part[k], s) * f for part, f in zip(nums, factors)) / d
                    for k, name in enumerate(rows)}
    if weighting is not None:
        for name in rows:
            w = car.weighting_of(name)
            if w is not None:
                wn, wd = weighting_coefficients(w)
                response[name] = response[name] * (np.polyval(wn, s) / np.polyval(wd, s))
    combined = {name: np.sqrt(sum((f * np.abs(response[k])) ** 2 for k, f in parts))
                for name, parts in car.combined_outputs.items()}
    return response, combined, float(delays[-1])


def vehicle_modes(car, params, *, v=20.0, tracks=None):
    """The modal frequencies of a delayed-road vehicle, and its undamped modes with the
    outputs that see them.

    Parameters
    ----------
    car : Vehicle
        With delayed road inputs.
    params : mapping
        Scalars (one design).
    v : float
        Speed [m/s] (the delays, for the undamped modes' residues).
    tracks : {None, "common", "difference", "left"}
        The full car's road pattern.

    Returns
    -------
    frequencies : ndarray
        Sorted |λ|/2π [Hz] of the oscillatory modes (Im λ > 0) of the physical realization.
    marginal : list of (float, set)
        Per mode on the imaginary axis: its frequency [Hz] and the outputs whose response has
        a pole there (a residue above 1e-8 of the output's scale): their gain is unbounded.

    Examples
    --------
    >>> import isd_control as isd
    >>> fn, marginal = vehicle_modes(isd.HalfCar("passive", "passive"), {})
    >>> fn.size, marginal                            # heave, pitch, two wheel hops
    (4, [])
    """
    _check_vehicle(car)
    resolved = car.resolve(params)
    delays = car.road_delays(resolved, check_number("v", v, low=0.0, unit="m/s"))
    realized = car.frequency_inputs(resolved, tracks)
    if realized is None:
        realized = (statespace(car.assembly(*resolved)), np.ones(len(car.road_inputs)))
    (A, B, C, _), weights = realized
    lam, V = np.linalg.eig(A)
    scale = max(float(np.max(np.abs(lam))), 1e-300) if lam.size else 1.0
    osc = lam[lam.imag > 1e-9 * scale]
    freqs = np.sort(np.abs(osc)) / (2 * np.pi)
    marginal = []
    on_axis = np.flatnonzero((np.abs(lam.real) <= 1e-9 * np.maximum(np.abs(lam), 1e-12 * scale))
                             & (lam.imag > 1e-9 * scale))
    if on_axis.size:
        W = np.linalg.inv(V)
        rows = car.row_outputs
        for i in on_axis:
            u = weights * np.exp(-1j * lam[i].imag * np.asarray(delays))
            residue = np.abs((C[:len(rows)] @ V[:, i]) * (W[i] @ B @ u))
            size = np.abs(C[:len(rows)]) @ np.abs(V[:, i]) * (np.abs(W[i]) @ np.abs(B) @ np.abs(u))
            seen = {name for name, r, z in zip(rows, residue, size) if r > 1e-8 * max(z, 1e-300)}
            seen |= {name for name, parts in car.combined_outputs.items()
                     if any(k in seen for k, _ in parts)}
            marginal.append((float(lam[i].imag / (2 * np.pi)), seen))
    return freqs, marginal


@dataclass(frozen=True)
class VehicleMonteCarlo:
    """Monte Carlo RMS estimates of a half or full car, with standard errors
    (:func:`isd_control.monte_carlo_rms`'s result for a vehicle with delayed road inputs).

    Attributes
    ----------
    rms : HalfCarRMS
        The estimates.
    standard_error : dict
        Output -> standard error (same units), from the spread of the replicates.
    duration, dt : float
        [s]; dt divides the delay τ exactly.
    n_replicates : int
        Independent replicates behind each standard error.

    Examples
    --------
    >>> import isd_control as isd
    >>> mc = isd.monte_carlo_rms(isd.HalfCar("passive", "passive"), duration=20.0, seed=1,
    ...                          n_replicates=4)
    >>> sorted(mc.standard_error)[:1]
    ['front_body_acceleration']
    """

    rms: object
    standard_error: dict
    duration: float
    dt: float
    n_replicates: int = 20

    def z_scores(self, reference):
        """(estimate - reference) / standard error per output, against a :class:`HalfCarRMS`."""
        return {k: (getattr(self.rms, k) - getattr(reference, k)) / self.standard_error[k]
                for k in self.standard_error}

    def p_values(self, reference):
        """The two-sided probability of each z-score if the simulation is unbiased
        (Student's t with ``n_replicates - 1`` degrees of freedom; the outputs share one
        road, so they are correlated)."""
        return {k: two_sided_p(z, self.n_replicates) for k, z in self.z_scores(reference).items()}


def delayed_monte_carlo(car, params=None, road=None, duration=200.0, *, steps_per_delay=130,
                        seed=None, n_replicates=20):
    """Exact random-road simulation of the half car (or the full car), the rear road the
    front one delayed (the route of :func:`isd_control.monte_carlo_rms` for them).

    The model of ``delayed_h2`` realized once, driven by the front road's noise; the
    rear wheel sees the same realization τ later, so every output is y(t) = C_f x(t) +
    C_r x(t - τ), sampled at dt = τ / `steps_per_delay` (exact at the samples: the Van Loan
    recursion of :func:`isd_control.numerics.streaming.stream_outputs`). A vehicle with
    independent road processes (:class:`isd_control.FullCar` on its two tracks) has each
    simulated so, on its own child generator of `seed`, and the mean squares added (the
    processes are independent: the variances add).

    Parameters
    ----------
    car : HalfCar or FullCar
    params : mapping, optional
    road : RoadModel or TwoTrackRoad, optional
    duration : float
        Per replicate [s].
    steps_per_delay : int
        Samples per delay τ.
    seed : int, optional
    n_replicates : int

    Returns
    -------
    VehicleMonteCarlo

    Examples
    --------
    >>> import isd_control as isd
    >>> mc = delayed_monte_carlo(isd.HalfCar("series", "series"), duration=30.0, seed=2,
    ...                          n_replicates=5)
    >>> round(mc.dt * 130, 6) == round(mc.rms.delay, 6)      # dt divides the delay
    True
    """
    _check_vehicle(car)
    road = _stationary_road(car, road)
    m = check_count("steps_per_delay", steps_per_delay, 1, 10**6)
    reps = check_count("n_replicates", n_replicates, 2)
    seed = check_seed("seed", seed)
    resolved = car.resolve(params)
    duration = check_number("duration", duration, low=0.0, unit="s")
    realized = car.noise_realizations(resolved, road)
    if realized is None:
        if len(car.road_inputs) != 2:
            raise ParameterError("car", car, "the delayed Monte Carlo takes two road inputs")
        tau = car.road_delays(resolved, road.v)[1]
        den, (nf, nr) = car.model(resolved, road)
        n = len(den)
        rows = [np.concatenate([np.zeros(max(0, n - len(x))), x]) for x in nf + nr]
        A, B, C, D = simo_statespace(den, rows)
        parts = [(A, B, C)]
    else:
        # one realization per independent road process, its front and rear output rows
        # stacked; each driven by its own noise (child generators of the seed)
        ps, delays = realized
        tau = delays[1]
        parts = [(A, B, np.concatenate(Cs)) for A, B, Cs in ps]
    dt = tau / m
    check_samples(duration, dt, reps * len(parts))
    n_t = int(duration / dt) + 1 + m
    k = len(car.row_outputs)
    seeds = [seed] if len(parts) == 1 else np.random.default_rng(seed).spawn(len(parts))
    ms_rep = sum(_delayed_mean_squares(A, B, C, k, m, dt, n_t, reps, sd)
                 for (A, B, C), sd in zip(parts, seeds))
    ms_rep = car.combine(ms_rep, axis=0)     # a combined output's mean square per replicate
    est = np.sqrt(ms_rep.mean(axis=1))
    se = ms_rep.std(axis=1, ddof=1) / np.sqrt(reps) / (2 * est)
    rms = car.result_type(*[float(x) for x in est], delay=float(tau), method="monte carlo")
    return VehicleMonteCarlo(rms, dict(zip(car.outputs, map(float, se))), duration, dt,
                             reps)


def _delayed_mean_squares(A, B, C, k, m, dt, n_t, reps, seed):
    """Per output and replicate, the mean square of y(t) = C_f x(t) + C_r x(t - τ) (C's first
    k rows C_f, the next k C_r, τ = m dt) over the samples a full delay in."""
    sums = np.zeros((k, reps))
    prev = [np.empty((k, 0, reps))]          # the last m samples of the rear rows

    def accumulate(start, y):                # y: (2k, L, reps) at samples start .. start+L-1
        yf, yr = y[:k], y[k:]
        R = np.concatenate([prev[0], yr], axis=1)        # samples start - p .. start + L - 1
        p, L = prev[0].shape[1], y.shape[1]
        j0 = max(start, m)                               # a full delay behind the sample
        if j0 < start + L:
            lo = j0 - m - (start - p)
            sig = yf[:, j0 - start:] + R[:, lo:lo + (start + L - j0)]
            sums[...] += np.einsum("omr,omr->or", sig, sig)
        prev[0] = R[:, -m:]

    stream_outputs(A, B, C, dt, n_t, reps, seed, accumulate)
    return sums / (n_t - m)


def strut_element_variances(car, params=None, road=None):
    """Variances of every element's velocity and force in each strut of a delayed-road
    vehicle (the half and the full car), exactly.

    Each strut's element shares (:meth:`isd_control.Network.element_polynomials`: element
    velocity (a/D) V and force (f/D) V for the velocity V = s δ across the strut) act on
    its deflection δ; (a s)/D and (f s)/D are split into a polynomial part of degree <= 2
    (the rows of δ, δ' and δ'') and a strictly proper rest, realized over D and driven by
    δ, one copy per delay and road process, appended to the vehicle's realization; the
    variances of the independent processes add (:func:`statespace_variances`, balanced and
    checked for rounding like ``delayed_h2``).

    Parameters
    ----------
    car : Vehicle
        With delayed road inputs and struts (:class:`isd_control.HalfCar`,
        :class:`isd_control.FullCar`).
    params : mapping, optional
        Scalars (one design).
    road : RoadModel or TwoTrackRoad, optional

    Returns
    -------
    list of ndarray
        Per strut (in the order of ``car.struts``), shape (elements, 2): [:, 0] the velocity
        variance [m²/s²], [:, 1] the force variance [N²] (``strut.elements()`` order).

    Examples
    --------
    >>> import isd_control as isd
    >>> var = strut_element_variances(isd.HalfCar("series", "passive"))
    >>> [v.shape for v in var]                      # series: k, c, b; passive: k, c
    [(3, 2), (2, 2)]
    """
    _check_vehicle(car)
    road = _stationary_road(car, road)
    params = check_mapping("params", params)
    resolved = car.resolve(params)
    values = car.strut_values(car.known_parameters(params), True)
    desc = car.assembly(*resolved)
    k0 = len(desc.outputs)
    extra = []
    for i in range(len(car.struts)):      # each strut's δ, δ', δ'' (the first struts: the corners')
        g = desc.struts[i].attach
        extra += [Output("displacement", g), Output("velocity", g), Output("acceleration", g)]
    desc = dataclasses.replace(desc, outputs=desc.outputs + tuple(extra))
    poles, processes, groups, tau = car.noise_processes(resolved, road)
    parts = process_realizations(statespace(desc), poles, processes, groups)
    specs = []                            # per strut: (quotients (rows, 3), filter (A, B, C))
    names = []
    for i, (prefix, qc) in enumerate(car.struts):
        _, den, shares = qc.strut.element_polynomials(values[i])
        den = np.trim_zeros(np.asarray(den, dtype=float), "f")
        # V = s δ: the s cancels structurally against a root of D at 0 (a spring in parallel)
        times_s = not (den.size > 1 and den[-1] == 0)
        den = den if times_s else den[:-1]
        quot, rest = [], []
        for a_e, f_e in shares:
            for poly in (a_e, f_e):
                poly = np.asarray(poly, dtype=float)
                q, r = np.polydiv(np.convolve(poly, [1.0, 0.0]) if times_s else poly, den)
                quot.append(np.concatenate([np.zeros(3 - q.size), q]))        # s², s, 1
                rest.append(r)
            names += [f"{prefix}element {len(names) // 2 % len(shares)} {kind}"
                      for kind in ("velocity", "force")]
        filt = None
        if den.size > 1 and any(np.any(r != 0) for r in rest):
            width = max(r.size for r in rest)
            Af, Bf, Cf, _ = simo_statespace(den, [np.concatenate([np.zeros(width - r.size), r])
                                                   for r in rest])
            filt = (Af, Bf, Cf)
        specs.append((np.array(quot), filt))
    delays = (0.0, tau)
    lyap = _lyap_scipy
    realized = []
    for Az, Bz, Cs in parts:
        n = Az.shape[0]
        rows = [[] for _ in Cs]
        for j, C in enumerate(Cs):
            for i, (quot, filt) in enumerate(specs):
                disp, vel, acc = C[k0 + 3 * i], C[k0 + 3 * i + 1], C[k0 + 3 * i + 2]
                base = quot[:, :1] * acc + quot[:, 1:2] * vel + quot[:, 2:] * disp
                rows[j].append((base, filt, disp))
        # the enlarged realization: each (delay, strut) filter driven by its δ row
        size = n + sum(f[0].shape[0] for r in rows for _, f, _ in r if f is not None)
        A2 = np.zeros((size, size))
        A2[:n, :n] = Az
        B2 = np.concatenate([Bz, np.zeros((size - n, Bz.shape[1]))])
        C2 = []
        at = n
        for j in range(len(Cs)):
            out = []
            for base, filt, disp in rows[j]:
                row = np.concatenate([base, np.zeros((base.shape[0], size - n))], axis=1)
                if filt is not None:
                    Af, Bf, Cf = filt
                    m = Af.shape[0]
                    A2[at:at + m, at:at + m] = Af
                    A2[at:at + m, :n] = Bf @ disp[None, :]
                    row[:, at:at + m] = Cf
                    at += m
                out.append(row)
            C2.append(np.concatenate(out))
        realized.append((A2, B2, C2))
    var = vouched_variances(realized, delays, lyap, names)
    out, at = [], 0
    for quot, _ in specs:
        k = quot.shape[0]
        out.append(var[at:at + k].reshape(-1, 2))
        at += k
    return out


def delayed_simulation(car, params=None, road=None, duration=10.0, *, steps_per_delay=130,
                       seed=None, n_replicates=None):
    """Exact random-road time histories of a half or full car, the rear wheels on the front
    wheels' road a wheelbase later (:func:`isd_control.simulate` sends vehicles here).

    Each independent road process (the one-track road; the full car's common and difference
    processes) drives the vehicle's realization with its filter appended, one copy per
    delay (:func:`isd_control.models.vehicle.process_realizations`), sampled exactly at
    dt = τ / `steps_per_delay` (:func:`isd_control.numerics.streaming.stream_outputs`, each
    process on its own child generator of `seed`); every output is y(t) = C_0 x(t) +
    C_1 x(t - τ), summed over the processes. The records start a full delay in.

    Parameters
    ----------
    car : HalfCar or FullCar
    params : mapping, optional
    road : RoadModel or TwoTrackRoad, optional
    duration : float
        Length of each record [s].
    steps_per_delay : int
        Samples per delay τ.
    seed : int, optional
    n_replicates : int, optional
        Independent realizations along a leading axis.

    Returns
    -------
    Simulation
        ``t`` [s]; ``zr`` the leading wheel's road [m] (the front left track's for the full
        car); ``outputs[car.name][output]`` for each response (``row_outputs``: the
        seat's a_v is an RMS combination, not a signal).

    Examples
    --------
    >>> import isd_control as isd
    >>> sim = delayed_simulation(isd.HalfCar("series", "passive"), duration=2.0, seed=1)
    >>> sim.labels, sim.outputs[sim.labels[0]]["pitch_acceleration"].shape == sim.t.shape
    (['half car (series / passive)'], True)
    """
    _check_vehicle(car)
    road = _stationary_road(car, road)
    m = check_count("steps_per_delay", steps_per_delay, 1, 10**6)
    seed = check_seed("seed", seed)
    reps = 1 if n_replicates is None else check_count("n_replicates", n_replicates, 1)
    duration = check_number("duration", duration, low=0.0, unit="s")
    resolved = car.resolve(params)
    processes = car.noise_processes(resolved, road)
    if processes is None:
        raise ParameterError("car", car, "the simulation takes a vehicle with road processes "
                             "(a HalfCar or a FullCar)")
    poles, procs, groups, tau = processes
    desc = car.assembly(*resolved)
    n = 2 * len(desc.coordinates) + sum(max(len(np.atleast_1d(st.den)) - 1, 0)
                                        for st in desc.struts)
    parts = process_realizations(statespace(desc), poles, procs, groups)
    dt = tau / m
    check_samples(duration, dt, reps * len(parts))
    n_t = int(duration / dt) + 1 + m
    rows = car.row_outputs
    k = len(rows)
    check_memory("duration", duration, 8 * (2 * k + 1) * reps * n_t * 2,
                 f"{n_t:,} samples x {reps} replicates x {2 * k + 1} records; shorten it, lower "
                 "steps_per_delay, or use monte_carlo_rms (streamed)")
    seeds = [seed] if len(parts) == 1 else np.random.default_rng(seed).spawn(len(parts))
    total = np.zeros((k + 1, reps, n_t - m))
    for (A, B, Cs), (residues, weights), sd in zip(parts, procs, seeds):
        size = A.shape[0] // 2                 # one copy: the car's states, then the filter's
        road_row = np.zeros(A.shape[0])
        road_row[size - poles.size:size] = weights[0] * groups[0][0] * residues
        C = np.concatenate([Cs[0][:k], Cs[1][:k], road_row[None]])
        rec = np.empty((2 * k + 1, reps, n_t))

        def store(start, y, rec=rec):
            rec[:, :, start:start + y.shape[1]] = np.transpose(y, (0, 2, 1))

        stream_outputs(A, B, C, dt, n_t, reps, sd, store)
        total[:k] += rec[:k, :, m:] + rec[k:2 * k, :, :n_t - m]
        total[k] += rec[2 * k, :, m:]
    del n
    if n_replicates is None:
        total = total[:, 0]
    t = np.arange(n_t - m) * dt
    return Simulation(t, total[k], {car.name: dict(zip(rows, total[:k]))})


def half_car_monte_carlo(car, params=None, road=None, duration=200.0, *, steps_per_delay=130,
                         seed=None, n_replicates=20):
    """Deprecated: :func:`isd_control.monte_carlo_rms` takes every vehicle (its ``dt``
    rounded to divide the delay; ``numerics.delayed.delayed_monte_carlo`` takes ``steps_per_delay``).

    Parameters
    ----------
    car : HalfCar or FullCar
    params : mapping, optional
    road : RoadModel or TwoTrackRoad, optional
    duration : float
        Per replicate [s].
    steps_per_delay : int
    seed : int, optional
    n_replicates : int
        As ``numerics.delayed.delayed_monte_carlo``'s.

    Returns
    -------
    VehicleMonteCarlo

    Examples
    --------
    >>> import isd_control as isd
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     mc = half_car_monte_carlo(isd.HalfCar("passive", "passive"), duration=10.0, seed=1,
    ...                               n_replicates=2)
    >>> type(mc).__name__
    'VehicleMonteCarlo'
    """
    warnings.warn("half_car_monte_carlo is deprecated: monte_carlo_rms takes every vehicle",
                  DeprecationWarning, stacklevel=2)
    return delayed_monte_carlo(car, params, road, duration, steps_per_delay=steps_per_delay,
                               seed=seed, n_replicates=n_replicates)


#: Names kept one release as deprecated aliases (a DeprecationWarning on use).
_DEPRECATED = {"HalfCarMonteCarlo": ("VehicleMonteCarlo", VehicleMonteCarlo)}


def __getattr__(name):
    if name in _DEPRECATED:
        new, value = _DEPRECATED[name]
        warnings.warn(f"{name} is deprecated: {new}", DeprecationWarning, stacklevel=2)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
