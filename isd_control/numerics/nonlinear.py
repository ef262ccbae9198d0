"""Real devices: the quarter car with a nonlinear ball-screw inerter strut, simulated.

Where the analytic H2 ends (friction, backlash, end stops, asymmetric damping), the random
road is simulated: designs x replicates integrated together in numpy by the classical
fourth-order Runge-Kutta method at a fixed step, on road samples drawn exactly (the
shaping filter's Ornstein-Uhlenbeck process at the step) and taken as linear between them
(first-order hold, as :func:`isd_control.road_response`). With every nonlinear parameter at
zero the model is the linear one and the records equal :func:`isd_control.road_response`'s
exact first-order-hold solution to the integrator's error (O(dt⁴), tested by step halving),
and their RMS the exact H2 value within Monte Carlo error.

The model (δ = z_s - z_u the suspension's deflection, positive in extension):

    m_s z_s'' = -F,   m_u z_u'' = F - k_t (z_u - z_r),
    F = k δ + F_c + F_stop(δ),

for the passive strut F_c = c(δ') δ' (the damper), for the series strut (the paper's
k ∥ (b — c)) the force through the inerter-damper branch: the inerter's stroke x_b and,
with a coupling stiffness k_c (and a backlash δ_b) between the screw and the flywheel, the
flywheel's equivalent stroke y,

    F_c = c(v_c) v_c,  v_c = δ' - x_b',
    rigid coupling:  b x_b'' = F_c - f(x_b'),
    coupling k_c:    F_c = k_c D(x_b - y; δ_b/2),  b y'' = F_c - f(y'),

(v_c from F_c by inverting the damper's law), with

* Coulomb and viscous friction of the screw and bearings, f(v) = F_f tanh(v/v_s) + c_f v:
  the sign function smoothed over v_s (``friction_velocity``, default 1 mm/s);
* the dead band D(x; h) of the backlash, and the end stops F_stop = k_stop D(δ; x_max),
  both smoothed over a width ε (``smoothing``, default 1e-5 m):
  D(x; h) = ε [softplus((x - h)/ε) - softplus((-x - h)/ε)];
* an asymmetric damper c(v) = c_comp + (c_reb - c_comp) σ(v/v_s), c_reb/c_comp the
  ``rebound_ratio`` about the mean c (σ the logistic function).

Any other strut network runs through its node equations
(``isd_control.numerics.device_network.NetworkDeviceModel``), the device's laws
(``isd_control.numerics.devices``) on each of its inerters (friction, coupling and
backlash or clutch) and dampers (asymmetry, semi-active law), the end stops across it; for
the passive and series struts the two routes agree to rounding (tested).

Smoothing keeps the right-hand side smooth, so the fixed step keeps its order once it
resolves the smoothing scales (a choice: event location would cost a root search per
design and step in the batch).
"""

from dataclasses import dataclass, field
import math

import numpy as np

from ..errors import (ParameterError, ParameterTypeError, check_count, check_finite,
                      check_mapping, check_memory, check_number, check_seed)
from ..models.layouts import as_car, builtin_strut
from ..networks.network import Inerter
from ..models.road import RoadModel
from .device_network import NetworkDeviceModel, element_devices
from .devices import Device, SemiActive, real_number
from .streaming import check_samples

__all__ = ["NonlinearRMS", "nonlinear_monte_carlo", "nonlinear_response",
           "LinearizedFriction", "linearized_friction", "LinearizedBacklash", "linearized_backlash",
           "skyhook_h2",
           "road_samples", "RK4_STABILITY", "GRAVITY", "CLUTCH_NEWTON"]

#: Standard gravity [m/s²] (the static tire load m g of wheel lift-off).
GRAVITY = 9.80665

#: Newton steps of the slipping clutch's slip per evaluation (quadratic convergence from the
#: stuck clutch's value: 8 leave 1e-13 of the force, checked against 16 in the tests).
CLUTCH_NEWTON = 8

#: The classical Runge-Kutta method is stable for |λ dt| up to about 2.78 on the real axis
#: and 2.83 on the imaginary: a step with |λ| dt above this for the stiffest linearized mode
#: is refused, naming the largest stable step.
RK4_STABILITY = 2.5


def skyhook_h2(params=None, gain=2500.0, road=None):
    """RMS responses of the passive car with an ideal skyhook damper (an active force
    -gain v_s on the body), exactly: the linear reference of the semi-active laws.

    Parameters
    ----------
    params : mapping, optional
        The passive layout's values (``ms, mu, kt, k, c``).
    gain : float
        c_sky [N s/m] (0: the passive car).
    road : RoadModel, optional

    Returns
    -------
    dict
        Output -> RMS value (body acceleration [m/s²], working space [m], tire load [N]).

    Examples
    --------
    >>> r = skyhook_h2(gain=0.0)
    >>> import isd_control as isd
    >>> abs(r["body_acceleration"] / isd.h2_rms("passive").body_acceleration - 1) < 1e-12
    True
    """
    import scipy.linalg
    road = RoadModel() if road is None else road
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    g = real_number("gain", gain, "nonnegative")
    v = as_car("passive").resolve(check_mapping("params", params))
    ms, mu, kt, k, c = (float(v[x]) for x in ("ms", "mu", "kt", "k", "c"))
    a, q = road.pole, road.noise_gain
    if not a > 0:
        raise ParameterError("road", road, "needs cutoff > 0 (a stationary road)")
    # states zs, vs, zu, vu, zr
    A = np.array([[0, 1, 0, 0, 0],
                  [-k / ms, -(c + g) / ms, k / ms, c / ms, 0],
                  [0, 0, 0, 1, 0],
                  [k / mu, c / mu, -(k + kt) / mu, -c / mu, kt / mu],
                  [0, 0, 0, 0, -a]], dtype=float)
    B = np.array([[0], [0], [0], [0], [q]], dtype=float)
    C = np.array([A[1], [1, 0, -1, 0, 0], [0, 0, kt, 0, -kt]], dtype=float)
    X = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
    var = np.einsum("ij,jk,ik->i", C, X, C)
    return dict(zip(_OUTS, np.sqrt(np.maximum(var, 0.0)).tolist()))



