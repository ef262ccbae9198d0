"""Random road input: first-order filtered white noise matched to ISO 8608.

The road displacement z_r obeys

    dz_r/dt = -a z_r + q w(t),    a = 0.111 v,

with w unit-intensity white noise (E[w(t) w(t+τ)] = δ(τ)). Its one-sided
temporal PSD is 2 q² / ((2π f)² + a²); for f ≫ a/2π it equals the ISO 8608
displacement spectrum Gq(n0) (n/n0)⁻² seen at speed v (n = f/v, n0 = 0.1
cycle/m) when

    q = π n0 √(2 Gq(n0) v)  ≈ 0.444 √(Gq v).

The paper's printed eq. (10) has the gain 0.111 · 40 √(Gq v) = 4.44 √(Gq v),
ten times larger: it contradicts both ISO 8608 and the paper's own Table 4,
which the ISO gain reproduces. It stays available as ``gain="paper_eq10"``.
"""

from dataclasses import dataclass
import functools
import math

import numpy as np

from ..errors import (ParameterError, ParameterTypeError, check_choice, check_nonnegative,
                      check_number, check_positive)
from ..paper_data import EQ10_NOISE_FACTOR, ROAD_CUTOFF

__all__ = ["RoadModel", "ISO8608_CLASSES", "ROAD_GAINS", "TwoTrackRoad", "COHERENCE_MODELS",
           "ISOTROPIC_COHERENCE_FIT", "isotropic_coherence", "MAX_SPEED", "MAX_CORNER_WAVENUMBER"]

#: Highest road speed [m/s] (3600 km/h, beyond any road vehicle): the filter's pole 0.111 v
#: and the wheelbase delay stay in the range the H2 routes and the simulations resolve
#: (the Monte Carlo at 1000 m/s: within its standard errors of the exact value, tested);
#: 10^6 m/s made the quarter car's simulation fail and 10^300 the half car's values inf.
MAX_SPEED = 1000.0

#: Largest corner wavenumber κ_c [rad/m] of :class:`TwoTrackRoad`: at it the tracks are
#: coherent to 1e-6 over the vehicle band (heave and pitch against ``"coherent"``:
#: 2e-6, measured), and beyond it the difference process's realization is rounding only
#: (κ_c = 1e300 gave NaN): use ``coherence="coherent"``.
MAX_CORNER_WAVENUMBER = 1e3

#: ISO 8608 road classes: geometric-mean Gq(n0) [m³/cycle] at n0 = 0.1 cycle/m.
ISO8608_CLASSES = {"A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6,
                   "F": 16384e-6, "G": 65536e-6, "H": 262144e-6}

#: Names of the noise-gain conventions.
ROAD_GAINS = ("iso8608", "paper_eq10")


