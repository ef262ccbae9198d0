"""Every series-parallel strut structure: enumeration, canonical names, reduction.

A structure is the strut k ∥ X of the main spring k and a two-terminal
series-parallel network X of springs, dampers and inerters.
:func:`enumerate_networks` lists every X of exactly n elements, once each, under
the rules of the atlas:

1. unique up to the commutativity and associativity of series and parallel;
2. irreducible: no series or parallel group holds two single elements of the same
   kind (two springs in series are one spring, and so on);
3. X adds no static stiffness: no path of springs alone joins its terminals, so
   k ∥ X keeps the static stiffness k (ride height and load unchanged);
4. at most `max_inerters` inerters.

A network is held as a *kind tree*: a leaf is ``"k"``, ``"c"`` or ``"b"``; a group
is ``("S", children)`` or ``("P", children)`` with children of the other kind of
group or leaves, in the canonical order (:func:`kind_order`). Names follow one
order: the main spring ``k`` first; then single elements (in parallel: dampers,
inerters, springs; in series: inerters, dampers, springs); then groups, smaller
first. The order keeps the paper's layouts as published (``k ∥ (b — c)`` and
``k ∥ c ∥ b``). Extra springs are ``k1, k2, ...``; a damper is ``c`` and an
inerter ``b`` when there is one of its kind, else ``c1, c2, ...``, ``b1, ...``,
numbered in that order.

Examples
--------
>>> [s.name for s in enumerate_networks(2)]
['k ∥ c ∥ b', 'k ∥ (b — c)', 'k ∥ (b — k1)', 'k ∥ (c — k1)']
"""

from dataclasses import dataclass
import functools
import itertools

import numpy as np

from ..errors import ParameterError, check_count
from .network import Bridge, Damper, Inerter, Network, Parallel, Series, Spring, parallel, series

__all__ = ["Structure", "enumerate_networks", "compact_name", "ordered_parts", "kind_order", "conducts_spring",
           "from_network", "reduce_tree", "OPEN", "SHORT", "MAX_NETWORK_ELEMENTS"]

#: Largest network :func:`enumerate_networks` builds (5,090 networks of 8 elements take
#: seconds; the count grows about fourfold per element).
MAX_NETWORK_ELEMENTS = 8

_KIND = {Spring: "k", Damper: "c", Inerter: "b"}
_LEAF_ORDER = {"P": ("c", "b", "k"), "S": ("b", "c", "k")}
_JOIN = {"P": " ∥ ", "S": " — "}
#: Results of :func:`reduce_tree` where X vanishes: an open circuit, a rigid link.
OPEN, SHORT = "open", "short"


def _size(t):
    return 1 if isinstance(t, str) else sum(_size(c) for c in t[1])


def _kinds_text(t):
    if isinstance(t, str):
        return t
    return "(" + _JOIN[t[0]].join(_kinds_text(c) for c in t[1]) + ")"


def kind_order(t, parent):
    """Sort key of a child in a group of type `parent` (``"S"`` or ``"P"``).

    Examples
    --------
    >>> sorted(["k", ("S", ("b", "c")), "c"], key=lambda t: kind_order(t, "P"))
    ['c', 'k', ('S', ('b', 'c'))]
    """
    if isinstance(t, str):
        return (0, _LEAF_ORDER[parent].index(t), "")
    return (1, _size(t), _kinds_text(t))


def _group(op, children):
    flat = []
    for c in children:
        if not isinstance(c, str) and c[0] == op:
            flat.extend(c[1])
        else:
            flat.append(c)
    return (op, tuple(sorted(flat, key=lambda t: kind_order(t, op))))


def conducts_spring(t):
    """Whether a path of springs alone joins the terminals of kind tree `t` (rule 3)."""
    if isinstance(t, str):
        return t == "k"
    if t[0] == "S":
        return all(conducts_spring(c) for c in t[1])
    return any(conducts_spring(c) for c in t[1])


def _count(t, kind):
    if isinstance(t, str):
        return int(t == kind)
    return sum(_count(c, kind) for c in t[1])


@functools.lru_cache(maxsize=None)
def _trees(n, op, max_inerters):
    """Canonical kind trees of n leaves with a root group `op` (n >= 2), rules 1, 2, 4."""
    other = "P" if op == "S" else "S"
    options = [(1, leaf) for leaf in _LEAF_ORDER[op] if leaf != "b" or max_inerters >= 1]
    for m in range(2, n):
        options += [(m, t) for t in _trees(m, other, max_inerters)]
    options.sort(key=lambda o: kind_order(o[1], op))
    out = []

    def pick(start, remaining, chosen, inerters):
        if remaining == 0:
            if len(chosen) >= 2:
                out.append((op, tuple(chosen)))
            return
        for i in range(start, len(options)):
            m, t = options[i]
            if m > remaining:
                continue
            b = _count(t, "b")
            if inerters + b > max_inerters:
                continue
            # a leaf only once in a group (rule 2); a group may repeat
            pick(i + 1 if m == 1 else i, remaining - m, chosen + [t], inerters + b)

    pick(0, n, [], 0)
    return tuple(out)


