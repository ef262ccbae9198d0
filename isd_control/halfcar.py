"""The half car: heave and pitch, two struts of any network, the rear wheel a wheelbase behind.

A rigid sprung body (mass ``ms`` [kg], pitch inertia ``iy`` [kg m²]) with its centre of
mass ``lf`` behind the front axle and ``lr`` ahead of the rear one [m]; front and rear
unsprung masses ``muf``, ``mur`` [kg] on tires ``ktf``, ``ktr`` [N/m]; a front and a
rear strut, each any strut network (a :class:`isd_control.Network` or a registered
layout, whose eccentric inerter and defaults come with it), its parameters prefixed
``front_`` or ``rear_`` (``front_c``, ``rear_e``, ...).

Sign convention: z (heave) up, θ (pitch) positive nose up; a body point x ahead of the
centre of mass moves z + x θ (front axle x = lf, rear axle x = -lr). The strut forces
F = Y(s) s δ act on the body downward for a compression δ = z_body - z_wheel:

    ms z''  = -Ff - Fr,            iy θ'' = -lf Ff + lr Fr,
    muf zuf'' = Ff - ktf (zuf - zrf),  mur zur'' = Fr - ktr (zur - zrr),

with Ff = Yf s (z + lf θ - zuf), Fr = Yr s (z - lr θ - zur). Each equation is multiplied
by the strut denominators, and the four unknowns solved by Cramer's rule in polynomials:
every output is (N_f(s) z_rf + N_r(s) z_rr) / det(s).

The road: the rear wheel follows the front on the same track, z_rr(t) = z_rf(t - τ),
τ = (lf + lr) / v, and z_rf is the shaping filter q/(s + a) of unit white noise w. An
output is y = g_f * w(t) + g_r * w(t - τ); realized on one state matrix A driven by
e1 (the controllable form of both numerators over one denominator), its stationary
variance is exactly

    Var y = c_f X c_fᵀ + c_r X c_rᵀ + 2 c_f e^{Aτ} X c_rᵀ,   A X + X Aᵀ + e1 e1ᵀ = 0,

a Lyapunov solution and one matrix exponential: no rational approximation of the delay.
The white-velocity road (``cutoff=0``, a = 0) is not stationary: refused.

With dynamic index 1 (iy = ms lf lr) the body's two ends move independently: the corners
are quarter cars of sprung masses ms lr/(lf + lr) (front) and ms lf/(lf + lr) (rear),
whatever the delay (tests check this to 1e-9).
"""

from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .errors import (ParameterError, ParameterTypeError, check_choice, check_flag, check_mapping,
                    check_number, check_positive)
from .layouts import as_car
from .network import Network
from .paper_data import TABLE1
from .quarter_car import CAR_KEYS, simo_statespace
from .road import RoadModel

__all__ = ["ISO_WEIGHTS", "HALF_CAR_GOAL_OUTPUTS", "HalfCar", "HalfCarRMS", "HALF_CAR_OUTPUTS",
           "HALF_CAR_UNITS", "HALF_CAR_DEFAULTS", "half_car_h2",
           "half_car_polynomials", "half_car_frequency_response", "half_car_monte_carlo",
           "HalfCarMonteCarlo"]

#: Illustrative default half car (not from the paper): twice the paper's quarter-car sprung
#: mass, its unsprung mass and tire at each axle, a 2.6 m wheelbase with the centre of mass
#: 1.2 m behind the front axle, and a pitch inertia of dynamic index iy/(ms lf lr) = 0.93.
HALF_CAR_DEFAULTS = MappingProxyType({
    "ms": 2 * TABLE1["ms"], "iy": 1000.0, "lf": 1.2, "lr": 1.4,
    "muf": TABLE1["mu"], "mur": TABLE1["mu"], "ktf": TABLE1["kt"], "ktr": TABLE1["kt"]})

#: The outputs of :class:`HalfCarRMS`, in order.
HALF_CAR_OUTPUTS = ("heave_acceleration", "pitch_acceleration", "front_body_acceleration",
                    "rear_body_acceleration", "front_suspension_working_space",
                    "rear_suspension_working_space", "front_dynamic_tire_load",
                    "rear_dynamic_tire_load")
