"""The streaming engine of every random-road simulation: exact sampling of a linear system
driven by white noise, chunk by chunk, and the record it returns.

x[k+1] = Φ x[k] + η[k], Φ = exp(A dt), η ~ N(0, Q_d), Q_d = ∫₀^dt e^{Aτ} B Bᵀ e^{Aᵀτ} dτ
(Van Loan's method), started from the stationary distribution: exact in distribution at
any step dt. The quarter car's :func:`isd_control.simulate` and
:func:`isd_control.monte_carlo_rms` (``numerics.timedomain``) and the half and full car's
delayed records (``numerics.delayed``) all run on :func:`stream_outputs`.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import ParameterError

__all__ = ["Simulation", "stream_outputs", "STREAM_CHUNK", "STREAM_OVERLAP", "MAX_SAMPLES",
           "check_samples"]

#: Most time steps x replicates one simulation or Monte Carlo run takes (about 10^10 steps
#: of a quarter car take hours); beyond it a run is refused before it starts.
MAX_SAMPLES = 10**10


def check_samples(duration, dt, n_replicates):
    """Refuse a run of more than :data:`MAX_SAMPLES` samples, naming ``duration``.

    Examples
    --------
    >>> check_samples(200.0, 0.01, 20)
    400020
    """
    n = (duration / dt + 1.0) * n_replicates
    if not n <= MAX_SAMPLES:
        raise ParameterError("duration", duration, f"with dt = {dt:g} s and {n_replicates} "
                             f"replicates needs {n:.3g} samples, more than MAX_SAMPLES = "
                             f"{MAX_SAMPLES:.0e}; shorten it, raise dt or run fewer replicates")
    return int(n)

#: Largest |λ| dt of Van Loan's block exponential: it holds e^{-A dt}, whose terms cancel
#: against e^{A dt}, so its noise covariance loses about e^{2 |λ| dt} eps (5e-12 at 5).
#: Beyond, a stable system takes Q_d = X - Φ X Φᵀ (X the stationary covariance), exact and
#: free of growing terms (a road filter of 2e4 rad/s at dt = 0.01 s: e^{200}).
VAN_LOAN_MAX = 5.0


def _discretize(A, B, dt):
    """Exact transition Φ and noise covariance Q_d (Van Loan, 1978; for a pole fast
    against the step, :data:`VAN_LOAN_MAX`, the stationary covariance's form)."""
    n = A.shape[0]
    lam = np.linalg.eigvals(A)
    if np.max(np.abs(lam)) * dt > VAN_LOAN_MAX and np.all(lam.real < 0):
        Phi = scipy.linalg.expm(A * dt)
        X = scipy.linalg.solve_continuous_lyapunov(A, -(B @ B.T))
        Qd = X - Phi @ X @ Phi.T
        return Phi, 0.5 * (Qd + Qd.T)
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = B @ B.T
    M[n:, n:] = A.T
    E = scipy.linalg.expm(M * dt)
    Phi = E[n:, n:].T
    Qd = Phi @ E[:n, n:]
    return Phi, 0.5 * (Qd + Qd.T)


def _sqrt_psd(Q):
    lam, V = np.linalg.eigh(Q)
    return V * np.sqrt(np.clip(lam, 0.0, None))


@dataclass(frozen=True)
class Simulation:
    """Sampled random-road responses of several designs on one road realization.

    Attributes
    ----------
    t : ndarray
        Sample times [s].
    zr : ndarray
        Road displacement [m], shape ``(n_t,)`` or ``(n_replicates, n_t)``.
    outputs : dict of str to dict of str to ndarray
        ``outputs[label][name]``: body acceleration [m/s²], suspension working
        space [m], dynamic tire load [N], shaped like `zr`.

    Examples
    --------
    >>> from isd_control import simulate
    >>> sim = simulate(["passive"], duration=5.0, dt=0.01, seed=0, n_replicates=3)
    >>> sim.zr.shape, sim.labels
    ((3, 501), ['passive'])
    """

    t: np.ndarray
    zr: np.ndarray
    outputs: dict

    @property
    def labels(self):
        """list of str: the design labels, in order."""
        return list(self.outputs)


#: Samples drawn per chunk of the streaming simulation (states x replicates x steps).
STREAM_CHUNK = 1 << 19
#: Whether the streaming simulation filters on a second thread while it draws (the same
#: results either way; see :func:`~isd_control.numerics.streaming.stream_outputs`).
STREAM_OVERLAP = True


def stream_outputs(A, B, C, dt, n_t, reps, seed, consume, *, chunk=None, overlap=None):
    """Sample y = C x of dx = A x dt + B dW exactly at n_t steps of dt, chunk by chunk.

    The exact discretization x[k+1] = Φ x[k] + L ε[k] (Van Loan; L Lᵀ = Q_d), started from
    the stationary distribution, is run in Φ's eigenbasis: every mode is a scalar
    first-order recursion, filtered in compiled code (:func:`scipy.signal.lfilter`) with
    its state carried from chunk to chunk; of a complex-conjugate pair only one mode is
    filtered. Memory is bounded by the chunk, not the duration. The deviates are drawn
    time-major (step, replicate, state), so a seed gives the same deviates whatever the
    chunk size, and results that differ only by rounding. An eigenbasis too
    ill-conditioned for this (cond(V) > 1e8) falls back to the direct recursion.

    Parameters
    ----------
    A, B : ndarray
        Continuous state space driven by unit-intensity white noise (B one column).
    C : ndarray
        Output rows.
    dt : float
        Step [s].
    n_t : int
        Samples (steps + 1, the first being stationary).
    reps : int
        Independent replicates.
    seed : int, Generator or None
    consume : callable
        ``consume(start, y)`` with y of shape (n_outputs, m, reps): samples start..start+m-1.
    chunk : int, optional
        Deviates per chunk (default :data:`~isd_control.numerics.streaming.STREAM_CHUNK`).
    overlap : bool, optional
        Draw the next chunk's deviates on the calling thread while a second thread filters
        the current one (the same numbers in the same order, so the same results; `consume`
        is always called on the calling thread, in order). False: one thread. Default
        :data:`~isd_control.numerics.streaming.STREAM_OVERLAP`.

    Examples
    --------
    >>> A, B, C = np.array([[-2.0]]), np.array([[2.0]]), np.array([[1.0]])
    >>> acc = []
    >>> stream_outputs(A, B, C, 0.1, 20001, 4, 0, lambda s, y: acc.append((y**2).sum()))
    >>> round(float(sum(acc)) / (20001 * 4), 1)         # stationary variance 4/(2*2) = 1
    1.0
    """
    import control
    import scipy.signal
    n = A.shape[0]
    Phi, Qd = _discretize(A, B, dt)
    L = _sqrt_psd(Qd)
    P = control.lyap(A, B @ B.T)
    L0 = _sqrt_psd(0.5 * (P + P.T))
    rng = np.random.default_rng(seed)
    per_step = max(1, (chunk or STREAM_CHUNK) // (reps * n))
    x0 = rng.standard_normal((reps, n)) @ L0.T
    consume(0, (x0 @ C.T).T[:, None, :])
    lam, V = np.linalg.eig(Phi)
    modal = np.linalg.cond(V) <= 1e8
    if modal:
        scale = np.maximum(np.abs(lam), 1e-300)
        upper = lam.imag > 1e-12 * scale
        lower = lam.imag < -1e-12 * scale
        modal = upper.sum() == lower.sum()
    if not modal:
        _stream_direct(Phi, L, C, x0, n_t, reps, n, rng, per_step, consume)
        return
    Vinv = np.linalg.inv(V)
    sel = ~lower                                # real modes and one of each pair
    lam_s = lam[sel]
    pair = upper[sel]
    W = Vinv[sel] @ L                           # mode inputs u = W ε (complex)
    G = (C @ V[:, sel]) * np.where(pair, 2.0, 1.0)      # y = Re(G z)
    k = lam_s.size
    # real forms: mode i takes columns cols[i] of eps @ Wr.T (one for a real mode, re and
    # im for a pair), and gives y = Σ zr @ Gr over the same columns
    cols, Wrows, Grows = [], [], []
    for i in range(k):
        if pair[i]:
            cols.append((len(Wrows), len(Wrows) + 1))
            Wrows += [W[i].real, W[i].imag]
            Grows += [G[:, i].real, -G[:, i].imag]
        else:
            cols.append((len(Wrows),))
            Wrows.append(W[i].real)
            Grows.append(G[:, i].real)
    Wr, Gr = np.array(Wrows), np.array(Grows)
    z0 = x0 @ Vinv[sel].T                       # (reps, k) complex modal state
    state = [z0[:, i] if pair[i] else z0[:, i].real.copy() for i in range(k)]
    poles = [lam_s[i] if pair[i] else lam_s[i].real for i in range(k)]
    GrT = np.ascontiguousarray(Gr.T)

    def filtered(eps):
        """The outputs of one chunk of deviates (m*reps, n); carries the modal state on."""
        m = eps.shape[0] // reps
        uT = Wr @ eps.T                          # (n, m*reps): one contiguous row per column
        zT = np.empty_like(uT)
        for i in range(k):
            c = cols[i]
            if pair[i]:
                ui = np.empty((m, reps), dtype=np.complex128)
                ui.real = uT[c[0]].reshape(m, reps)
                ui.imag = uT[c[1]].reshape(m, reps)
            else:
                ui = uT[c[0]].reshape(m, reps)
            zi = scipy.signal.lfilter([1.0], [1.0, -poles[i]], ui, axis=0,
                                      zi=(poles[i] * state[i])[None, :])[0]
            state[i] = zi[-1]
            if pair[i]:
                zT[c[0]].reshape(m, reps)[...] = zi.real
                zT[c[1]].reshape(m, reps)[...] = zi.imag
            else:
                zT[c[0]].reshape(m, reps)[...] = zi
        return (GrT @ zT).reshape(-1, m, reps)

    starts = list(range(1, n_t, per_step))

    def draw(start):
        m = min(per_step, n_t - start)
        return rng.standard_normal((m, reps, n)).reshape(m * reps, n)

    if not (STREAM_OVERLAP if overlap is None else overlap) or len(starts) < 3:
        for start in starts:
            consume(start, filtered(draw(start)))
        return
    # Two stages on two threads (numpy's generator and lfilter release the GIL): the
    # deviates of chunk j+1 are drawn while chunk j is filtered. One worker takes the chunks
    # in order and the deviates come from the one generator in order: the same numbers.
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="isd-stream") as worker:
        pending = worker.submit(filtered, draw(starts[0]))
        for j in range(1, len(starts) + 1):
            eps = draw(starts[j]) if j < len(starts) else None
            y = pending.result()
            if eps is not None:
                pending = worker.submit(filtered, eps)
            consume(starts[j - 1], y)


def _stream_direct(Phi, L, C, x0, n_t, reps, n, rng, per_step, consume):
    """The direct recursion x[k+1] = Φ x[k] + L ε[k], chunk by chunk (the fallback)."""
    x = x0
    PhiT = Phi.T
    start = 1
    while start < n_t:
        m = min(per_step, n_t - start)
        noise = rng.standard_normal((m, reps, n)) @ L.T
        xs = np.empty((m, reps, n))
        for j in range(m):
            x = x @ PhiT + noise[j]
            xs[j] = x
        consume(start, np.moveaxis(xs @ C.T, -1, 0))
        start += m
