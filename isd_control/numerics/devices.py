"""The real device's parts: the laws of friction, backlash, end stops, asymmetric damping and
a slipping clutch (:class:`Device`), and the semi-active control laws (:class:`SemiActive`).

Non-smooth laws are smoothed so that a fixed-step integrator keeps its order once its step
resolves the smoothing scales (a choice over event location, which would cost a root search
per design and step in a batch):

* Coulomb and viscous friction f(v) = F_f tanh(v/v_s) + c_f v (``friction_velocity`` v_s);
* the dead band D(x; h) of the backlash and the end stops, smoothed over a width ε
  (``smoothing``): D(x; h) = ε [softplus((x - h)/ε) - softplus((-x - h)/ε)];
* the asymmetric damper c(v) v with c(v) = c_comp + (c_reb - c_comp) σ(v/v_s) (σ the logistic
  function), c_reb/c_comp the ``rebound_ratio`` about the mean c.

The models that use them: :mod:`isd_control.numerics.nonlinear` (the passive and the paper's
series strut, written out) and ``isd_control.numerics.device_network`` (any strut network).
"""

from dataclasses import dataclass, fields
import math

import numpy as np

from ..errors import ParameterError, ParameterTypeError

__all__ = ["Device", "SemiActive", "SEMI_ACTIVE_LAWS", "deadband", "real_number"]