#: The ratios of eq. (11)-style goals on the half car (the body above each axle is heave
#: and pitch combined, so it is left out).
HALF_CAR_GOAL_OUTPUTS = ("heave_acceleration", "pitch_acceleration",
                         "front_suspension_working_space", "rear_suspension_working_space",
                         "front_dynamic_tire_load", "rear_dynamic_tire_load")
_UNITS = ("m/s^2", "rad/s^2", "m/s^2", "m/s^2", "m", "m", "N", "N")
#: The unit of each output of :class:`HalfCarRMS` (SI; body points are m/s^2).
HALF_CAR_UNITS = dict(zip(HALF_CAR_OUTPUTS, _UNITS))
_BODY = ("ms", "iy", "lf", "lr", "muf", "mur", "ktf", "ktr")


@dataclass(frozen=True)
class HalfCar:
    """A half car with a front and a rear strut of any network.

    Parameters
    ----------
    front, rear : str, Network or QuarterCar
        The struts: a registered layout name (its eccentric inerter and defaults
        come along), a network, or a quarter car (its strut).
    defaults : mapping, optional
        Parameter values on top of :data:`HALF_CAR_DEFAULTS` and the struts' own defaults
        (prefixed ``front_`` / ``rear_``).
    name : str

    Examples
    --------
    >>> hc = HalfCar("series", "series")
    >>> hc.parameter_names[:8]
    ('ms', 'iy', 'lf', 'lr', 'muf', 'mur', 'ktf', 'ktr')
    >>> "rear_e" in hc.parameter_names
    True
    """

    front: object
    rear: object
    defaults: object = ()
    name: str = ""

    def __post_init__(self):
        for side in ("front", "rear"):
            value = getattr(self, side)
            if not isinstance(value, (str, Network)) and not hasattr(value, "strut"):
                raise ParameterTypeError(side, value, "must be a layout name, a Network or a "
                                         "QuarterCar")
            object.__setattr__(self, side, as_car(value))
        object.__setattr__(self, "defaults", tuple(sorted(check_mapping("defaults", self.defaults, pairs=True).items())))
        if not self.name:
            object.__setattr__(self, "name", f"half car ({self.front.name} / {self.rear.name})")

    @property
    def parameter_names(self):
        """tuple of str: the body's parameters, then each strut's with its prefix."""
        names = list(_BODY)
        for side, car in (("front", self.front), ("rear", self.rear)):
            names += [f"{side}_{k}" for k in car.parameter_names if k not in CAR_KEYS]
        return tuple(names)

    @property
    def tied_names(self):
        """tuple of str: strut parameters both struts have; given without prefix (``"c"``),
        one value sets both axles (tied struts)."""
        front = [k for k in self.front.parameter_names if k not in CAR_KEYS]
        return tuple(k for k in front if k in self.rear.parameter_names and k not in _BODY)

    @property
    def variable_names(self):
        """tuple of str: every name an optimization may vary (prefixed or tied)."""
        return self.parameter_names + self.tied_names

    @property
    def geometry(self):
        """dict: each eccentric inerter (``front_b``, ...) -> its geometry parameters."""
        out = {}
        for side, car in (("front", self.front), ("rear", self.rear)):
            for b, keys in car.geometry.items():
                out[f"{side}_{b}"] = tuple(f"{side}_{k}" for k in keys)
        return out

    @property
    def eccentric(self):
        """tuple of str: the eccentric inerters, prefixed."""
        return tuple(self.geometry)

    def expand(self, params):
        """Parameters with each tied name (``"c"``) given to both struts (``front_c``,
        ``rear_c``).

        Parameters
        ----------
        params : mapping

        Returns
        -------
        dict
        """
        out = {}
        tied = self.tied_names
        for key, v in check_mapping("params", params).items():
            if key in tied and key not in _BODY:
                for side in ("front", "rear"):
                    if f"{side}_{key}" in params:
                        raise ParameterError(key, v, f"give {key} (both axles) or "
                                             f"{side}_{key}, not both")
                    out[f"{side}_{key}"] = v
            else:
                out[key] = v
        return out

    def resolve(self, params=None, *, scalar=True):
        """Complete and check the parameters of one design.

        Parameters
        ----------
        params : mapping, optional
            Body parameters (``ms, iy, lf, lr, muf, mur, ktf, ktr``) and the struts'
            (``front_<name>``, ``rear_<name>``, or a tied ``<name>`` for both), SI units.
        scalar : bool
            Require scalars (one design); False only checks a batch's values.

        Returns
        -------
        body : dict
            The eight body parameters.
        front, rear : dict
            Each strut's resolved values (its network's parameters).
        """
        params = {**dict(self.defaults), **self.expand(params)}
        allowed = set(self.parameter_names)
        for key in params:
            if key not in allowed:
                raise ParameterError(key, params[key], "unknown parameter of the half car; "
                                     f"allowed: {', '.join(self.parameter_names)}")
        body = {}
        for key in _BODY:
            v = params.get(key, HALF_CAR_DEFAULTS[key])
            if np.ndim(v) != 0:
                if scalar:
                    raise ParameterTypeError(key, v, "must be a scalar (one design)")
                body[key] = check_positive(key, v)
                continue
            body[key] = check_positive(key, float(v) if not isinstance(v, (bool, str)) else v)
        sides = []
        for side, car in (("front", self.front), ("rear", self.rear)):
            own = {k[len(side) + 1:]: v for k, v in params.items() if k.startswith(side + "_")}
            values = car.resolve(own, scalar=scalar)
            sides.append({k: values[k] for k in car.strut.symbols if k not in CAR_KEYS})
        return body, sides[0], sides[1]