@dataclass(frozen=True)
class RoadModel:
    """Shaping-filter random road of the paper, with the ISO 8608 noise gain.

    Parameters
    ----------
    gq : float
        Roughness Gq(n0) [m³/cycle] (class C geometric mean: 256e-6).
    v : float
        Vehicle speed [m/s].
    n0 : float
        Reference spatial frequency [cycle/m].
    cutoff : float
        Low-cut coefficient [1/m]: the filter pole is a = cutoff · v [rad/s]
        (paper: 0.111). ``0`` gives a white-noise *velocity* input, the
        classic idealization (z_r itself then has unbounded variance).
    gain : {"iso8608", "paper_eq10"}
        Noise gain q: ``"iso8608"`` is π n0 √(2 Gq v), consistent with ISO
        8608 and with the paper's tables; ``"paper_eq10"`` is the printed
        0.111 · 40 √(Gq v), ten times larger and inconsistent with the
        paper's own results.

    Examples
    --------
    >>> road = RoadModel()             # class C at 20 m/s
    >>> round(road.pole, 3), round(road.noise_gain, 6)
    (2.22, 0.031791)
    >>> RoadModel.iso8608("D", v=30).gq
    0.001024
    """

    gq: float = ISO8608_CLASSES["C"]
    v: float = 20.0
    n0: float = 0.1
    cutoff: float = ROAD_CUTOFF
    gain: str = "iso8608"

    def __post_init__(self):
        for name, check, unit in (("gq", check_positive, "m^3/cycle"), ("v", check_positive, "m/s"),
                                  ("n0", check_positive, "cycle/m"),
                                  ("cutoff", check_nonnegative, "1/m")):
            value = getattr(self, name)
            checked = check(name, value, unit)
            if np.ndim(checked) != 0:
                raise ParameterTypeError(name, value, "must be a single number (sweep roads "
                                         "with sweep(..., v=[...]) instead)")
            if name == "v" and checked > MAX_SPEED:
                raise ParameterError("v", value, f"must be at most MAX_SPEED = {MAX_SPEED:g} m/s "
                                     "(3600 km/h)")
            object.__setattr__(self, name, float(checked))
        check_choice("gain", self.gain, ROAD_GAINS)

    @classmethod
    def iso8608(cls, road_class="C", v=20.0, **kwargs):
        """Road of an ISO 8608 class (A-H, geometric-mean roughness) at speed v [m/s].

        Examples
        --------
        >>> RoadModel.iso8608("A").gq
        1.6e-05
        """
        key = str(road_class).upper()
        if key not in ISO8608_CLASSES:
            raise ParameterError("road_class", road_class,
                                 f"must be one of {', '.join(ISO8608_CLASSES)}")
        return cls(gq=ISO8608_CLASSES[key], v=v, **kwargs)

    @classmethod
    def white_velocity(cls, kappa, v=25.0, n0=0.1):
        """The literature's white-noise road velocity: two-sided roughness `kappa`
        [m³/cycle] at speed `v` [m/s] (Smith & Wang 2004: κ = 5e-7, V = 25 m/s).

        The literature's indices are 2π √(κ V) ‖T‖₂ for T the transfer function from the
        road velocity: unit-intensity noise through the gain 2π √(κ V). That is this
        class's road with no low-cut pole (``cutoff=0``) and the one-sided ISO roughness
        Gq(n0) = 2 κ / n0², since π n0 √(2 Gq v) = 2π √(κ v). (Reading κ as Gq n0²
        instead makes every RMS value √2 too small.)

        Examples
        --------
        >>> road = RoadModel.white_velocity(5e-7)
        >>> road.pole, round(road.gq, 12), bool(abs(road.noise_gain / (2 * math.pi * math.sqrt(5e-7 * 25)) - 1) < 1e-15)
        (0.0, 0.0001, True)
        """
        kappa = check_positive("kappa", kappa, "m^3/cycle")
        n0 = check_positive("n0", n0, "cycle/m")
        if np.ndim(kappa) != 0 or np.ndim(n0) != 0:
            raise ParameterTypeError("kappa", kappa, "must be a single number")
        return cls(gq=2.0 * float(kappa) / float(n0) ** 2, v=v, n0=n0, cutoff=0.0)

    @functools.cached_property
    def pole(self):
        """float: filter pole a = cutoff · v [rad/s]."""
        return self.cutoff * self.v

    @functools.cached_property
    def noise_gain(self):
        """float: q [m/s per unit white noise], see the class docstring."""
        if self.gain == "paper_eq10":
            return float(ROAD_CUTOFF * EQ10_NOISE_FACTOR * np.sqrt(self.gq * self.v))
        return float(np.pi * self.n0 * np.sqrt(2.0 * self.gq * self.v))

    @property
    def variance(self):
        """float: stationary Var(z_r) = q²/(2a) [m²] (inf for cutoff = 0)."""
        a = self.pole
        return float("inf") if a == 0 else self.noise_gain**2 / (2.0 * a)

    def transfer_function(self):
        """Shaping filter q/(s + a) from unit white noise to z_r [m], as control.TransferFunction.

        Examples
        --------
        >>> RoadModel().transfer_function().poles()
        array([-2.22+0.j])
        """
        import control
        return control.tf([self.noise_gain], [1.0, self.pole])

    def sample(self, duration, dt, *, seed=None, n_roads=None):
        """A realization of the road, exact in distribution at the sample times.

        The filter is discretized exactly: z[k+1] = φ z[k] + σ ε[k] with
        φ = exp(-a dt), σ² = q² (1 - φ²) / (2a) and ε standard normal, started
        from the stationary distribution; no Euler step on white noise.

        Parameters
        ----------
        duration : float
            Length of the record [s].
        dt : float
            Sample interval [s].
        seed : int or numpy.random.Generator, optional
            Passed to :func:`numpy.random.default_rng`.
        n_roads : int, optional
            Number of independent realizations (a leading axis).

        Returns
        -------
        t : ndarray
            Sample times [s], starting at 0.
        zr : ndarray
            Road displacement [m], shape ``t.shape`` or ``(n_roads,) + t.shape``.

        Examples
        --------
        >>> t, zr = RoadModel().sample(10.0, 0.01, seed=1)
        >>> t.shape, zr.shape
        ((1001,), (1001,))
        """
        duration = check_number("duration", duration, low=0.0, unit="s")
        dt = check_number("dt", dt, low=0.0, unit="s")
        a = self.pole
        if a == 0:
            raise ParameterError("cutoff", self.cutoff,
                                 "must be > 0 to sample a stationary road")
        n = int(np.floor(duration / dt + 1e-9)) + 1
        if n < 2:
            raise ParameterError("duration", duration, f"must be at least one step dt = {dt}")
        rng = np.random.default_rng(seed)
        shape = (n,) if n_roads is None else (int(n_roads), n)
        eps = rng.standard_normal(shape)
        phi = np.exp(-a * dt)
        sigma = self.noise_gain * np.sqrt(-np.expm1(-2.0 * a * dt) / (2.0 * a))
        x = sigma * eps
        x[..., 0] = np.sqrt(self.variance) * eps[..., 0]
        import scipy.signal                    # here: it costs ~0.7 s to import
        z = scipy.signal.lfilter([1.0], [1.0, -phi], x, axis=-1)
        return np.arange(n) * dt, z

    def psd(self, f):
        """One-sided PSD of the model road [m²/Hz] at temporal frequency f [Hz]."""
        w = 2.0 * np.pi * np.asarray(f, dtype=float)
        return 2.0 * self.noise_gain**2 / (w**2 + self.pole**2)

    def iso_psd(self, f):
        """ISO 8608 one-sided displacement PSD Gq(n0)(n/n0)⁻² seen at speed v [m²/Hz], f [Hz]."""
        n = np.asarray(f, dtype=float) / self.v
        return self.gq * (n / self.n0) ** -2 / self.v