def road_samples(road, dt, n_t, shape, seed):
    """The road's displacement at n_t steps of dt, exactly: the shaping filter's
    Ornstein-Uhlenbeck process z' = -a z + q w, started stationary.

    Parameters
    ----------
    road : RoadModel
    dt : float
        [s].
    n_t : int
    shape : tuple
        The batch shape (designs, replicates): independent roads per replicate, the same
        for every design of a replicate.
    seed : int or None

    Returns
    -------
    ndarray, shape + (n_t,)
        [m].

    Examples
    --------
    >>> z = road_samples(RoadModel(), 0.01, 100_001, (1, 4), 0)
    >>> bool(abs(z.var() / RoadModel().variance - 1) < 0.1)
    True
    """
    a, q = road.pole, road.noise_gain
    if not a > 0:
        raise ParameterError("road", road, "needs cutoff > 0 (a stationary road) to simulate")
    rng = np.random.default_rng(seed)
    phi = math.exp(-a * dt)
    sd = math.sqrt(q * q / (2 * a) * (1 - phi * phi))
    reps = shape[-1]
    e = rng.standard_normal((n_t, reps))            # time-major: the same for any design count
    e[0] *= math.sqrt(q * q / (2 * a)) / sd
    z = np.empty((n_t, reps))
    z[0] = sd * e[0]
    for k in range(1, n_t):                          # a first-order recursion (lfilter-like)
        z[k] = phi * z[k - 1] + sd * e[k]
    return np.broadcast_to(z.T, tuple(shape) + (n_t,))