def _p(*c):
    return np.array(c, dtype=float)


def _mul(*ps):
    out = np.array([1.0])
    for p in ps:
        out = np.convolve(out, p)
    return out


def _add(p, q):
    """Sum of two coefficient arrays (highest power first), aligned at the constant term."""
    if len(p) < len(q):
        p, q = q, p
    out = p.copy()
    out[len(p) - len(q):] += q
    return out


def _sub(p, q):
    return _add(p, -q)


def _is_zero(p):
    return not np.any(p)


def _det(M):
    """Determinant of a square matrix of polynomials (Laplace along the first row, zero
    entries skipped)."""
    n = len(M)
    if n == 1:
        return M[0][0]
    total = np.array([0.0])
    for j in range(n):
        if _is_zero(M[0][j]):
            continue
        minor = [[M[i][c] for c in range(n) if c != j] for i in range(1, n)]
        term = np.convolve(M[0][j], _det(minor))
        total = _add(total, term if j % 2 == 0 else -term)
    return total


def _cancel_s(den, nums):
    """Cancel the power of s common to the denominator and every numerator (exact zeros)."""
    def tz(p):
        nz = np.flatnonzero(p)
        return len(p) - 1 - nz[-1] if nz.size else len(p)
    j = min([tz(den)] + [tz(n) for n in nums])
    if j:
        den = den[:-j]
        nums = [n[:-j] for n in nums]
    return den, nums