def real_number(name, value, kind):
    """`value` as a float, checked: ``kind`` "nonnegative" (finite, >= 0), "positive"
    (finite, > 0), "positive or inf" or "finite".

    Examples
    --------
    >>> real_number("friction", 25, "nonnegative")
    25.0
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ParameterTypeError(name, value, "must be a real number")
    v = float(value)
    ok = {"nonnegative": 0 <= v < math.inf, "positive": 0 < v < math.inf,
          "positive or inf": v > 0 and not math.isnan(v), "finite": math.isfinite(v)}[kind]
    if not ok:
        raise ParameterError(name, value, {"nonnegative": "must be >= 0 (finite)",
                                           "positive": "must be > 0 (finite)",
                                           "positive or inf": "must be > 0 (inf: none)",
                                           "finite": "must be finite"}[kind])
    return v



def deadband(x, half_width, smoothing):
    """The dead band D(x; h) smoothed over ε: 0 inside ±h, x ∓ h outside (h = 0: x itself).

    Parameters
    ----------
    x : array_like
        [m].
    half_width : float
        h [m].
    smoothing : float
        ε [m] (> 0 where h > 0).

    Examples
    --------
    >>> float(deadband(0.003, 0.001, 1e-6)), float(deadband(0.0005, 0.001, 1e-6))
    (0.002, 0.0)
    """
    if half_width == 0:
        return x
    return smoothing * (np.logaddexp(0.0, (x - half_width) / smoothing)
                        - np.logaddexp(0.0, (-x - half_width) / smoothing))


@dataclass(frozen=True)
class Device:
    """The nonlinearities of a real strut and ball-screw inerter (SI units; all 0 or inf:
    the ideal linear device).

    Parameters
    ----------
    friction : float
        Coulomb friction force of the inerter's screw and bearings F_f [N].
    friction_viscous : float
        Viscous friction c_f of the inerter [N s/m].
    friction_velocity : float
        v_s [m/s]: the smoothing of the Coulomb law (tanh(v/v_s)) and of the asymmetric
        damper.
    backlash : float
        Dead band δ_b between the screw and the flywheel [m] (needs a finite `coupling`).
    coupling : float
        Stiffness k_c of the screw and flywheel coupling [N/m] (inf: rigid).
    stop_travel : float
        End stops at ±x_max of the deflection [m] (inf: none).
    stop_stiffness : float
        k_stop of the end stops [N/m].
    rebound_ratio : float
        c_rebound / c_compression of the damper about its mean c (1: symmetric).
    smoothing : float
        ε [m]: the width over which the dead bands (backlash, stops) are smoothed.
    clutch_force : float
        F_s [N]: a slipping clutch between the screw and the flywheel transmits at most this
        force (tanh of the slip velocity over `friction_velocity`; inf: none), which limits
        the flywheel's acceleration to F_s / b (needs a rigid coupling).

    Examples
    --------
    >>> Device(friction=50.0).is_linear, Device().is_linear
    (False, True)
    """

    friction: float = 0.0
    friction_viscous: float = 0.0
    friction_velocity: float = 1e-3
    backlash: float = 0.0
    coupling: float = math.inf
    stop_travel: float = math.inf
    stop_stiffness: float = 1e6
    rebound_ratio: float = 1.0
    smoothing: float = 1e-5
    clutch_force: float = math.inf

    def __post_init__(self):
        for name in ("friction", "friction_viscous", "backlash"):
            object.__setattr__(self, name, real_number(name, getattr(self, name), "nonnegative"))
        for name in ("friction_velocity", "stop_stiffness", "rebound_ratio", "smoothing"):
            object.__setattr__(self, name, real_number(name, getattr(self, name), "positive"))
        for name in ("coupling", "stop_travel", "clutch_force"):
            object.__setattr__(self, name, real_number(name, getattr(self, name), "positive or inf"))
        if not math.isinf(self.clutch_force) and not math.isinf(self.coupling):
            raise ParameterError("clutch_force", self.clutch_force, "a clutch needs a rigid "
                                 "coupling (coupling = inf)")
        if self.backlash > 0 and math.isinf(self.coupling):
            raise ParameterError("backlash", self.backlash, "needs a finite coupling stiffness "
                                 "(the contact of screw and flywheel across the dead band)")

    @property
    def is_linear(self):
        """bool: no friction, backlash, stops or asymmetry (a rigid or linear coupling)."""
        return (self.friction == 0 and self.backlash == 0 and math.isinf(self.stop_travel)
                and self.rebound_ratio == 1.0 and math.isinf(self.clutch_force))

    def as_dict(self):
        """The parameters as a dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def friction_force(self, v):
        """The inerter's friction f(v) = F_f tanh(v/v_s) + c_f v [N] at the relative velocity
        v [m/s] of the flywheel's equivalent stroke."""
        out = self.friction_viscous * v
        if self.friction:
            out = out + self.friction * np.tanh(v / self.friction_velocity)
        return out

    def damper_force(self, c, v):
        """The (possibly asymmetric) damper's force c(v) v [N] about its mean c [N s/m]."""
        r = self.rebound_ratio
        if r == 1.0:
            return c * v
        c_reb, c_comp = 2 * c * r / (1 + r), 2 * c / (1 + r)
        s = 0.5 * (1 + np.tanh(0.5 * v / self.friction_velocity))   # logistic
        return (c_comp + (c_reb - c_comp) * s) * v

    def friction_slope(self, v):
        """df/dv [N s/m] of :meth:`friction_force`."""
        out = self.friction_viscous + 0.0 * v
        if self.friction:
            th = np.tanh(v / self.friction_velocity)
            out = out + self.friction / self.friction_velocity * (1 - th * th)
        return out

    def damper_slope(self, c, v):
        """d(c(v) v)/dv [N s/m] of :meth:`damper_force`."""
        r = self.rebound_ratio
        if r == 1.0:
            return c + 0.0 * v
        c_reb, c_comp = 2 * c * r / (1 + r), 2 * c / (1 + r)
        s = 0.5 * (1 + np.tanh(0.5 * v / self.friction_velocity))
        return c_comp + (c_reb - c_comp) * (s + v * s * (1 - s) / self.friction_velocity)

    def damper_slope_max(self, c):
        """The damper law's largest slope (about) [N s/m]: the rebound or compression side."""
        r = self.rebound_ratio
        return c * 2 * max(r, 1.0) / (1 + r)

    def stop_force(self, delta):
        """The end stops' force k_stop D(δ; x_max) [N] at the deflection δ [m] (0 without)."""
        if math.isinf(self.stop_travel):
            return 0.0
        return self.stop_stiffness * deadband(delta, self.stop_travel, self.smoothing)

    def coupling_force(self, x):
        """The coupling's force k_c D(x; δ_b/2) [N] across its stretch x [m]."""
        return self.coupling * deadband(x, 0.5 * self.backlash, self.smoothing)

    def slip_force(self, u):
        """The slipping clutch's force F_s tanh(u/v_s) [N] at the slip velocity u [m/s]."""
        return self.clutch_force * np.tanh(u / self.friction_velocity)

    def slip_slope(self, u):
        """d/du [N s/m] of :meth:`slip_force`."""
        th = np.tanh(u / self.friction_velocity)
        return self.clutch_force / self.friction_velocity * (1 - th * th)


#: The control laws of :class:`SemiActive`.
SEMI_ACTIVE_LAWS = ("skyhook", "groundhook", "inerter", "ideal skyhook", "clipped")