#: The named coherence models of :class:`TwoTrackRoad` (a number is a corner wavenumber).
COHERENCE_MODELS = ("isotropic", "coherent", "independent")

#: The isotropic road's coherence x K1(x) (x = κ B, angular wavenumber times the distance of
#: the tracks) fitted by 1 / (1 + (x/β)²) in the minimax sense over x > 0: β, and the largest
#: difference ``|fit - x K1(x)|`` (tests/test_fullcar.py recomputes both).
ISOTROPIC_COHERENCE_FIT = (1.18246, 0.033)


def isotropic_coherence(x):
    """The coherence of two parallel tracks of an isotropic road with waviness w = 2.

    An isotropic Gaussian surface whose tracks have the spectrum Φ(κ) ∝ κ⁻² (ISO 8608
    with w = 2) has the two-dimensional spectrum ∝ ``|k|⁻³`` (the Abel transform), so the
    cross-spectrum of two tracks a distance B apart over the spectrum of one is

        γ(κ) = ∫ (κ² + η²)^(-3/2) cos(η B) dη / ∫ (κ² + η²)^(-3/2) dη = x K1(x),  x = κ B

    (K1 the modified Bessel function; Dodds and Robson 1973 describe roads as such surfaces).
    It is real (the surface is symmetric), 1 at x = 0 and falls like e^(-x) beyond x ~ 1.

    Parameters
    ----------
    x : array_like
        κ B: the angular wavenumber [rad/m] times the track distance [m].

    Returns
    -------
    ndarray

    Examples
    --------
    >>> round(float(isotropic_coherence(1.0)), 6)
    0.601907
    """
    from scipy.special import k1
    x = np.asarray(check_nonnegative("x", x), dtype=float)
    with np.errstate(invalid="ignore"):
        out = np.where(x > 0, x * k1(np.where(x > 0, x, 1.0)), 1.0)
    return out