@dataclass(frozen=True)
class _Model:
    """The quarter car's values and the device, broadcast over the batch."""

    layout: str
    ms: object
    mu: object
    kt: object
    k: object
    c: object
    b: object
    device: Device
    rigid: bool = field(default=True)
    control: object = None

    @property
    def n_states(self):
        return 4 + (0 if self.layout == "passive" else (2 if self.rigid else 3))

    def initial(self, zr0):
        """The state at rest on the road's first sample."""
        x = np.zeros(np.shape(zr0) + (self.n_states,))
        x[..., 0] = zr0
        x[..., 2] = zr0
        return x

    def deflection(self, x):
        return x[..., 0] - x[..., 2]

    def wheel(self, x):
        return x[..., 2]

    def friction_terms(self, x, zr):
        """(the friction power [W], the flywheel's equivalent stroke rate [m/s])."""
        if self.layout != "series":
            return None, None
        v = x[..., 5] if self.rigid else x[..., 6]
        return self.friction(v) * v, v

    def damper(self, v):
        """c(v) v of the (possibly asymmetric) damper."""
        return self.device.damper_force(self.c, v)

    def damper_inverse(self, F):
        """v with c(v) v = F (symmetric: F/c; asymmetric: Newton from F / c)."""
        if self.device.rebound_ratio == 1.0:
            return F / self.c
        v = F / self.c
        for _ in range(30):
            h = 1e-7 * (np.abs(v) + self.device.friction_velocity)
            g = self.damper(v) - F
            dg = (self.damper(v + h) - self.damper(v - h)) / (2 * h)
            v = v - g / dg
        return v

    def friction(self, v):
        return self.device.friction_force(v)

    def stop(self, delta):
        return self.device.stop_force(delta)

    def rhs(self, x, zr):
        """dx/dt and the strut force F for states x (..., n) and the road zr (...)."""
        zs, vs, zu, vu = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
        delta, ddelta = zs - zu, vs - vu
        dx = np.empty_like(x)
        ctl = self.control
        extra = 0.0                          # the ideal skyhook's active force on the body
        if self.layout == "passive":
            if ctl is None or ctl.law in ("inerter", "ideal skyhook"):
                Fc = self.damper(ddelta)
                if ctl is not None:
                    extra = ctl.gain * vs
            elif ctl.law == "clipped":
                Fc = ctl.clipped_damping(zs, vs, zu, vu, zr, ddelta) * ddelta
            else:
                Fc = ctl.damping(vs, vu, ddelta) * ddelta
        elif self.rigid:
            xb, vb = x[..., 4], x[..., 5]
            vc = ddelta - vb
            b = self.b
            if ctl is None or ctl.law == "ideal skyhook":
                Fc = self.damper(vc)
                if ctl is not None:
                    extra = ctl.gain * vs
            elif ctl.law == "inerter":
                Fc = self.damper(vc)
                b = ctl.inertance(vs, vc)
            else:
                Fc = ctl.damping(vs, vu, vc) * vc
            if not math.isinf(self.device.clutch_force):
                # the screw is massless: c(δ' - x_b') = F_s tanh((x_b' - w)/v_s), solved for
                # the slip u = x_b' - w by Newton from the stuck clutch's linear value; the
                # flywheel (its equivalent stroke rate w = vb) takes the clutch's force
                Fs, vsl = self.device.clutch_force, self.device.friction_velocity
                a = ddelta - vb
                u = a * self.c / (self.c + Fs / vsl)
                for _ in range(CLUTCH_NEWTON):
                    th = np.tanh(u / vsl)
                    g = self.c * (a - u) - Fs * th
                    u = np.clip(u + g / (self.c + Fs / vsl * (1 - th * th)), -np.abs(a), np.abs(a))
                Fc = Fs * np.tanh(u / vsl)
                vc = a - u
            dx[..., 4] = vb
            dx[..., 5] = (Fc - self.friction(vb)) / b
        else:
            xb, y, vy = x[..., 4], x[..., 5], x[..., 6]
            d = self.device
            Fc = d.coupling_force(xb - y)
            dx[..., 4] = ddelta - self.damper_inverse(Fc)
            dx[..., 5] = vy
            dx[..., 6] = (Fc - self.friction(vy)) / self.b
        F = self.k * delta + Fc + self.stop(delta)
        dx[..., 0] = vs
        dx[..., 1] = -(F + extra) / self.ms
        dx[..., 2] = vu
        dx[..., 3] = (F - self.kt * (zu - zr)) / self.mu
        return dx, F + extra                 # the force on the body (its acceleration -F/m_s)

    def linear_eigenvalues(self):
        """The eigenvalues of the model linearized about rest with every stiff element
        engaged (end stops, contact): for the step's stability."""
        d = self.device
        kstop = 0.0 if math.isinf(d.stop_travel) else d.stop_stiffness
        vals = []
        for ms, mu, kt, k, c, b in np.broadcast(*(np.ravel(v) for v in (
                self.ms, self.mu, self.kt, self.k, self.c, self.b))):
            kk = k + kstop
            r = d.rebound_ratio
            cmax = c * 2 * max(r, 1.0) / (1 + r)
            if self.layout == "passive":
                M = np.diag([ms, mu])
                K = np.array([[kk, -kk], [-kk, kk + kt]])
                C = cmax * np.array([[1.0, -1.0], [-1.0, 1.0]])
                A = np.block([[np.zeros((2, 2)), np.eye(2)],
                              [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
            elif self.rigid:
                # states zs, vs, zu, vu, xb, vb
                cf = d.friction_viscous + (d.friction / d.friction_velocity)
                A = np.zeros((6, 6))
                A[0, 1] = A[2, 3] = A[4, 5] = 1.0
                # Fc = cmax (vs - vu - vb)
                A[1] = np.array([-kk, -cmax, kk, cmax, 0, cmax]) / ms
                A[3] = np.array([kk, cmax, -(kk + kt), -cmax, 0, -cmax]) / mu
                A[5] = np.array([0, cmax, 0, -cmax, 0, -cmax - cf]) / b
            else:
                kc = d.coupling
                cf = d.friction_viscous + (d.friction / d.friction_velocity)
                # states zs, vs, zu, vu, xb, y, vy; Fc = kc (xb - y); xb' = δ' - Fc / cmin
                cmin = c * 2 * min(r, 1.0) / (1 + r)
                A = np.zeros((7, 7))
                A[0, 1] = A[2, 3] = A[5, 6] = 1.0
                A[1] = np.array([-kk, 0, kk, 0, -kc, kc, 0]) / ms
                A[3] = np.array([kk, 0, -(kk + kt), 0, kc, -kc, 0]) / mu
                A[4] = np.array([0, 1, 0, -1, -kc / cmin, kc / cmin, 0])
                A[6] = np.array([0, 0, 0, 0, kc, -kc, -cf]) / b
            vals.append(np.linalg.eigvals(A))
        return np.concatenate(vals)


def _model(layout, params, device, control=None):
    from collections.abc import Mapping
    if not isinstance(device, (Device, Mapping)):
        raise ParameterTypeError("device", device, "must be a Device (or a mapping of the "
                                 "strut's element names to Devices)")
    if control is not None and not isinstance(control, SemiActive):
        raise ParameterTypeError("control", control, "must be a SemiActive law or None")
    car = as_car(layout)
    # the written-out models where the strut *is* the passive or the series strut (by its
    # structure and element names, whatever the layout is called or registered as)
    name = builtin_strut(car.strut)
    if control is not None and control.law == "clipped" and (
            name != "passive" or not isinstance(device, Device)):
        raise ParameterError("control", control.law, "the clipped-optimal damper is the "
                             "passive strut's (its damper set by the active law)")
    if name not in ("passive", "series") or not isinstance(device, Device):
        # any other strut: its node equations (device_network), the same device and laws
        return NetworkDeviceModel(car.strut, car.resolve(params), device, control)
    v = car.resolve(params)
    if name == "passive" and not device.is_linear and (device.friction or device.backlash
                                                         or not math.isinf(device.coupling)
                                                         or not math.isinf(device.clutch_force)):
        raise ParameterError("device", device, "the passive strut has no inerter: friction, "
                             "backlash, coupling and clutch are the inerter's")
    if name == "series" and np.any(np.asarray(v["c"]) == 0):
        raise ParameterError("c", v["c"], "the series strut needs a damper > 0 (c = 0 opens it)")
    if name == "series" and np.any(np.asarray(v["b"]) == 0):
        raise ParameterError("b", v["b"], "the series strut needs an inerter > 0 (b = 0 opens "
                             "its branch: the car is undamped; the passive strut is the spring "
                             "with a damper)")
    if control is not None:
        if control.law == "inerter" and name != "series":
            raise ParameterError("control", control.law, "the semi-active inerter needs the "
                                 "series strut (an inerter to switch)")
        if control.law == "ideal skyhook" and name != "passive":
            raise ParameterError("control", control.law, "the ideal skyhook reference is the "
                                 "passive car's (skyhook_h2)")
        if not math.isinf(device.coupling) or device.rebound_ratio != 1.0 or \
                not math.isinf(device.clutch_force):
            raise ParameterError("control", control.law, "a semi-active law takes a rigid "
                                 "coupling, no clutch and a symmetric damper")
    return _Model(name, v["ms"], v["mu"], v["kt"], v["k"], v["c"], v.get("b", 1.0), device,
                  rigid=math.isinf(device.coupling), control=control)


def _flywheel_pitch(car, params, n_d):
    """The pitch p [m] of the strut's one eccentric inerter given by its geometry (NaN
    where the inertance is given, or the strut has no or several inerters)."""
    inerters = [e for e in car.strut.elements() if isinstance(e, Inerter)]
    nan = np.full(n_d, np.nan)
    if len(inerters) != 1 or not isinstance(inerters[0].b, str):
        return nan
    sym = inerters[0].b
    keys = dict(car.geometry).get(sym)
    if keys is None or sym in params:
        return nan
    geo = {**dict(car.defaults), **params}
    return np.broadcast_to(np.asarray(geo.get(keys[1], np.nan), dtype=float), (n_d,))


def _check_step(model, dt):
    ctl = model.control
    if isinstance(model, _Model) and ctl is not None and ctl.law != "ideal skyhook":
        # its stiffest setting (the network model's laws carry theirs)
        import dataclasses
        model = dataclasses.replace(
            model, c=np.maximum(model.c, ctl.c_max),
            b=np.minimum(model.b, ctl.b_min) if ctl.law == "inerter" else model.b)
    lam = model.linear_eigenvalues()
    fastest = float(np.max(np.abs(lam)))
    largest = RK4_STABILITY / fastest
    if dt > largest:
        raise ParameterError("dt", dt, f"cannot resolve the stiffest element (|λ| = "
                             f"{fastest:.3g} 1/s with the stops and contact engaged): the "
                             f"largest stable step is {largest:.3g} s")


def _integrate(model, zr, dt, consume):
    """RK4 over the road samples zr (..., n_t), first-order hold between them; consume(k,
    x, F, zr_k) at every sample. Stops with a named error where a design diverges."""
    # at rest on the first sample: static deflections are zero, the wheel on the road
    x = model.initial(zr[..., 0])
    n_t = zr.shape[-1]
    _, F = model.rhs(x, zr[..., 0])
    consume(0, x, F, zr[..., 0])
    for k in range(n_t - 1):
        z0, z1 = zr[..., k], zr[..., k + 1]
        zm = 0.5 * (z0 + z1)
        with np.errstate(over="ignore", invalid="ignore"):   # a divergence is caught below
            k1, _ = model.rhs(x, z0)
            k2, _ = model.rhs(x + 0.5 * dt * k1, zm)
            k3, _ = model.rhs(x + 0.5 * dt * k2, zm)
            k4, _ = model.rhs(x + dt * k3, z1)
            x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(x)):
            bad = np.argwhere(~np.all(np.isfinite(x), axis=-1))[0]
            raise ParameterError("params", tuple(int(i) for i in bad),
                                 f"the simulation of this design (batch index) diverged at "
                                 f"t = {(k + 1) * dt:.4g} s: no RMS value is returned")
        _, F = model.rhs(x, z1)
        consume(k + 1, x, F, z1)
    return x


def nonlinear_response(layout, params=None, device=None, t=None, zr=None, *, control=None):
    """Response of one design with a real device to a road profile given as samples.

    Parameters
    ----------
    layout : str, Network or QuarterCar
        Any strut: the passive and the series strut (by structure: ``models.layouts.builtin_strut``) run their written-out models,
        every other layout, network or car its node equations
        (``isd_control.numerics.device_network``), with the device on each of its
        inerters and dampers.
    params : mapping, optional
        The quarter car's and the strut's values (scalars).
    device : Device or mapping, optional
        Default the ideal device (the linear model); one device on every inerter and damper,
        or per element: the name of an inerter or damper -> its device, ``"strut"`` -> the
        end stops
        (``isd_control.numerics.device_network.element_devices``).
    t : array_like
        Equally spaced sample times [s]; the step is their spacing.
    zr : array_like
        Road displacement [m] at `t` (linear in between).
    control : SemiActive, optional
        A semi-active law for the damper (or the series strut's inerter).

    Returns
    -------
    dict of str to ndarray
        ``body_acceleration`` [m/s²], ``suspension_working_space`` [m],
        ``dynamic_tire_load`` [N] at `t` (the car at rest on the first sample), as
        :func:`isd_control.road_response`.

    See Also
    --------
    nonlinear_monte_carlo : statistics over random roads.
    road_response : the ideal device's response to the same profile.

    Examples
    --------
    >>> import isd_control as isd
    >>> t = np.linspace(0, 2, 2001)
    >>> zr = 0.01 * np.minimum(t / 0.1, 1.0)              # a 1 cm ramp
    >>> y = nonlinear_response("series", None, Device(friction=40.0), t, zr)
    >>> bool(abs(y["suspension_working_space"][-1]) < 2e-3)
    True
    """
    model = _model(layout, check_mapping("params", params), Device() if device is None else device,
                   control)
    t = np.asarray(check_finite("t", t), dtype=float)
    zr = np.asarray(check_finite("zr", zr), dtype=float)
    if t.ndim != 1 or zr.shape != t.shape or t.size < 2 or not np.all(np.isfinite(zr)):
        raise ParameterError("zr", np.shape(zr), f"must be 1-D, finite and match t ({np.shape(t)})")
    dts = np.diff(t)
    if np.any(dts <= 0) or np.ptp(dts) > 1e-9 * dts[0] * t.size:
        raise ParameterError("t", t, "must be strictly increasing and equally spaced")
    dt = float(dts.mean())
    _check_step(model, dt)
    out = {k: np.empty(t.size) for k in ("body_acceleration", "suspension_working_space",
                                         "dynamic_tire_load")}

    def keep(k, x, F, z):
        out["body_acceleration"][k] = -F / model.ms
        out["suspension_working_space"][k] = model.deflection(x)
        out["dynamic_tire_load"][k] = model.kt * (model.wheel(x) - z)

    _integrate(model, zr[None], dt, lambda k, x, F, z: keep(k, x[0], F[0], z[0]))
    return out


@dataclass(frozen=True)
class NonlinearRMS:
    """Monte Carlo statistics of a real device on the random road.

    Attributes
    ----------
    body_acceleration, suspension_working_space, dynamic_tire_load : ndarray
        RMS values [m/s², m, N], one per design (the mean square over replicates).
    standard_error : dict
        Output -> standard error of each RMS (the replicates' spread, delta method).
    peak : dict
        Output -> the largest ``|value|`` seen [same unit], per design.
    crest_factor : dict
        Output -> peak / RMS.
    lift_off_fraction : ndarray
        Fraction of the time the dynamic tire load exceeds the static load (m_s + m_u) g
        downwards (the wheel lifts off), per design.
    stop_fraction : ndarray
        Fraction of the time beyond the end stops' travel.
    lift_off_rate, stop_rate : ndarray
        Exceedances per second: how often the wheel lifts off, and how often the deflection
        enters the end stops (the deflection passes the travel outwards), per design.
    friction_power : ndarray
        Mean power dissipated by the inerter's friction [W].
    flywheel_speed : ndarray
        RMS flywheel speed [rad/s] (2π v / p at the design's pitch; NaN without geometry).
    duration, dt : float
        Per replicate after the settling time [s]; the step [s].
    n_replicates : int

    Examples
    --------
    >>> r = nonlinear_monte_carlo("passive", duration=5.0, dt=2e-3, seed=0, n_replicates=2)
    >>> sorted(r.standard_error), r.n_replicates
    (['body_acceleration', 'dynamic_tire_load', 'suspension_working_space'], 2)
    """

    body_acceleration: np.ndarray
    suspension_working_space: np.ndarray
    dynamic_tire_load: np.ndarray
    standard_error: dict
    peak: dict
    crest_factor: dict
    lift_off_fraction: np.ndarray
    stop_fraction: np.ndarray
    lift_off_rate: np.ndarray
    stop_rate: np.ndarray
    friction_power: np.ndarray
    flywheel_speed: np.ndarray
    duration: float
    dt: float
    n_replicates: int

    def z_scores(self, reference):
        """(estimate - reference) / standard error per output, against RMS values with the
        same attributes (:func:`isd_control.h2_rms`'s)."""
        return {k: (getattr(self, k) - np.asarray(getattr(reference, k)))
                / self.standard_error[k] for k in self.standard_error}


_OUTS = ("body_acceleration", "suspension_working_space", "dynamic_tire_load")


def nonlinear_monte_carlo(layout, params=None, device=None, road=None, duration=60.0, dt=1e-3,
                          *, seed=None, n_replicates=8, settle=5.0, control=None):
    """RMS responses of designs with a real device on the random road, by simulation.

    Every design (arrays in `params`, one axis) runs on the same `n_replicates` road
    realizations (common random numbers: their differences are sharper than their values),
    all integrated together (RK4, fixed step `dt`); statistics are streamed (bounded
    memory), the first `settle` seconds of each record left out (the car starts at rest).

    Parameters
    ----------
    layout : str, Network or QuarterCar
        Any strut: the passive and the series strut (by structure: ``models.layouts.builtin_strut``) run their written-out models,
        every other layout, network or car its node equations
        (``isd_control.numerics.device_network``), with the device on each of its
        inerters and dampers.
    params : mapping, optional
        Scalars or 1-D arrays (designs) of the quarter car's and the strut's values.
    device : Device or mapping, optional
        One device on every inerter and damper, or per element (as for
        :func:`nonlinear_response`).
    road : RoadModel, optional
    duration : float
        Recorded time per replicate after settling [s].
    dt : float
        The step [s]; refused beyond the stiffest element's stability limit.
    seed : int, optional
    n_replicates : int
        >= 2 (the standard errors).
    settle : float
        [s].
    control : SemiActive, optional
        A semi-active law for the damper (or the series strut's inerter), or the ideal
        skyhook reference.

    Returns
    -------
    NonlinearRMS

    See Also
    --------
    monte_carlo_rms : the ideal (linear) device's Monte Carlo.
    linearized_friction : friction by statistical linearization on the exact route.
    nonlinear_response : one design's response to a given road profile.

    Examples
    --------
    >>> r = nonlinear_monte_carlo("series", device=Device(friction=50.0), duration=10.0,
    ...                           dt=2e-3, seed=1, n_replicates=2)
    >>> r.body_acceleration.shape, bool(r.friction_power[0] > 0)
    ((1,), True)
    """
    params = check_mapping("params", params)
    device = Device() if device is None else device
    road = RoadModel() if road is None else road
    if not isinstance(road, RoadModel):
        raise ParameterTypeError("road", road, "must be a RoadModel")
    reps = check_count("n_replicates", n_replicates, 2)
    seed = check_seed("seed", seed)
    duration = check_number("duration", duration, low=0.0, unit="s")
    dt = check_number("dt", dt, low=0.0, unit="s")
    settle = check_number("settle", settle, low=0.0, low_open=False, unit="s")
    if int(round(duration / dt)) < 1:
        # one recorded sample: no spread, no exceedance rate (they would be NaN)
        raise ParameterError("duration", duration, f"must be at least one step dt = {dt:g} s "
                             "(a record of one sample has no statistics)")
    for k, v in params.items():
        if np.size(v) == 0:
            raise ParameterError(k, v, "is an empty array: a batch needs at least one design")
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values())) if params else ()
    if len(shape) > 1:
        raise ParameterError("params", {k: np.shape(v) for k, v in params.items()},
                             "designs are one axis (1-D arrays)")
    n_d = shape[0] if shape else 1
    # the work before it starts: the steps (check_samples' MAX_SAMPLES, as every simulation)
    # and the road's samples in memory
    n_steps = (settle + duration) / dt
    check_samples(settle + duration, dt, reps * n_d)
    check_memory("duration", duration, 8 * n_d * reps * (n_steps + 1),
                 f"the road's samples at dt = {dt:g} s for {n_d} design(s) x {reps} replicates")
    batch = {k: np.broadcast_to(np.asarray(v, dtype=float), (n_d,))[:, None]
             for k, v in params.items()}
    model = _model(layout, batch, device, control)
    _check_step(model, dt)
    n0 = int(round(settle / dt))
    n_t = n0 + int(round(duration / dt)) + 1
    zr = road_samples(road, dt, n_t, (n_d, reps), seed)
    sums = {k: np.zeros((n_d, reps)) for k in _OUTS}
    peaks = {k: np.zeros(n_d) for k in _OUTS}
    lift = np.zeros((n_d, reps))
    stop = np.zeros((n_d, reps))
    power = np.zeros((n_d, reps))
    speed = np.zeros((n_d, reps))
    static = (np.asarray(model.ms) + np.asarray(model.mu)) * GRAVITY
    travel = model.device.stop_travel
    entries = {"lift": np.zeros((n_d, reps)), "stop": np.zeros((n_d, reps))}
    state = {"lift": np.zeros((n_d, reps), bool), "stop": np.zeros((n_d, reps), bool)}

    def acc(k, x, F, z):
        if k < n0:
            return
        y = {"body_acceleration": -F / model.ms,
             "suspension_working_space": model.deflection(x),
             "dynamic_tire_load": model.kt * (model.wheel(x) - z)}
        for key, val in y.items():
            sums[key] += val * val
            peaks[key] = np.maximum(peaks[key], np.max(np.abs(val), axis=-1))
        now = {"lift": y["dynamic_tire_load"] < -static,
               "stop": np.abs(y["suspension_working_space"]) > travel}
        lift[...] += now["lift"]
        stop[...] += now["stop"]
        if k > n0:                                    # an exceedance: outside now, not before
            for key in now:
                entries[key] += now[key] & ~state[key]
        for key in now:
            state[key] = now[key]
        pw, v = model.friction_terms(x, z)
        if pw is not None:
            power[...] += pw
        if v is not None:
            speed[...] += v * v

    _integrate(model, zr, dt, acc)
    n = n_t - n0
    ms = {k: s / n for k, s in sums.items()}
    rms = {k: np.sqrt(m.mean(axis=1)) for k, m in ms.items()}
    se = {k: m.std(axis=1, ddof=1) / np.sqrt(reps) / (2 * rms[k]) for k, m in ms.items()}
    p = _flywheel_pitch(as_car(layout), params, n_d)
    fly = 2 * np.pi * np.sqrt(speed.mean(axis=1) / n) / p
    return NonlinearRMS(rms["body_acceleration"], rms["suspension_working_space"],
                        rms["dynamic_tire_load"], se, peaks,
                        {k: peaks[k] / rms[k] for k in _OUTS}, lift.mean(axis=1) / n,
                        stop.mean(axis=1) / n, entries["lift"].mean(axis=1) / ((n - 1) * dt),
                        entries["stop"].mean(axis=1) / ((n - 1) * dt), power.mean(axis=1) / n,
                        fly, (n - 1) * dt, dt, reps)


