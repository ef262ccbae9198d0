"""Schematic drawings of strut networks, the way papers draw them.

Springs as zigzags, dampers as dashpots (a piston in an open cylinder), inerters as
a rod driving a flywheel in a closed housing; series parts stacked between the body
(top) and the wheel (bottom), parallel parts side by side between two bars. A bridge
is drawn as its two paths side by side between two bars with its middle arm in a column
between them, wired from the left path's inner node down to the right path's.
:func:`network_layout` computes the drawing as data (line segments and labels);
:func:`network_plot` draws it and returns the matplotlib objects.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterTypeError, check_flag
from ..networks.network import Bridge, Damper, Inerter, Network, Series, Spring
from ..networks.structures import compact_name, ordered_parts

__all__ = ["NetworkLayout", "network_layout", "network_plot"]

_BAR = 0.2          # height of a parallel group's bar zone
_HALF = 0.2         # half width of a symbol


@dataclass(frozen=True)
class NetworkLayout:
    """A network drawing as data.

    Attributes
    ----------
    segments : list of ((x0, y0), (x1, y1))
        Line segments (unit: one element is 1 high).
    labels : list of (x, y, text)
        Parameter names beside their symbols.
    width, height : float
        Extent: x in [-width/2, width/2], y in [-height, 0].
    thick : list of ((x0, y0), (x1, y1))
        Segments drawn heavier (an inerter's flywheel).
    """

    segments: list
    labels: list
    width: float
    height: float
    thick: list


def _bridge_geometry(net):
    """(widths of the three columns, depth of node a, depth of node b, inner height)."""
    (wa1, ha1), (wa2, ha2), (wb1, hb1), (wb2, hb2), (wm, hm) = (_size(p) for p in net.parts)
    da = max(ha1, hb1 - hm)              # node a, then the middle arm, then node b below it
    db = da + hm
    return (max(wa1, wa2), wm, max(wb1, wb2)), da, db, max(da + ha2, db + hb2)


def _size(net):
    if isinstance(net, (Spring, Damper, Inerter)):
        return 1.0, 1.0
    if isinstance(net, Bridge):
        widths, _, _, inner = _bridge_geometry(net)
        return sum(widths), inner + 2 * _BAR
    sizes = [_size(p) for p in ordered_parts(net)]
    if isinstance(net, Series):
        return max(w for w, _ in sizes), sum(h for _, h in sizes)
    return sum(w for w, _ in sizes), max(h for _, h in sizes) + 2 * _BAR


def _element(el, x, y, seg, thick, labels):
    """Symbol of one element between y and y - 1, centred at x."""
    lead = 0.25
    seg.append(((x, y), (x, y - lead)))
    seg.append(((x, y - 1 + lead), (x, y - 1)))
    top, bot = y - lead, y - 1 + lead
    if isinstance(el, Spring):
        n = 6
        ys = np.linspace(top, bot, n + 1)
        xs = [x] + [x + (_HALF * 0.8 if i % 2 else -_HALF * 0.8) for i in range(1, n)] + [x]
        seg.extend(((xs[i], ys[i]), (xs[i + 1], ys[i + 1])) for i in range(n))
        name = el.k
    elif isinstance(el, Damper):
        mid = (top + bot) / 2
        seg.append(((x, top), (x, mid + 0.05)))                      # rod
        seg.append(((x - _HALF * 0.6, mid + 0.05), (x + _HALF * 0.6, mid + 0.05)))   # piston
        seg.append(((x - _HALF, top - 0.08), (x - _HALF, bot)))      # cylinder, open on top
        seg.append(((x + _HALF, top - 0.08), (x + _HALF, bot)))
        seg.append(((x - _HALF, bot), (x + _HALF, bot)))
        name = el.c
    else:
        mid = (top + bot) / 2
        seg.append(((x, top), (x, mid + 0.12)))                      # rod into the housing
        box = [(x - _HALF, top - 0.05), (x + _HALF, top - 0.05), (x + _HALF, bot),
               (x - _HALF, bot), (x - _HALF, top - 0.05)]
        seg.extend((box[i], box[i + 1]) for i in range(4))
        thick.append(((x - _HALF * 0.7, mid), (x + _HALF * 0.7, mid)))  # the flywheel
        seg.append(((x, mid + 0.12), (x, mid)))
        name = el.b
    labels.append((x + _HALF + 0.05, (top + bot) / 2,
                   name if isinstance(name, str) else f"{name:g}"))


def _draw(net, x, y, height, seg, thick, labels):
    """Draw `net` centred at x from y down to y - height (stretched with plain lines)."""
    w, h = _size(net)
    if isinstance(net, (Spring, Damper, Inerter)):
        pad = (height - 1.0) / 2
        seg.append(((x, y), (x, y - pad)))
        _element(net, x, y - pad, seg, thick, labels)
        seg.append(((x, y - pad - 1.0), (x, y - height)))
        return
    if isinstance(net, Bridge):
        _draw_bridge(net, x, y, height, seg, thick, labels)
        return
    parts = ordered_parts(net)
    if isinstance(net, Series):
        pad = (height - h) / 2
        seg.append(((x, y), (x, y - pad)))
        yy = y - pad
        for p in parts:
            ph = _size(p)[1]
            _draw(p, x, yy, ph, seg, thick, labels)
            yy -= ph
        seg.append(((x, yy), (x, y - height)))
        return
    left = x - w / 2
    centres = []
    for p in parts:
        pw = _size(p)[0]
        centres.append(left + pw / 2)
        left += pw
    seg.append(((x, y), (x, y - _BAR / 2)))
    seg.append(((x, y - height + _BAR / 2), (x, y - height)))
    seg.append(((centres[0], y - _BAR / 2), (centres[-1], y - _BAR / 2)))
    seg.append(((centres[0], y - height + _BAR / 2), (centres[-1], y - height + _BAR / 2)))
    for c, p in zip(centres, parts):
        seg.append(((c, y - _BAR / 2), (c, y - _BAR)))
        seg.append(((c, y - height + _BAR), (c, y - height + _BAR / 2)))
        _draw(p, c, y - _BAR, height - 2 * _BAR, seg, thick, labels)


def _draw_bridge(net, x, y, height, seg, thick, labels):
    (wa, wm, wb), da, db, _ = _bridge_geometry(net)
    a1, a2, b1, b2, mid = net.parts
    left = x - (wa + wm + wb) / 2
    xa, xm, xb = left + wa / 2, left + wa + wm / 2, left + wa + wm + wb / 2
    top, inner = y - _BAR, height - 2 * _BAR
    seg.append(((x, y), (x, y - _BAR / 2)))
    seg.append(((x, y - height + _BAR / 2), (x, y - height)))
    for yy in (y - _BAR / 2, y - height + _BAR / 2):           # the terminals' bars
        seg.append(((xa, yy), (xb, yy)))
    for c in (xa, xb):
        seg.append(((c, y - _BAR / 2), (c, top)))
        seg.append(((c, y - height + _BAR), (c, y - height + _BAR / 2)))
    _draw(a1, xa, top, da, seg, thick, labels)
    _draw(a2, xa, top - da, inner - da, seg, thick, labels)
    _draw(b1, xb, top, db, seg, thick, labels)
    _draw(b2, xb, top - db, inner - db, seg, thick, labels)
    _draw(mid, xm, top - da, db - da, seg, thick, labels)
    seg.append(((xa, top - da), (xm, top - da)))               # node a to the middle arm
    seg.append(((xm, top - db), (xb, top - db)))               # the middle arm to node b


def network_layout(network):
    """The drawing of a network as data (:class:`.NetworkLayout`).

    Parameters
    ----------
    network : Network

    Returns
    -------
    NetworkLayout

    Examples
    --------
    >>> from isd_control import get_layout
    >>> lay = network_layout(get_layout("series").strut)
    >>> lay.width, lay.height, sorted(t for _, _, t in lay.labels)
    (2.0, 2.4, ['b', 'c', 'k'])
    """
    if not isinstance(network, Network):
        raise ParameterTypeError("network", network, "must be a Network")
    w, h = _size(network)
    seg, thick, labels = [], [], []
    _draw(network, 0.0, 0.0, h, seg, thick, labels)
    return NetworkLayout(seg, labels, w, h, thick)


def network_plot(network, ax=None, *, title=None, terminals=True):
    """Draw a strut network as a schematic.

    Parameters
    ----------
    network : Network
    ax : matplotlib Axes, optional
        New figure when omitted.
    title : str, optional
        Default the network's compact name.
    terminals : bool
        Draw the body (top) and wheel (bottom) mounts.

    Returns
    -------
    fig, ax
        The matplotlib figure and axes.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from isd_control import get_layout
    >>> fig, ax = network_plot(get_layout("series").strut)
    >>> ax.get_title()
    'k ∥ (b — c)'
    """
    terminals = check_flag("terminals", terminals)
    from matplotlib.collections import LineCollection
    import matplotlib.pyplot as plt
    lay = network_layout(network)
    if ax is None:
        fig, ax = plt.subplots(figsize=(0.9 + 0.9 * lay.width, 0.6 + 1.0 * lay.height))
    else:
        fig = ax.figure
    ax.add_collection(LineCollection(lay.segments, colors="k", linewidths=1.2))
    if lay.thick:
        ax.add_collection(LineCollection(lay.thick, colors="k", linewidths=3.5))
    for x, y, text in lay.labels:
        ax.text(x, y, text, fontsize=9, va="center", ha="left")
    half = lay.width / 2
    if terminals:
        for y, name in ((0.0, "body"), (-lay.height, "wheel")):
            ax.plot([-half * 0.8 - 0.2, half * 0.8 + 0.2], [y, y], color="k", lw=3)
            ax.text(half * 0.8 + 0.25, y, name, fontsize=8, va="center", color="0.3")
    ax.set_xlim(-half - 0.3, half + 0.6)
    ax.set_ylim(-lay.height - 0.2, 0.2)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(compact_name(network) if title is None else title, fontsize=9)
    return fig, ax
