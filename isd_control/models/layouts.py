"""The default suspension layouts, and a registry for user layouts.

* ``"passive"``: spring k in parallel with damper c (c = 1000 N s/m by
  default, *inferred*: the paper never states it, and this value reproduces
  its passive RMS values within 2 %).
* ``"series"``: spring k in parallel with [inerter b in series with damper c],
  the paper's eq. (3)-(6); defaults are the paper's Table 2 optimum.
* ``"parallel"``: spring k, damper c and inerter b all in parallel, eq. (7)-(9);
  defaults are Table 3.

Both ISD layouts declare their inerter b an eccentric ball-screw inerter
(``eccentric="b"``), so b comes from the geometry e, p (and m, r) by eq. (2)
unless given directly; eq. (2) at the rounded e and p of Tables 2-3 gives
499.4 kg and 117.8 kg, not the printed 492 and 117 kg. The designs themselves
are data, in :mod:`isd_control.paper_data`.
"""

from ..errors import ParameterError, ParameterTypeError, check_flag, check_mapping
from ..paper_data import PAPER_DESIGNS
from ..networks.network import Damper, Inerter, Network, Spring, parallel, series
from .quarter_car import QuarterCar
from .vehicle import Vehicle

__all__ = ["LAYOUTS", "register_layout", "unregister_layout", "get_layout", "as_car", "strut_car", "as_vehicle",
           "admittance_car", "builtin_strut",
           "design_list"]

LAYOUTS = {}
#: The names of the built-in layouts (set once they are registered, at the end of this module):
#: they can be neither replaced nor removed, so that a name always means one strut.
_BUILTIN = frozenset()


def register_layout(name, strut, defaults=None, description="", *, eccentric=None,
                    replace=False):
    """Register a strut network under a name usable wherever a layout is expected.

    Parameters
    ----------
    name : str
        Layout name.
    strut : Network or QuarterCar
        The suspension network (or a complete car).
    defaults : mapping, optional
        Default parameter values for this layout (SI units).
    description : str
        One line shown in listings.
    eccentric : str or tuple of str, optional
        Inerter parameters given by the eccentric inerter's geometry (see
        :class:`QuarterCar`); default none (for a `QuarterCar`, its own).
    replace : bool
        Allow replacing an existing registration (never a built-in layout's: ``"passive"``,
        ``"series"`` and ``"parallel"`` always mean the paper's struts).

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> import isd_control as isd
    >>> car = isd.register_layout("two_dampers_demo",
    ...     isd.parallel(isd.Spring(), isd.series(isd.Spring("k2"), isd.Damper())),
    ...     defaults={"k2": 50000.0}, replace=True)
    >>> car.parameter_names
    ('ms', 'mu', 'kt', 'k', 'k2', 'c')
    >>> unregister_layout("two_dampers_demo")
    """
    replace = check_flag("replace", replace)
    if not isinstance(name, str) or not name:
        raise ParameterTypeError("name", name, "must be a non-empty string")
    if name in _BUILTIN:
        raise ParameterError("name", name, "is a built-in layout and cannot be replaced "
                             "(register the strut under a name of its own)")
    if name in LAYOUTS and not replace:
        raise ParameterError("name", name, "is already registered (pass replace=True)")
    if isinstance(strut, QuarterCar):
        car = QuarterCar(strut.strut, {**dict(strut.defaults), **check_mapping("defaults", defaults)},
                         name, description or strut.description,
                         strut.eccentric if eccentric is None else eccentric)
    else:
        car = QuarterCar(strut, defaults or {}, name, description, eccentric or ())
    LAYOUTS[name] = car
    return car


def unregister_layout(name):
    """Remove a registered layout (the three built-in layouts cannot be removed).

    Parameters
    ----------
    name : str
        A name given to :func:`register_layout`.

    Examples
    --------
    >>> import isd_control as isd
    >>> _ = isd.register_layout("tmp_demo", isd.parallel(isd.Spring(), isd.Damper()))
    >>> unregister_layout("tmp_demo"); "tmp_demo" in isd.LAYOUTS
    False
    """
    if name in _BUILTIN:
        raise ParameterError("name", name, "is a built-in layout and cannot be removed")
    if name not in LAYOUTS:
        raise ParameterError("name", name, f"is not registered; registered: {', '.join(LAYOUTS)}")
    del LAYOUTS[name]