@dataclass(frozen=True)
class TwoTrackRoad:
    """Left and right wheel tracks of one random road, correlated, as a rational model.

    The tracks are z_L = u + w and z_R = u - w with u (common) and w (difference) independent
    shaping-filter processes of unit white noises::

        H_u(s) = (q/√2) (s + √2 b) / ((s + a)(s + b)),    H_w(s) = (q/√2) s / ((s + a)(s + b)),

    so that each track has exactly the one-track road's spectrum q² / (ω² + a²) of
    :class:`RoadModel` (ISO 8608 with its low cut: ``|H_u|² + |H_w|² = q²/(ω² + a²)``), and
    the coherence of the tracks is ``γ(ω) = (|H_u|² - |H_w|²) / (|H_u|² + |H_w|²)``
    = b² / (ω² + b²): rational, so that the H2 route stays exact. ``coherence="isotropic"``
    takes b = β v / B for the distance B of the tracks, β of ``ISOTROPIC_COHERENCE_FIT``
    (in ``isd_control.models.road``): the isotropic
    road's coherence x K1(x) (:func:`isotropic_coherence`) to within 0.033.
    ``"coherent"`` is γ = 1 (w = 0: both tracks one profile), ``"independent"`` γ = 0
    (u and w each half the spectrum, H = (q/√2)/(s + a)); a number is the corner wavenumber
    κ_c = b / v [rad/m] itself.

    Parameters
    ----------
    road : RoadModel
        The one-track road (class, speed, low cut, noise gain); needs ``cutoff > 0``.
    coherence : {"isotropic", "coherent", "independent"} or float
        The left-right coherence model, or κ_c [rad/m] (> 0).

    Examples
    --------
    >>> tt = TwoTrackRoad(RoadModel(v=20.0))
    >>> den, nu, nw = tt.filters(track=1.5)
    >>> len(den), round(float(tt.coherence_function([0.0], track=1.5)[0]), 6)
    (3, 1.0)
    """

    road: RoadModel = RoadModel()
    coherence: object = "isotropic"

    def __post_init__(self):
        if not isinstance(self.road, RoadModel):
            raise ParameterTypeError("road", self.road, "must be a RoadModel")
        if not self.road.pole > 0:
            raise ParameterError("road", self.road, "two tracks need a stationary road "
                                 "(cutoff > 0)")
        c = self.coherence
        if isinstance(c, str):
            check_choice("coherence", c, COHERENCE_MODELS)
        elif isinstance(c, bool) or np.ndim(c) != 0:
            raise ParameterTypeError("coherence", c, "must be 'isotropic', 'coherent', "
                                     "'independent' or a corner wavenumber [rad/m]")
        else:
            check_positive("coherence", c, "rad/m (a corner wavenumber)")
            if c > MAX_CORNER_WAVENUMBER:
                raise ParameterError("coherence", c, "a corner wavenumber must be at most "
                                     f"MAX_CORNER_WAVENUMBER = {MAX_CORNER_WAVENUMBER:g} rad/m "
                                     "(the tracks are coherent to 1e-6 there: use 'coherent')")
            object.__setattr__(self, "coherence", float(c))

    @property
    def v(self):
        """float: the speed [m/s]."""
        return self.road.v

    @property
    def pole(self):
        """float: the one-track filter's pole a [rad/s]."""
        return self.road.pole

    def corner(self, track):
        """b [rad/s] of the coherence b²/(ω² + b²) for tracks `track` [m] apart (inf:
        coherent, 0: independent)."""
        track = check_positive("track", track, "m")
        c = self.coherence
        if c == "coherent":
            return math.inf
        if c == "independent":
            return 0.0
        kappa = ISOTROPIC_COHERENCE_FIT[0] / track if c == "isotropic" else c
        return kappa * self.road.v

    def filters(self, track):
        """The common and difference filters over one denominator.

        Parameters
        ----------
        track : float
            The distance of the tracks [m] (the car's track width).

        Returns
        -------
        den : ndarray
            (s + a)(s + b), or s + a for the coherent and independent cases.
        num_u, num_w : ndarray
            H_u = num_u / den, H_w = num_w / den (num_w zero for coherent tracks).
        """
        a, q = self.road.pole, self.road.noise_gain
        b = self.corner(track)
        h = q / math.sqrt(2.0)
        if b == math.inf:
            return np.array([1.0, a]), np.array([q]), np.array([0.0])
        if b == 0.0:
            return np.array([1.0, a]), np.array([h]), np.array([h])
        return (np.array([1.0, a + b, a * b]), np.array([h, h * math.sqrt(2.0) * b]),
                np.array([h, 0.0]))

    def modal_filters(self, track):
        """The common and difference filters in modal form, for one track distance or a
        batch: H_σ(s) = Σ_j r_σj / (s - μ_j).

        Parameters
        ----------
        track : float or ndarray
            The distance of the tracks [m].

        Returns
        -------
        poles : ndarray, (..., m)
            μ_j [rad/s]: -a and -b (m = 2), or -a alone for coherent and independent tracks.
        residues : list of ndarray, (..., m)
            r_u, r_w: the common and the difference process (r_w zero for coherent tracks).
        """
        a, q = self.road.pole, self.road.noise_gain
        h = q / math.sqrt(2.0)
        track = np.asarray(check_positive("track", track, "m"), dtype=float)
        c = self.coherence
        if c in ("coherent", "independent"):
            poles = np.full(track.shape + (1,), -a)
            if c == "coherent":
                return poles, [np.full_like(poles, q), np.zeros_like(poles)]
            return poles, [np.full_like(poles, h), np.full_like(poles, h)]
        b = self.corner(track) + 0 * track          # one value per track distance
        # (s + √2 b)/((s + a)(s + b)) and s/((s + a)(s + b)) by partial fractions
        r_u = np.stack([h * (math.sqrt(2.0) * b - a) / (b - a), h * (b - math.sqrt(2.0) * b) / (b - a)], -1)
        r_w = np.stack([h * (-a) / (b - a), h * b / (b - a)], -1)
        return np.stack([np.full_like(b, -a), -b], -1), [r_u, r_w]

    def coherence_function(self, omega, track):
        """γ(ω) = b² / (ω² + b²) of the model at `omega` [rad/s]."""
        w = np.asarray(check_nonnegative("omega", omega, "rad/s"), dtype=float)
        b = self.corner(track)
        if b == math.inf:
            return np.ones_like(w)
        return b * b / (w * w + b * b) if b > 0 else np.where(w == 0, 1.0, 0.0)