def _leaves_in_order(t):
    if isinstance(t, str):
        yield t
    else:
        for c in t[1]:
            yield from _leaves_in_order(c)


def _network(t, names):
    if isinstance(t, str):
        return {"k": Spring, "c": Damper, "b": Inerter}[t](next(names[t]))
    parts = [_network(c, names) for c in t[1]]
    return parallel(*parts) if t[0] == "P" else series(*parts)


@dataclass(frozen=True)
class Structure:
    """One strut structure k ∥ X of the atlas.

    Attributes
    ----------
    tree : str or tuple
        The kind tree of X (canonical).
    network : Network
        X with its parameter names.
    strut : Network
        k ∥ X.
    name : str
        The compact name of the strut, for example ``k ∥ (b — (c ∥ k1))``.
    parameters : tuple of str
        X's parameter names, in the canonical order.

    Examples
    --------
    >>> s = Structure.from_tree(("S", ("b", "c")))
    >>> s.name, s.parameters, s.inerters
    ('k ∥ (b — c)', ('b', 'c'), ('b',))
    """

    tree: object
    network: Network
    strut: Network
    name: str
    parameters: tuple

    @classmethod
    def from_tree(cls, tree):
        """The structure of a canonical kind tree of X (parameters named by the rule)."""
        leaves = list(_leaves_in_order(tree))
        names = {}
        for kind in "kcb":
            n = leaves.count(kind)
            if kind == "k":
                seq = [f"k{i}" for i in range(1, n + 1)]
            else:
                seq = [kind] if n == 1 else [f"{kind}{i}" for i in range(1, n + 1)]
            names[kind] = iter(seq)
        X = _network(tree, names)
        strut = parallel(Spring("k"), X)
        params = tuple(el.symbol for el in X.elements())
        return cls(tree, X, strut, compact_name(strut), params)

    @classmethod
    def named(cls, name, max_elements=4):
        """The structure of the atlas with this compact name (of up to `max_elements`
        elements, at most one inerter, as :func:`isd_control.atlas` enumerates them).

        Examples
        --------
        >>> Structure.named("k ∥ (b — c)").parameters
        ('b', 'c')
        """
        for n in range(1, check_count("max_elements", max_elements, 1) + 1):
            for s in enumerate_networks(n):
                if s.name == name:
                    return s
        raise ParameterError("name", name, f"is not a structure of up to {max_elements} "
                             "elements (names as isd_control.atlas writes them, e.g. "
                             "'k ∥ (b — c)')")

    @property
    def n_elements(self):
        """int: elements of X (the strut has one more, the main spring)."""
        return _size(self.tree)

    @property
    def kinds(self):
        """dict: parameter name -> ``"k"``, ``"c"`` or ``"b"``."""
        return {el.symbol: _KIND[type(el)] for el in self.network.elements()}

    @property
    def inerters(self):
        """tuple of str: the inerters' parameter names."""
        return tuple(p for p, k in self.kinds.items() if k == "b")

    @property
    def degree(self):
        """int: the McMillan degree of X (its admittance's, for generic element values): the
        positive-real bound of this degree holds X.

        Examples
        --------
        >>> Structure.from_tree(("S", ("b", "c"))).degree
        1
        """
        rng = np.random.default_rng(0)
        values = {k: float(10 ** rng.uniform(1, 3)) for k in self.network.symbols}
        Y = self.network.admittance(values)
        num = np.trim_zeros(np.asarray(Y.num[0][0], dtype=float), "f")
        return max(len(num), len(Y.den[0][0])) - 1

    def __str__(self):
        return self.name


def enumerate_networks(n, *, max_inerters=1):
    """Every series-parallel network X of exactly `n` elements under the atlas's rules.

    Parameters
    ----------
    n : int
        Elements of X (>= 1).
    max_inerters : int
        At most this many inerters (default 1: the eccentric device).

    Returns
    -------
    list of Structure
        The struts k ∥ X, in a fixed order (by the canonical order of X).

    Examples
    --------
    >>> [len(enumerate_networks(n)) for n in (1, 2, 3)]
    [2, 4, 10]
    """
    n = check_count("n", n, 1, MAX_NETWORK_ELEMENTS)
    max_inerters = check_count("max_inerters", max_inerters, 0)
    if n == 1:
        trees = [t for t in ("c", "b") if t != "b" or max_inerters >= 1]
    else:
        trees = [t for op in ("P", "S") for t in _trees(n, op, max_inerters)]
    trees = [t for t in trees if not conducts_spring(t)]
    return [Structure.from_tree(t) for t in trees]


def _network_tree(net):
    if type(net) in _KIND:
        return _KIND[type(net)]
    if isinstance(net, (Series, Parallel)):
        return _group("S" if isinstance(net, Series) else "P",
                      [_network_tree(p) for p in net.parts])
    raise ParameterError("network", net, "must be springs, dampers and inerters in series "
                         "and parallel (a bridge has no structure tree)")