def half_car_polynomials(car, body, front, rear, road=None, *, points=None):
    """The half car's outputs as (N_f, N_r) over one denominator.

    Parameters
    ----------
    car : HalfCar
    body, front, rear : dict
        From :meth:`HalfCar.resolve`.
    road : RoadModel, optional
        With a road: unit white noise through q/(s + a) at the front wheel (and delayed at
        the rear); without: the road displacements z_rf, z_rr themselves.
    points : mapping, optional
        Label -> x [m] (ahead of the centre of mass): vertical acceleration of those body
        points as further outputs.

    Returns
    -------
    den : ndarray
    nums_f, nums_r : list of ndarray
        Per output (:data:`HALF_CAR_OUTPUTS`, then the points), numerators of the front and
        the rear road input.
    """
    nf, df = (np.array([float(x) for x in p]) for p in car.front.strut.admittance_polynomials(front))
    nr, dr = (np.array([float(x) for x in p]) for p in car.rear.strut.admittance_polynomials(rear))
    ms, iy, lf, lr = body["ms"], body["iy"], body["lf"], body["lr"]
    muf, mur, ktf, ktr = body["muf"], body["mur"], body["ktf"], body["ktr"]
    s2 = _p(1, 0, 0)
    Sf, Sr = np.convolve(nf, _p(1, 0)), np.convolve(nr, _p(1, 0))
    Sfd, Srd = np.convolve(Sf, dr), np.convolve(Sr, df)
    dd = np.convolve(df, dr)
    zero = _p(0)
    M = [[_add(_add(ms * _mul(s2, dd), Sfd), Srd), _sub(lf * Sfd, lr * Srd),
          -Sfd, -Srd],
         [_sub(lf * Sfd, lr * Srd),
          _add(_add(iy * _mul(s2, dd), lf ** 2 * Sfd), lr ** 2 * Srd), -lf * Sfd,
          lr * Srd],
         [-Sf, -lf * Sf, _add(_add(muf * np.convolve(s2, df), Sf), ktf * df), zero],
         [-Sr, lr * Sr, zero, _add(_add(mur * np.convolve(s2, dr), Sr), ktr * dr)]]
    det = _det(M)
    rhs = {"f": [zero, zero, ktf * df, zero], "r": [zero, zero, zero, ktr * dr]}
    sol = {}
    for key, b in rhs.items():
        for j in range(4):
            Mj = [[b[i] if c == j else M[i][c] for c in range(4)] for i in range(4)]
            sol[key, j] = _det(Mj)                      # unknown j = sol / det per unit input
    outs = []
    for key in ("f", "r"):
        Z, T, Zuf, Zur = (sol[key, j] for j in range(4))
        row = [np.convolve(s2, Z), np.convolve(s2, T), np.convolve(s2, _add(Z, lf * T)),
               np.convolve(s2, _sub(Z, lr * T)),
               _sub(_add(Z, lf * T), Zuf), _add(_add(Z, -lr * T), -Zur),
               ktf * (_sub(Zuf, det) if key == "f" else Zuf),
               ktr * (_sub(Zur, det) if key == "r" else Zur)]
        for x in (points or {}).values():
            row.append(np.convolve(s2, _add(Z, float(x) * T)))
        outs.append(row)
    if road is not None:
        a, q = road.pole, road.noise_gain
        det = np.convolve(det, _p(1, a))
        outs = [[q * n for n in row] for row in outs]
    den, flat = _cancel_s(det, outs[0] + outs[1])
    k = len(outs[0])
    return den, flat[:k], flat[k:]


@dataclass(frozen=True)
class HalfCarRMS:
    """RMS responses of a half car under the random road (the rear a wheelbase behind).

    Attributes
    ----------
    heave_acceleration : float
        [m/s²] at the centre of mass.
    pitch_acceleration : float
        [rad/s²].
    front_body_acceleration, rear_body_acceleration : float
        Vertical acceleration of the body above each axle [m/s²].
    front_suspension_working_space, rear_suspension_working_space : float
        [m].
    front_dynamic_tire_load, rear_dynamic_tire_load : float
        [N].
    points : dict
        Label -> RMS vertical acceleration [m/s²] of requested body points.
    delay : float
        The wheelbase delay τ = (lf + lr)/v [s].
    method : str
    weighting : str or None
        ``"iso"`` where the accelerations are ISO 2631-1 weighted (Wk vertical, We pitch).

    Examples
    --------
    >>> r = half_car_h2(HalfCar("passive", "passive"))
    >>> sorted(r.as_dict())[:2]
    ['front_body_acceleration', 'front_dynamic_tire_load']
    """

    heave_acceleration: float
    pitch_acceleration: float
    front_body_acceleration: float
    rear_body_acceleration: float
    front_suspension_working_space: float
    rear_suspension_working_space: float
    front_dynamic_tire_load: float
    rear_dynamic_tire_load: float
    points: dict = field(default_factory=dict)
    delay: float = 0.0
    method: str = "fast"
    weighting: object = None

    def as_dict(self):
        """The eight RMS values keyed by :data:`HALF_CAR_OUTPUTS`."""
        return {k: getattr(self, k) for k in HALF_CAR_OUTPUTS}

    def as_array(self):
        """The eight RMS values stacked on a last axis, in the order of :data:`HALF_CAR_OUTPUTS`."""
        return np.stack([np.asarray(getattr(self, k), dtype=float) for k in HALF_CAR_OUTPUTS],
                        axis=-1)

    def __repr__(self):
        body = ", ".join(f"{k}={getattr(self, k):.6g} {u}" for k, u in zip(HALF_CAR_OUTPUTS, _UNITS))
        return f"HalfCarRMS({body}, delay={self.delay:.4g} s)"