def get_layout(name):
    """The registered :class:`QuarterCar` of a layout name.

    Parameters
    ----------
    name : str
        ``"passive"``, ``"series"``, ``"parallel"`` or a registered name.

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> get_layout("parallel").strut
    parallel(Spring('k'), Damper('c'), Inerter('b'))
    """
    try:
        return LAYOUTS[name]
    except (KeyError, TypeError):
        raise ParameterError("layout", name,
                             f"unknown layout; registered: {', '.join(LAYOUTS)}") from None


def strut_car(name, value):
    """A vehicle's strut given as a layout name, a network or a quarter car, as a
    :class:`QuarterCar` (its eccentric inerter and defaults come along).

    Parameters
    ----------
    name : str
        The vehicle's parameter that holds it (``"front"``, ``"rear"``): for the error.
    value : str, Network or QuarterCar

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> strut_car("front", "series").name
    'series'
    """
    from ..networks.positive_real import is_control_system
    if not isinstance(value, (str, Network, QuarterCar)) and not is_control_system(value):
        raise ParameterTypeError(name, value, "must be a layout name, a Network, a QuarterCar "
                                 "or a python-control TransferFunction/StateSpace (the strut's "
                                 "admittance)")
    return as_car(value)


def admittance_car(Y, *, rtol=None):
    """A quarter car whose strut is the admittance `Y`, given as a python-control system.

    The strut is Y's network of springs, dampers and inerters
    (:func:`isd_control.realize`: every analysis of a network applies, its elements' loads
    included), its float coefficients' rounding undone within `rtol`
    (:func:`isd_control.clean_rounding`). Y is the whole strut's
    force over relative velocity [N s/m], its static spring k/s included.

    Parameters
    ----------
    Y : control.TransferFunction or control.StateSpace
        SISO, continuous-time, positive real (a passive strut).
    rtol : float, optional
        Default :data:`isd_control.ROUNDING_RTOL`.

    Returns
    -------
    QuarterCar
        Named after the realized network; its ``description`` states the realization's
        agreement with Y and the rounding undone.

    Raises
    ------
    ParameterError
        Y is not positive real (no passive strut has it), or not SISO continuous-time.

    Examples
    --------
    >>> import control
    >>> s = control.tf("s")
    >>> car = admittance_car(22000 / s + 1 / (1 / (540 * s) + 1 / 1400))
    >>> car.name
    'k=22000 ∥ (b=540 — c=1400)'
    """
    from ..networks.structures import compact_name
    from ..networks.synthesis import realize
    r = realize(Y, rtol=rtol)
    if r.network is None:
        raise ParameterError("strut", Y, "is Y = 0 (no connection): the car's body would "
                             "rest on nothing")
    return QuarterCar(r.network, name=compact_name(r.network),
                      description=f"the admittance given, realized ({r.method}, {r.n_elements} "
                                  f"elements, error {r.error:.1e}, rounding undone "
                                  f"{r.rounding:.1e})")


def as_car(layout):
    """Turn a layout name, a strut network or a car into a :class:`QuarterCar`.

    Parameters
    ----------
    layout : str, Network, QuarterCar, control.TransferFunction or control.StateSpace
        A registered name, a strut network (no eccentric inerter declared), a car, or the
        strut's admittance as a python-control system (:func:`admittance_car`).

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> as_car("series").name
    'series'
    >>> from isd_control import Spring, Damper, parallel
    >>> as_car(parallel(Spring(), Damper())).parameter_names
    ('ms', 'mu', 'kt', 'k', 'c')
    """
    if isinstance(layout, QuarterCar):
        return layout
    if isinstance(layout, Network):
        return QuarterCar(layout)
    if isinstance(layout, str):
        return get_layout(layout)
    from ..networks.positive_real import is_control_system
    if is_control_system(layout):
        return admittance_car(layout)
    if isinstance(layout, Vehicle):
        raise ParameterTypeError("layout", layout, f"is a {layout.kind}; this function takes a "
                                 "quarter car (every vehicle: h2_rms, frequency_response, "
                                 "frequency_peaks, simulate, monte_carlo_rms, strut_loads, sweep, "
                                 "optimize, atlas(vehicle=))")
    raise ParameterTypeError("layout", layout, "must be a layout name, a Network, a QuarterCar or "
                             "a python-control TransferFunction/StateSpace (the strut's "
                             "admittance)")