def _inerters_replaced(network, make, names, select=None):
    """The network with each inerter (each with select[i] true, i counting the inerters in
    order of appearance) replaced by make(inerter, name), the names appended to `names`."""
    from ..networks.network import Bridge, Parallel, Series, bridge, parallel, series
    count = [0]

    def walk(net):
        if isinstance(net, Inerter):
            i = count[0]
            count[0] += 1
            if select is not None and not select[i]:
                return net
            names.append(f"device_{i}")
            return make(net, names[-1])
        if isinstance(net, Parallel):
            return parallel(*(walk(p) for p in net.parts))
        if isinstance(net, Series):
            return series(*(walk(p) for p in net.parts))
        if isinstance(net, Bridge):
            return bridge(*(walk(p) for p in net.parts))
        return net

    return walk(network)


def _linearized(layout, params, road, make, start, update, tol, max_iterations, select=None):
    """The fixed point of a statistical linearization applied to the strut's inerters (those
    with select[i] true; default all): make(inerter, name) its equivalent linear network (the
    element `name` carrying the equivalent value), start the values at the ideal device,
    update(loads of the elements `name`, values) the next values; damped (the map
    overshoots). Returns (the values, their elements' loads, the exact RMS, iterations, the
    equivalent strut's StrutLoads)."""
    from ..models.quarter_car import QuarterCar
    from .h2 import h2_rms
    from .loads import strut_loads
    car = as_car(layout)
    values = car.resolve(check_mapping("params", params), scalar=True)
    names = []
    net = _inerters_replaced(car.strut, make, names, select)
    if not names:
        raise ParameterError("layout", getattr(car, "name", layout), "has no inerter: the "
                             "device's friction, coupling and backlash are the inerter's")
    lin = QuarterCar(net, name=f"{car.name} (linearized)")
    fixed = {k: float(values[k]) for k in lin.parameter_names if k in values}
    eq = dict(zip(names, start))
    loads = strut_loads(lin, {**fixed, **eq}, road)
    it = 0
    for it in range(1, max_iterations + 1):
        new = update([loads[n] for n in names], [eq[n] for n in names])
        done = all(abs(a - eq[n]) <= tol * max(abs(a), 1e-300) for n, a in zip(names, new))
        eq = {n: 0.5 * (eq[n] + a) for n, a in zip(names, new)}
        loads = strut_loads(lin, {**fixed, **eq}, road)
        if done:
            break
    return ([eq[n] for n in names], [loads[n] for n in names], h2_rms(lin, {**fixed, **eq}, road),
            it, loads)