def _delayed_variances(den, nums_f, nums_r, tau, lyap):
    """Var of g_f w(t) + g_r w(t - τ) per output, by one Lyapunov solution and e^{Aτ}."""
    import scipy.linalg
    n = len(den)
    rows = [np.concatenate([np.zeros(max(0, n - len(x))), x]) for x in nums_f + nums_r]
    A, B, C, D = simo_statespace(den, rows)
    if np.any(D != 0):
        raise ParameterError("road", None, "an output is not strictly proper: its variance "
                             "under white noise is unbounded")
    if not np.all(np.linalg.eigvals(A).real < 0):
        return np.full(len(nums_f), np.inf)
    X = lyap(A, B @ B.T)
    E = scipy.linalg.expm(A * tau)
    k = len(nums_f)
    Cf, Cr = C[:k], C[k:]
    var = (np.einsum("ij,jk,ik->i", Cf, X, Cf) + np.einsum("ij,jk,ik->i", Cr, X, Cr)
           + 2 * np.einsum("ij,jk,ik->i", Cf, E @ X, Cr))
    return np.maximum(var, 0.0)


def _lyap_scipy(A, Q):
    import scipy.linalg
    return scipy.linalg.solve_continuous_lyapunov(A, -Q)


def _lyap_control(A, Q):
    import control
    return control.lyap(A, Q)


def _weighted(den, nums, name):
    from .comfort import weighting_coefficients
    wn, wd = weighting_coefficients(name)
    return np.convolve(den, wd), [np.convolve(n, wn) for n in nums]


#: With ``weighting="iso"``: the ISO 2631-1 weighting of each output (None: unweighted).
ISO_WEIGHTS = {"heave_acceleration": "Wk", "pitch_acceleration": "We",
               "front_body_acceleration": "Wk", "rear_body_acceleration": "Wk"}