@dataclass(frozen=True)
class SemiActive:
    """A semi-active strut: its damper (or the series strut's inerter) set at every instant
    by a control law, within a passive range (the damper only dissipates).

    Parameters
    ----------
    law : {"skyhook", "groundhook", "inerter", "ideal skyhook"}
        ``"skyhook"``: the damper imitates a damper of `gain` from the body to the sky
        (the force c_sky v_s where the damper can give it: v_s v_c > 0, else c_min);
        ``"groundhook"``: the same on the wheel's velocity (-v_u); ``"inerter"`` (the series
        strut): the inertance b_max while the damper's velocity and the body's agree
        (v_s v_c > 0), else b_min (a choice: the inerter branch then opposes the body's
        motion), ignoring the momentum of the switch; ``"ideal skyhook"``: the linear
        reference, an active force -`gain` v_s on the body beside the passive strut (exact
        H2: :func:`skyhook_h2`); ``"clipped"`` (the passive strut): the clipped-optimal
        damper, the force u* = -f · (z_s, v_s, z_u, v_u, z_r) of an active state feedback
        `feedback` given where the damper can give it (c = -u*/v_c within c_min..c_max:
        continuous, smoothed over `velocity`, whatever `mode`).
    mode : {"on-off", "continuous"}
        On-off: c_max or c_min (b_max or b_min), switched smoothly over `velocity`;
        continuous: c = clip(gain v_s v_c / (v_c² + velocity²), c_min, c_max).
    gain : float
        c_sky (or c_ground) [N s/m].
    c_min, c_max : float
        The damper's range [N s/m], 0 <= c_min <= c_max.
    b_min, b_max : float
        The inertance's range [kg] (law ``"inerter"``), 0 < b_min <= b_max.
    velocity : float
        [m/s], the switch's smoothing.
    feedback : tuple of float
        Law ``"clipped"``: f, the active force's gains on (z_s [N/m], v_s [N s/m], z_u,
        v_u, z_r) (:func:`isd_control.semi_active_suspension` designs them).

    Examples
    --------
    >>> SemiActive("skyhook", gain=2500.0).mode
    'on-off'
    """

    law: str
    mode: str = "on-off"
    gain: float = 2500.0
    c_min: float = 300.0
    c_max: float = 4000.0
    b_min: float = 100.0
    b_max: float = 1000.0
    velocity: float = 1e-3
    feedback: tuple = ()

    def __post_init__(self):
        if not isinstance(self.law, str) or self.law not in SEMI_ACTIVE_LAWS:
            raise ParameterError("law", self.law, f"must be one of {', '.join(SEMI_ACTIVE_LAWS)}")
        if not isinstance(self.mode, str) or self.mode not in ("on-off", "continuous"):
            raise ParameterError("mode", self.mode, "must be 'on-off' or 'continuous'")
        for name in ("gain", "c_min"):
            object.__setattr__(self, name, real_number(name, getattr(self, name), "nonnegative"))
        for name in ("c_max", "b_min", "b_max", "velocity"):
            object.__setattr__(self, name, real_number(name, getattr(self, name), "positive"))
        if self.c_min > self.c_max:
            raise ParameterError("c_min", self.c_min, f"must be <= c_max = {self.c_max:g}")
        if self.b_min > self.b_max:
            raise ParameterError("b_min", self.b_min, f"must be <= b_max = {self.b_max:g}")
        if self.law == "clipped":
            f = self.feedback
            if isinstance(f, (str, bytes)) or np.shape(f) != (5,):
                raise ParameterError("feedback", f, "the clipped law needs five gains, on "
                                     "(z_s, v_s, z_u, v_u, z_r)")
            object.__setattr__(self, "feedback", tuple(
                real_number(f"feedback[{i}]", x, "finite") for i, x in enumerate(f)))
        elif self.feedback != ():
            raise ParameterError("feedback", self.feedback, f"is the clipped law's (law "
                                 f"{self.law!r} takes none)")

    def switch(self, a, b):
        """0..1: on where a b > 0 (smoothed over the square of ``velocity``)."""
        return 0.5 * (1 + np.tanh(0.5 * a * b / self.velocity ** 2))

    def damping(self, vs, vu, vc):
        """The damper's coefficient c(t) [N s/m] for the law."""
        ref = vs if self.law == "skyhook" else -vu
        if self.mode == "on-off":
            return self.c_min + (self.c_max - self.c_min) * self.switch(ref, vc)
        return np.clip(self.gain * ref * vc / (vc * vc + self.velocity ** 2), self.c_min, self.c_max)

    def clipped_damping(self, zs, vs, zu, vu, zr, vc):
        """The clipped-optimal damper's coefficient c(t) [N s/m]: -u* v_c / (v_c² + v²)
        within c_min..c_max, u* the active force on the body (law ``"clipped"``)."""
        f = self.feedback
        u = -(f[0] * zs + f[1] * vs + f[2] * zu + f[3] * vu + f[4] * zr)
        return np.clip(-u * vc / (vc * vc + self.velocity ** 2), self.c_min, self.c_max)

    def inertance(self, vs, vc):
        """The inertance b(t) [kg] for the law ``"inerter"``."""
        return self.b_min + (self.b_max - self.b_min) * self.switch(vs, vc)