def as_vehicle(layout):
    """Any vehicle as is (:class:`isd_control.models.vehicle.Vehicle`: a quarter car, a half car);
    a layout name or a strut network as its :class:`QuarterCar` (:func:`as_car`).

    Parameters
    ----------
    layout : str, Network or Vehicle

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> as_vehicle("series").kind, as_vehicle("series").road_inputs
    ('quarter car', ('road',))
    """
    if isinstance(layout, Vehicle):
        return layout
    return as_car(layout)


def design_list(designs):
    """Normalize a set of designs to a list of (label, layout, params) triples.

    Parameters
    ----------
    designs : sequence or dict
        Items are layout names, ``(label, layout)`` or ``(label, layout, params)``;
        a dict maps labels to a layout or to ``(layout, params)``.

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> design_list(["passive", ("soft", "passive", {"c": 500.0})])
    [('passive', 'passive', None), ('soft', 'passive', {'c': 500.0})]
    >>> design_list({"ISD": ("series", {"c": 1200.0})})
    [('ISD', 'series', {'c': 1200.0})]
    """
    if isinstance(designs, dict):
        designs = [(label, *spec) if isinstance(spec, tuple) else (label, spec)
                   for label, spec in designs.items()]
    if isinstance(designs, (str, bytes)) or not isinstance(designs, (list, tuple)):
        raise ParameterTypeError("designs", designs, "must be a list of designs (layout names, "
                                 "(label, layout) or (label, layout, params)) or a dict")
    out = []
    for d in designs:
        if isinstance(d, str):
            out.append((d, d, None))
        elif isinstance(d, (tuple, list)) and len(d) in (2, 3):
            label, layout, params = (tuple(d) + (None,))[:3]
            out.append((str(label), layout, params))
        else:
            raise ParameterTypeError("designs", d, "each design is a layout name, "
                                     "(label, layout) or (label, layout, params)")
    if not out:
        raise ParameterError("designs", designs, "needs at least one design")
    labels = [label for label, _, _ in out]
    for label in labels:
        if labels.count(label) > 1:          # results are keyed by label: one would be lost
            raise ParameterError("designs", label, "is the label of two designs; give each "
                                 "design its own label, as (label, layout, params)")
    return out


register_layout("passive", parallel(Spring("k"), Damper("c")), PAPER_DESIGNS["passive"],
                "conventional: spring k parallel damper c (c inferred, not in the paper)")
register_layout("series", parallel(Spring("k"), series(Inerter("b"), Damper("c"))),
                PAPER_DESIGNS["series"],
                "spring k parallel [inerter b series damper c], paper eq. (3)-(6), Table 2",
                eccentric="b")
register_layout("parallel", parallel(Spring("k"), Damper("c"), Inerter("b")),
                PAPER_DESIGNS["parallel"],
                "spring k, damper c and inerter b in parallel, paper eq. (7)-(9), Table 3",
                eccentric="b")
_BUILTIN = frozenset(LAYOUTS)
#: The built-in struts by canonical key (:attr:`Network.canonical_key`): the physics a strut
#: *is*, whatever it is called.
_BUILTIN_KEYS = {LAYOUTS[name].strut.canonical_key: name for name in _BUILTIN}


def builtin_strut(strut):
    """The name of the built-in layout whose strut network `strut` is (the same elements and
    names, connected alike up to order and grouping), or None.

    The written-out device models of :func:`isd_control.nonlinear_monte_carlo` are chosen by
    this, by structure, never by the name a layout was given.

    Parameters
    ----------
    strut : Network

    Returns
    -------
    str or None

    Examples
    --------
    >>> import isd_control as isd
    >>> builtin_strut(isd.parallel(isd.series(isd.Damper("c"), isd.Inerter("b")), isd.Spring("k")))
    'series'
    >>> builtin_strut(isd.parallel(isd.Damper("c"), isd.Inerter("b"))) is None
    True
    """
    return _BUILTIN_KEYS.get(strut.canonical_key)