@dataclass(frozen=True)
class LinearizedFriction:
    """The statistical (equivalent) linearization of the inerters' friction.

    Attributes
    ----------
    equivalent_damping : float
        c_eq [N s/m] of the viscous damper that replaces the friction, in parallel with the
        (first) inerter: c_f + F_f sqrt(2/π) / σ_v (Coulomb friction on a Gaussian velocity
        of RMS σ_v, the smoothing neglected).
    inerter_velocity : float
        σ_v [m/s], the RMS velocity across that inerter at the fixed point.
    rms : RMSResult
        The equivalent linear car's exact RMS values (:func:`isd_control.h2_rms`).
    iterations : int
    per_inerter : tuple of (float, float)
        (c_eq, σ_v) of each inerter of the strut, in the order of its elements.

    Examples
    --------
    >>> lin = linearized_friction(device=Device())          # no friction: the linear car
    >>> lin.equivalent_damping, lin.iterations
    (0.0, 0)
    """

    equivalent_damping: float
    inerter_velocity: float
    rms: object
    iterations: int
    per_inerter: tuple = ()


def linearized_friction(params=None, device=None, road=None, *, layout="series", tol=1e-10,
                        max_iterations=200):
    """An "analytic" RMS for a strut with rubbing inerters: statistical linearization,
    c_eq = c_f + F_f sqrt(2/π) / σ_v for each inerter, solved by fixed-point iteration with
    the exact H2 route (each inerter b replaced by b ∥ c_eq: for the series strut
    k ∥ ((b ∥ c_eq) — c); σ_v by :func:`isd_control.strut_loads`).

    Parameters
    ----------
    params : mapping, optional
        The layout's values (scalars).
    device : Device or mapping
        Its ``friction`` and ``friction_viscous`` (the rest must be ideal), on every inerter;
        or per inerter by its name (as for :func:`nonlinear_monte_carlo`: inerters not named
        are ideal).
    road : RoadModel, optional
    layout : str, Network or QuarterCar
        The strut (default the paper's series strut).
    tol : float
        Relative change of c_eq at which the iteration stops.
    max_iterations : int

    Returns
    -------
    LinearizedFriction

    Examples
    --------
    >>> lin = linearized_friction(device=Device(friction=50.0))
    >>> bool(lin.equivalent_damping > 0), lin.rms.body_acceleration > 1.3
    (True, True)
    >>> len(linearized_friction(device=Device(friction=50.0), layout="parallel").per_inerter)
    1
    """
    from ..networks.network import Damper, parallel
    from .h2 import h2_rms
    from .loads import strut_loads
    device = Device() if device is None else device
    tol = check_number("tol", tol, low=0.0)            # (a scalar: [] is no tolerance)
    max_iterations = check_count("max_iterations", max_iterations, 1)
    params = check_mapping("params", params)
    car = as_car(layout)
    from collections.abc import Mapping
    if not isinstance(device, (Device, Mapping)):
        raise ParameterTypeError("device", device, "must be a Device (or a mapping of the "
                                 "strut's inerter names to Devices)")
    strut, own = element_devices(car.strut, device)
    inerters = [e for e in car.strut.elements() if isinstance(e, Inerter)]
    devices = [own(e) for e in inerters] + [strut]
    for d in devices:
        if d.backlash or not math.isinf(d.coupling) or not math.isinf(d.stop_travel) \
                or d.rebound_ratio != 1.0 or not math.isinf(d.clutch_force):
            raise ParameterError("device", device, "the linearization here is of the "
                                 "inerter's friction alone (no backlash, coupling, stops, "
                                 "clutch or asymmetry)")
    rub = [(d.friction, d.friction_viscous) for d in devices[:-1]]
    if not any(F or cf for F, cf in rub):                        # nothing to linearize
        loads = strut_loads(car, params, road)
        sig = [float(loads[k].velocity) for k in loads if loads[k].kind == "inerter"]
        if not sig:
            raise ParameterError("layout", car.name, "has no inerter: nothing rubs")
        return LinearizedFriction(0.0, sig[0], h2_rms(car, params, road), 0,
                                  tuple((0.0, v) for v in sig))

    rubbing = [bool(F or cf) for F, cf in rub]
    rub = [r for r, yes in zip(rub, rubbing) if yes]

    def closed_form(sigmas):
        return [cf + F * math.sqrt(2 / math.pi) / sg for (F, cf), sg in zip(rub, sigmas)]

    # the start: the ideal device's rubbing inerters' velocities
    ideal = strut_loads(car, params, road)
    start = closed_form([float(ideal[k].velocity) for k, yes in zip(
        [k for k in ideal if ideal[k].kind == "inerter"], rubbing) if yes])
    ce, loads, rms, it, every = _linearized(
        car, params, road, lambda el, name: parallel(el, Damper(name)), start,
        lambda lds, _: closed_form([float(ld.velocity) for ld in lds]), tol, max_iterations,
        rubbing)
    per, found = [], iter(zip(ce, loads))
    for el, yes in zip(inerters, rubbing):
        if yes:
            c, ld = next(found)
            per.append((float(c), float(ld.velocity)))
        else:                                   # an ideal inerter: its own velocity
            try:
                per.append((0.0, float(every[el.symbol].velocity)))
            except KeyError:
                per.append((0.0, math.nan))
    per = tuple(per)
    return LinearizedFriction(per[0][0], per[0][1], rms, it, per)