def from_network(strut):
    """The canonical kind tree of X for a strut k ∥ X given as a Network (rules not checked).

    Examples
    --------
    >>> from isd_control import get_layout
    >>> from_network(get_layout("series").strut)
    ('S', ('b', 'c'))
    """
    t = _network_tree(strut)
    if isinstance(t, str) or t[0] != "P" or "k" not in t[1]:
        raise ParameterError("strut", strut, "must be a main spring in parallel with a network")
    rest = list(t[1])
    rest.remove("k")
    return rest[0] if len(rest) == 1 else ("P", tuple(rest))


def ordered_parts(network):
    """The parts of a series or parallel network in the canonical order of its compact name:
    a spring named ``k`` (the main spring) first, then single elements, then groups (parts
    of a nested group of the same kind taken into the outer one); a bridge's five arms in
    their order.

    Parameters
    ----------
    network : Series, Parallel or Bridge

    Returns
    -------
    list of Network

    Examples
    --------
    >>> from isd_control import get_layout
    >>> ordered_parts(get_layout("parallel").strut)
    [Spring('k'), Damper('c'), Inerter('b')]
    """
    if isinstance(network, Bridge):
        return list(network.parts)       # a bridge's arms have their places
    op = "S" if isinstance(network, Series) else "P"
    kind = type(network)
    parts, todo = [], list(network.parts)
    while todo:                          # a group nested in one of its kind: associativity
        p = todo.pop(0)
        if type(p) is kind:
            todo[:0] = list(p.parts)
        else:
            parts.append(p)

    def key(p):
        if type(p) in _KIND:
            main = isinstance(p, Spring) and p.symbol == "k"
            return (0, -1 if main else _LEAF_ORDER[op].index(_KIND[type(p)]), _natural(_label(p)))
        if isinstance(p, Bridge):                 # bridges after series-parallel groups
            return (2, sum(1 for _ in p.elements()), compact_name(p), ())
        # equal groups: by their own names (the lower numbers first, as numbered)
        return (1, sum(1 for _ in p.elements()), _kinds_text(_network_tree(p)),
                tuple(_natural(_label(el)) for el in _ordered_elements(p)))
    return sorted(parts, key=key)


def _ordered_elements(net):
    if type(net) in _KIND:
        yield net
    else:
        for p in (net.parts if isinstance(net, Bridge) else ordered_parts(net)):
            yield from _ordered_elements(p)


def _label(el):
    kind = _KIND[type(el)]                   # also the element's attribute: k, c or b
    v = getattr(el, kind)
    return v if isinstance(v, str) else f"{kind}={v:g}"


def compact_name(network):
    """The compact form of a network: ``∥`` parallel, ``—`` series, in the canonical order.

    A spring named ``k`` (the main spring) comes first in its group; then single
    elements, then groups (see the module's order; :func:`.ordered_parts`). A bridge
    (:func:`isd_control.bridge`) reads ``bridge(a1, a2; b1, b2; m)``: the path through its
    inner node a, the path through b, and the arm m between them.

    Parameters
    ----------
    network : Network

    Returns
    -------
    str

    Examples
    --------
    >>> from isd_control import get_layout
    >>> compact_name(get_layout("series").strut), compact_name(get_layout("parallel").strut)
    ('k ∥ (b — c)', 'k ∥ c ∥ b')
    """
    def text(net, top):
        if type(net) in _KIND:
            return _label(net)
        if isinstance(net, Bridge):
            a1, a2, b1, b2, mid = (text(p, True) for p in net.parts)
            return f"bridge({a1}, {a2}; {b1}, {b2}; {mid})"
        op = "S" if isinstance(net, Series) else "P"
        body = _JOIN[op].join(text(p, False) for p in ordered_parts(net))
        return body if top else f"({body})"

    return text(network, True)


def _natural(s):
    head = s.rstrip("0123456789")
    tail = s[len(head):]
    return (head, int(tail) if tail else -1)


def reduce_tree(t, replace):
    """The kind tree left when leaves open or short: `replace` maps leaf positions (in
    canonical order) to :data:`OPEN` or :data:`SHORT`. Same-kind single elements
    that end up in one group merge (two dampers in series are one damper).

    Returns
    -------
    str or tuple
        The reduced canonical tree, or :data:`OPEN` / :data:`SHORT` if X vanishes.

    Examples
    --------
    >>> reduce_tree(("S", ("b", ("P", ("c", "k")))), {1: OPEN})     # c = 0: open
    ('S', ('b', 'k'))
    """
    counter = itertools.count()

    def walk(t):
        if isinstance(t, str):
            return replace.get(next(counter), t)
        kids = [walk(c) for c in t[1]]
        kill, skip = (OPEN, SHORT) if t[0] == "S" else (SHORT, OPEN)
        if kill in kids:
            return kill
        kids = [k for k in kids if k != skip]
        if not kids:
            return skip
        if len(kids) == 1:
            return kids[0]
        g = _group(t[0], kids)
        merged, seen = [], set()
        for c in g[1]:
            if isinstance(c, str):
                if c in seen:
                    continue
                seen.add(c)
            merged.append(c)
        return merged[0] if len(merged) == 1 else _group(t[0], merged)

    return walk(t)
