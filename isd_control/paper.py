"""The paper's published numbers, and our values beside them.

Source: "Optimal Design and Dynamic Performance Analysis of Vehicle
Suspension Employing an Eccentric Inerter" (Shock and Vibration), Tables 1-5.
"""

from types import MappingProxyType

from .h2 import h2_rms
from .inerter import inertance
from .quarter_car import OUTPUT_UNITS, OUTPUTS

__all__ = ["PAPER_DESIGNS", "PAPER_TABLE4", "PAPER_INERTANCE", "table4_comparison",
           "format_table4"]

#: Design parameters: Table 2 (series), Table 3 (parallel); passive c inferred.
PAPER_DESIGNS = MappingProxyType({
    "passive": MappingProxyType({"c": 1000.0}),
    "series": MappingProxyType({"e": 0.046, "c": 1317.0, "p": 0.015}),
    "parallel": MappingProxyType({"e": 0.0064, "c": 1959.0, "p": 0.026}),
})

#: Inertance b [kg] as printed in Tables 2-3 (eq. (2) at the rounded e, p differs).
PAPER_INERTANCE = MappingProxyType({"series": 492.0, "parallel": 117.0})

#: Table 4: RMS body acceleration [m/s²], working space [m], tyre load [N].
PAPER_TABLE4 = MappingProxyType({
    "passive": MappingProxyType({"body_acceleration": 1.3096, "suspension_working_space": 0.0130,
                                 "dynamic_tire_load": 900.47}),
    "series": MappingProxyType({"body_acceleration": 1.2834, "suspension_working_space": 0.0117,
                                "dynamic_tire_load": 822.61}),
    "parallel": MappingProxyType({"body_acceleration": 3.0559, "suspension_working_space": 0.0093,
                                  "dynamic_tire_load": 1459.12}),
})


def table4_comparison(road=None):
    """Rows (layout, response, unit, paper, ours, difference in %) for Table 4.

    Parameters
    ----------
    road : RoadModel, optional
        Default: ISO 8608 class C at 20 m/s with the ISO noise gain.

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> rows = table4_comparison()
    >>> rows[0][:4]
    ('passive', 'body_acceleration', 'm/s^2', 1.3096)
    >>> all(abs(r[5]) < 3 for r in rows)
    True
    """
    rows = []
    for layout, published in PAPER_TABLE4.items():
        ours = h2_rms(layout, dict(PAPER_DESIGNS[layout]), road)
        for name in OUTPUTS:
            value = getattr(ours, name)
            rows.append((layout, name, OUTPUT_UNITS[name], published[name], value,
                         100.0 * (value / published[name] - 1.0)))
    return rows


def format_table4(road=None):
    """Table 4 as fixed-width text, the paper's values beside ours."""
    lines = [f"{'layout':9s} {'response':25s} {'unit':6s} {'paper':>10s} {'ours':>10s} {'diff':>8s}"]
    for layout, name, unit, paper, ours, diff in table4_comparison(road):
        lines.append(f"{layout:9s} {name:25s} {unit:6s} {paper:10.6g} {ours:10.6g} {diff:+7.2f}%")
    notes = [
        "",
        "Road: ISO 8608 class C, 20 m/s; shaping filter a = 0.111 v, gain pi n0 sqrt(2 Gq v)",
        "(the paper's printed eq. (10) gain is ten times larger and contradicts this table).",
        "Passive damping c = 1000 N s/m is inferred: the paper does not state it.",
        "Inertance from eq. (2): series b = %.1f kg (paper prints %g), parallel b = %.1f kg "
        "(paper prints %g)." % (inertance(0.046, 0.015), PAPER_INERTANCE["series"],
                                inertance(0.0064, 0.026), PAPER_INERTANCE["parallel"]),
    ]
    return "\n".join(lines + notes)