@dataclass(frozen=True)
class LinearizedBacklash:
    """The statistical linearization of the backlash in the inerters' coupling.

    Attributes
    ----------
    equivalent_stiffness : float
        k_eq [N/m] of the linear coupling spring that replaces the dead band (of the first
        inerter): ``k_c P(|x| > δ_b/2)`` = k_c erfc(δ_b / (2 sqrt(2) σ_x)) for a Gaussian
        relative displacement x of RMS σ_x across it (the dead band's describing function
        for random input, the smoothing neglected).
    deflection : float
        σ_x [m] at the fixed point.
    rms : RMSResult
        The equivalent linear car's exact RMS values (each inerter b replaced by
        b — k_eq: for the series strut k ∥ (b — k_eq — c)).
    iterations : int
    per_inerter : tuple of (float, float)
        (k_eq, σ_x) of each inerter of the strut, in the order of its elements.

    Examples
    --------
    >>> lin = linearized_backlash(device=Device(backlash=1e-3, coupling=2e6))
    >>> bool(0 < lin.equivalent_stiffness < 2e6)
    True
    """

    equivalent_stiffness: float
    deflection: float
    rms: object
    iterations: int
    per_inerter: tuple = ()


def linearized_backlash(params=None, device=None, road=None, *, layout="series", tol=1e-10,
                        max_iterations=200):
    """An "analytic" RMS for a strut whose inerters have backlash across their coupling:
    statistical linearization of the dead band, k_eq = k_c erfc(δ_b / (2 sqrt(2) σ_x)) for
    each inerter, solved by fixed-point iteration with the exact H2 route (each inerter b
    replaced by b — k_eq, σ_x the coupling spring's RMS deflection: its RMS force over k_eq).

    Parameters
    ----------
    params : mapping, optional
        The layout's values (scalars).
    device : Device
        Its ``backlash`` and ``coupling`` (the rest ideal), on every inerter.
    road : RoadModel, optional
    layout : str, Network or QuarterCar
        The strut (default the paper's series strut).
    tol : float
    max_iterations : int

    Returns
    -------
    LinearizedBacklash

    Examples
    --------
    >>> lin = linearized_backlash(device=Device(backlash=0.0, coupling=2e6))   # linear
    >>> lin.equivalent_stiffness
    2000000.0
    """
    from ..networks.network import Spring, series
    device = Device() if device is None else device
    if not isinstance(device, Device):
        raise ParameterTypeError("device", device, "must be a Device")
    if math.isinf(device.coupling) or device.friction or device.friction_viscous or \
            not math.isinf(device.stop_travel) or device.rebound_ratio != 1.0 or \
            not math.isinf(device.clutch_force):
        raise ParameterError("device", device, "the linearization here is of the backlash "
                             "across a finite coupling alone (no friction, stops, clutch or "
                             "asymmetry)")
    tol = check_number("tol", tol, low=0.0)            # (a scalar: [] is no tolerance)
    max_iterations = check_count("max_iterations", max_iterations, 1)
    kc, h = device.coupling, 0.5 * device.backlash

    def update(lds, keq):
        sig = [float(ld.force) / k for ld, k in zip(lds, keq)]   # the spring's RMS deflection
        return [kc * math.erfc(h / (math.sqrt(2) * x)) if h > 0 else kc for x in sig]

    n_inerters = sum(isinstance(e, Inerter) for e in as_car(layout).strut.elements())
    keq, loads, rms, it, _ = _linearized(
        layout, params, road, lambda el, name: series(el, Spring(name)), [kc] * n_inerters,
        update, tol, 1 if h == 0 else max_iterations)
    per = tuple((float(k), float(ld.force) / k) for k, ld in zip(keq, loads))
    return LinearizedBacklash(per[0][0], per[0][1], rms, it, per)