def half_car_h2(car, params=None, road=None, *, method="fast", points=None, weighting=None):
    """RMS responses of a half car, the rear road delayed by the wheelbase, exactly.

    Parameters
    ----------
    car : HalfCar
    params : mapping, optional
        Scalars (see :meth:`HalfCar.resolve`).
    road : RoadModel, optional
        Default ISO 8608 class C at 20 m/s; needs ``cutoff > 0`` (a stationary road).
    method : {"fast", "control"}
        The Lyapunov solution by scipy (fast) or by python-control (``control.lyap``,
        slycot); the delay is exact in both (a matrix exponential).
    points : mapping, optional
        Label -> x [m] ahead of the centre of mass: RMS vertical acceleration of those
        body points (a seat, say) in :attr:`HalfCarRMS.points`.
    weighting : {None, "iso"}
        ``"iso"``: the accelerations ISO 2631-1 weighted, exactly (the filter appended):
        Wk for the vertical ones (heave, the body above each axle, the points), We for
        pitch (:data:`ISO_WEIGHTS`); working spaces and tire loads unchanged.

    Returns
    -------
    HalfCarRMS

    Examples
    --------
    >>> r = half_car_h2(HalfCar("series", "series"), points={"driver": 0.3})
    >>> round(r.delay, 4), sorted(r.points)
    (0.13, ['driver'])
    """
    if not isinstance(car, HalfCar):
        raise ParameterTypeError("car", car, "must be a HalfCar")
    check_choice("method", method, ("fast", "control"))
    road = road if road is not None else RoadModel()
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    if not road.pole > 0:
        raise ParameterError("road", road, "the half car needs a stationary road (cutoff > 0): "
                             "the white-velocity road has no stationary variance with a delay")
    points = check_mapping("points", points)
    for label, x in points.items():
        if isinstance(x, bool) or not np.isfinite(float(x)):
            raise ParameterError(f"points[{label!r}]", x, "is a distance in m ahead of the "
                                 "centre of mass")
    if weighting is not None:
        check_choice("weighting", weighting, (None, "iso"))
    params = check_mapping("params", params)
    if any(np.ndim(v) for v in params.values()):
        # a batch: every design on the exact route, one by one
        try:
            shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
        except ValueError:
            raise ParameterError("params", {k: np.shape(v) for k, v in params.items()},
                                 "arrays do not broadcast together") from None
        flat = {k: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1)
                for k, v in params.items()}
        size = int(np.prod(shape))
        rows = [half_car_h2(car, {k: float(v[i]) for k, v in flat.items()}, road, method=method,
                            points=points, weighting=weighting) for i in range(size)]
        arr = np.array([r.as_array() for r in rows]).reshape(shape + (len(HALF_CAR_OUTPUTS),))
        pts = {lab: np.array([r.points[lab] for r in rows]).reshape(shape) for lab in points or {}}
        return HalfCarRMS(*[arr[..., i] for i in range(len(HALF_CAR_OUTPUTS))], points=pts,
                          delay=rows[0].delay, method=method, weighting=weighting)
    body, front, rear = car.resolve(params)
    tau = (body["lf"] + body["lr"]) / road.v
    den, nf, nr = half_car_polynomials(car, body, front, rear, road, points=points)
    lyap = _lyap_scipy if method == "fast" else _lyap_control
    names = list(HALF_CAR_OUTPUTS) + [f"point {p}" for p in points]
    if weighting is None:
        var = _delayed_variances(den, nf, nr, tau, lyap)
    else:
        # one realization per weighting: its poles join only the outputs it weighs
        var = np.empty(len(names))
        groups = {}
        for i, name in enumerate(names):
            groups.setdefault(ISO_WEIGHTS.get(name, "Wk" if name.startswith("point") else None),
                              []).append(i)
        for w, idx in groups.items():
            d, a = (den, [nf[i] for i in idx]) if w is None else _weighted(den, [nf[i] for i in idx], w)
            _, b = (den, [nr[i] for i in idx]) if w is None else _weighted(den, [nr[i] for i in idx], w)
            var[idx] = _delayed_variances(d, a, b, tau, lyap)
    rms = np.sqrt(var)
    k = len(HALF_CAR_OUTPUTS)
    return HalfCarRMS(*[float(x) for x in rms[:k]],
                      points={lab: float(v) for lab, v in zip(points, rms[k:])},
                      delay=float(tau), method=method, weighting=weighting)


def half_car_frequency_response(car, params=None, omega=None, *, hz=False, v=20.0):
    """Gains of the half car's outputs per unit front-road displacement, the rear road the same
    profile a wheelbase later (the delay exact: e^{-jωτ}).

    Parameters
    ----------
    car : HalfCar
    params : mapping, optional
    omega : array_like, optional
        Frequencies [rad/s] (or [Hz] with ``hz``); default 0.1-30 Hz.
    hz : bool
    v : float
        Speed [m/s] (sets τ).

    Returns
    -------
    omega : ndarray
        [rad/s].
    gains : dict
        Output -> |H(jω)| per unit road displacement.
    tau : float
        [s].

    Examples
    --------
    >>> w, g, tau = half_car_frequency_response(HalfCar("passive", "passive"), omega=[2.0], hz=True)
    >>> sorted(g)[:2], round(tau, 3)
    (['front_body_acceleration', 'front_dynamic_tire_load'], 0.13)
    """
    hz = check_flag("hz", hz)
    body, front, rear = car.resolve(params)
    tau = (body["lf"] + body["lr"]) / check_number("v", v, low=0.0, unit="m/s")
    w = np.geomspace(2 * np.pi * 0.1, 2 * np.pi * 30.0, 600) if omega is None else \
        np.atleast_1d(check_positive("omega", omega, "Hz" if hz else "rad/s")) * \
        (2 * np.pi if hz else 1.0)
    den, nf, nr = half_car_polynomials(car, body, front, rear)
    s = 1j * w
    d = np.polyval(den, s)
    delay = np.exp(-s * tau)
    gains = {k: np.abs((np.polyval(a, s) + np.polyval(b, s) * delay) / d)
             for k, a, b in zip(HALF_CAR_OUTPUTS, nf, nr)}
    return w, gains, tau


@dataclass(frozen=True)
class HalfCarMonteCarlo:
    """Monte Carlo RMS estimates of the half car, with standard errors.

    Attributes
    ----------
    rms : HalfCarRMS
        The estimates.
    standard_error : dict
        Output -> standard error (same units), from the spread of the replicates.
    duration, dt : float
        [s]; dt divides the delay τ exactly.

    Examples
    --------
    >>> mc = half_car_monte_carlo(HalfCar("passive", "passive"), duration=20.0, seed=1,
    ...                           n_replicates=4)
    >>> sorted(mc.standard_error)[:1]
    ['front_body_acceleration']
    """

    rms: HalfCarRMS
    standard_error: dict
    duration: float
    dt: float

    def z_scores(self, reference):
        """(estimate - reference) / standard error per output, against a :class:`HalfCarRMS`."""
        return {k: (getattr(self.rms, k) - getattr(reference, k)) / self.standard_error[k]
                for k in HALF_CAR_OUTPUTS}


def half_car_monte_carlo(car, params=None, road=None, duration=200.0, *, steps_per_delay=130,
                         seed=None, n_replicates=20):
    """Exact random-road simulation of the half car, the rear road the front one delayed.

    The model of :func:`half_car_h2` realized once, driven by the front road's noise; the
    rear wheel sees the same realization τ later, so every output is y(t) = C_f x(t) +
    C_r x(t - τ), sampled at dt = τ / `steps_per_delay` (exact at the samples: the Van Loan
    recursion of :func:`isd_control.timedomain.stream_outputs`).

    Parameters
    ----------
    car : HalfCar
    params : mapping, optional
    road : RoadModel, optional
    duration : float
        Per replicate [s].
    steps_per_delay : int
        Samples per delay τ.
    seed : int, optional
    n_replicates : int

    Returns
    -------
    HalfCarMonteCarlo

    Examples
    --------
    >>> mc = half_car_monte_carlo(HalfCar("series", "series"), duration=30.0, seed=2,
    ...                           n_replicates=5)
    >>> round(mc.dt * 130, 6) == round(mc.rms.delay, 6)      # dt divides the delay
    True
    """
    from .errors import check_count, check_seed
    from .timedomain import check_samples, stream_outputs
    if not isinstance(car, HalfCar):
        raise ParameterTypeError("car", car, "must be a HalfCar")
    road = road if road is not None else RoadModel()
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    if not road.pole > 0:
        raise ParameterError("road", road, "the half car needs a stationary road (cutoff > 0)")
    m = check_count("steps_per_delay", steps_per_delay, 1, 10**6)
    reps = check_count("n_replicates", n_replicates, 2)
    seed = check_seed("seed", seed)
    body, front, rear = car.resolve(params)
    tau = (body["lf"] + body["lr"]) / road.v
    duration = check_number("duration", duration, low=0.0, unit="s")
    den, nf, nr = half_car_polynomials(car, body, front, rear, road)
    n = len(den)
    rows = [np.concatenate([np.zeros(max(0, n - len(x))), x]) for x in nf + nr]
    A, B, C, D = simo_statespace(den, rows)
    dt = tau / m
    check_samples(duration, dt, reps)
    n_t = int(duration / dt) + 1 + m
    k = len(HALF_CAR_OUTPUTS)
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
    ms_rep = sums / (n_t - m)
    est = np.sqrt(ms_rep.mean(axis=1))
    se = ms_rep.std(axis=1, ddof=1) / np.sqrt(reps) / (2 * est)
    rms = HalfCarRMS(*[float(x) for x in est], delay=float(tau), method="monte carlo")
    return HalfCarMonteCarlo(rms, dict(zip(HALF_CAR_OUTPUTS, map(float, se))), duration, dt)
