"""The enumeration of strut structures: complete, no duplicates, canonical names, reduction."""

import itertools

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.atlas import structure_car
from isd_control import Damper, Inerter, Spring, parallel, series
from isd_control.networks.structures import (OPEN, SHORT, Structure, compact_name, conducts_spring,
                                    enumerate_networks, from_network, reduce_tree)

KIND = {"k": Spring("k"), "c": Damper("c"), "b": Inerter("b")}


def _shapes(n):
    """Every ordered binary tree with n leaves (leaves as None)."""
    if n == 1:
        yield None
        return
    for m in range(1, n):
        for left in _shapes(m):
            for right in _shapes(n - m):
                yield (left, right)


def _build(shape, ops, kinds):
    """A Network from a binary tree shape, its internal ops and its leaf kinds (in order)."""
    if shape is None:
        return KIND[next(kinds)]
    op = next(ops)
    a, b = _build(shape[0], ops, kinds), _build(shape[1], ops, kinds)
    return series(a, b) if op == "S" else parallel(a, b)


def _key_ok(key, max_inerters):
    """The atlas's rules checked on the package's canonical key (independently of the
    enumeration code): no group with two single elements of one kind, no spring path,
    inerters counted."""
    def leaves_ok(k):
        if k[0] in ("Spring", "Damper", "Inerter"):
            return True
        single = [c[0] for c in k[1] if c[0] in ("Spring", "Damper", "Inerter")]
        return len(single) == len(set(single)) and all(leaves_ok(c) for c in k[1])

    def springs(k):
        if k[0] in ("Spring", "Damper", "Inerter"):
            return k[0] == "Spring"
        if k[0] == "Series":
            return all(springs(c) for c in k[1])
        return any(springs(c) for c in k[1])

    def inerters(k):
        if k[0] in ("Spring", "Damper", "Inerter"):
            return int(k[0] == "Inerter")
        return sum(inerters(c) for c in k[1])
    return leaves_ok(key) and not springs(key) and inerters(key) <= max_inerters


def brute_force(n, max_inerters):
    """All binary trees over all labelings, canonicalized by Network.canonical_key."""
    keys = set()
    for kinds in itertools.product("kcb", repeat=n):
        if kinds.count("b") > max_inerters:
            continue
        for shape in _shapes(n):
            for ops in itertools.product("SP", repeat=n - 1):
                key = _build(shape, iter(ops), iter(kinds)).canonical_key
                if _key_ok(key, max_inerters):
                    keys.add(key)
    return keys


def kind_key(structure):
    """The canonical key of X with every element named by its kind only."""
    def net(t):
        if isinstance(t, str):
            return KIND[t]
        parts = [net(c) for c in t[1]]
        return series(*parts) if t[0] == "S" else parallel(*parts)
    return net(structure.tree).canonical_key


def test_counts_stated_in_the_issue():
    # issue 13: for one inerter the counts for n = 1, 2, 3 are 2, 4 and 10
    assert [len(enumerate_networks(n)) for n in (1, 2, 3)] == [2, 4, 10]


@pytest.mark.parametrize("n, max_inerters", [(1, 1), (2, 1), (3, 1), (4, 1), (3, 2), (4, 2),
                                             (3, 0), pytest.param(5, 1, marks=pytest.mark.slow)])
def test_enumeration_equals_the_brute_force(n, max_inerters):
    listed = [kind_key(s) for s in enumerate_networks(n, max_inerters=max_inerters)]
    assert len(listed) == len(set(listed)), "a structure is listed twice"
    assert set(listed) == brute_force(n, max_inerters)


def test_brute_force_can_fail():
    # the check is not vacuous: a rule dropped from the filter changes the set
    with_springs = set()
    for shape in _shapes(2):
        for ops in itertools.product("SP", repeat=1):
            for kinds in itertools.product("kcb", repeat=2):
                with_springs.add(_build(shape, iter(ops), iter(kinds)).canonical_key)
    assert len(with_springs) > len(brute_force(2, 1))


def test_paper_layouts_keep_their_names():
    names = {s.name for s in enumerate_networks(2)}
    assert compact_name(isd.get_layout("series").strut) == "k ∥ (b — c)" in names
    assert compact_name(isd.get_layout("parallel").strut) == "k ∥ c ∥ b" in names
    assert compact_name(isd.get_layout("passive").strut) == "k ∥ c"
    assert "k ∥ (b — (c ∥ k1))" in {s.name for s in enumerate_networks(3)}   # the issue's example


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_parameter_names_follow_the_rule(n):
    for s in enumerate_networks(n, max_inerters=2):
        kinds = s.kinds
        for kind in "kcb":
            names = [p for p in s.parameters if kinds[p] == kind]
            if kind == "k":
                expected = [f"k{i}" for i in range(1, len(names) + 1)]
            else:
                expected = [kind] if len(names) == 1 else [f"{kind}{i}" for i in
                                                           range(1, len(names) + 1)]
            assert names == expected, s.name          # numbered in the canonical order
        assert "k" not in s.parameters and s.strut.symbols[0] == "k"
        assert not conducts_spring(s.tree)            # static stiffness stays k


def _scramble(net, rng):
    """The same network with parts shuffled and regrouped at random (associativity)."""
    if isinstance(net, (Spring, Damper, Inerter)):
        return net
    parts = [_scramble(p, rng) for p in net.parts]
    rng.shuffle(parts)
    join = series if isinstance(net, isd.Series) else parallel
    while len(parts) > 2 and rng.random() < 0.5:     # nest a random pair: same network
        i = int(rng.integers(0, len(parts) - 1))
        parts[i:i + 2] = [isd.Series(tuple(parts[i:i + 2])) if join is series
                          else isd.Parallel(tuple(parts[i:i + 2]))]
    return join(*parts) if len(parts) > 1 else parts[0]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_canonical_form_against_random_reorderings(seed):
    rng = np.random.default_rng(seed)
    for n in (2, 3, 4):
        for s in enumerate_networks(n, max_inerters=2):
            other = _scramble(s.strut, rng)
            assert compact_name(other) == s.name
            assert from_network(other) == s.tree
            assert Structure.from_tree(from_network(other)).name == s.name


def test_reduce_tree():
    t = ("S", ("b", ("P", ("c", "k"))))                    # b — (c ∥ k1)
    assert reduce_tree(t, {1: OPEN}) == ("S", ("b", "k"))   # c = 0
    assert reduce_tree(t, {2: SHORT}) == "b"                # k1 rigid shorts (c ∥ k1): b alone
    assert reduce_tree(t, {0: OPEN}) == OPEN                # b = 0 opens the series
    two = ("S", ("c", ("P", ("b", ("S", ("c", "k"))))))     # c1 — (b ∥ (c2 — k1))
    assert reduce_tree(two, {1: OPEN}) == ("S", ("c", "k"))     # c1 — c2 — k1: the dampers merge


@pytest.mark.parametrize("tree, zero, reduced", [
    (("S", ("b", ("P", ("c", "k")))), "c", ("S", ("b", "k"))),
    (("P", ("c", ("S", ("b", "c")))), "c1", ("S", ("b", "c"))),
    (("S", ("c", ("P", ("c", "b")))), "c2", ("S", ("c", "b"))),
])
def test_an_open_element_is_exactly_the_smaller_structure(tree, zero, reduced):
    # physical check of the reduction rule: the larger car with the element at 0 has the
    # RMS values of the smaller car (the zero branch vanishes exactly in the model)
    big, small = Structure.from_tree(tree), Structure.from_tree(reduced)
    values = {p: 700.0 + 300.0 * i for i, p in enumerate(big.parameters)}
    values["k1" if "k1" in values else "x"] = 30000.0
    values.pop("x", None)
    values[zero] = 0.0
    r_big = isd.h2_rms(structure_car(big), values).as_array()
    # the remaining values, renamed in the smaller structure's canonical order
    kept = [p for p in big.parameters if p != zero]
    kinds = big.kinds
    mapping = {}
    for kind in "kcb":
        src = [p for p in kept if kinds[p] == kind]
        dst = [p for p in small.parameters if small.kinds[p] == kind]
        mapping.update(zip(dst, src))
    r_small = isd.h2_rms(structure_car(small), {d: values[s] for d, s in mapping.items()}).as_array()
    np.testing.assert_allclose(r_big, r_small, rtol=1e-12)


def test_bad_input():
    with pytest.raises(isd.ParameterError, match="'n'"):
        enumerate_networks(0)
    with pytest.raises(isd.ParameterTypeError, match="max_inerters"):
        enumerate_networks(2, max_inerters=1.5)
    with pytest.raises(isd.ParameterError, match="strut"):
        from_network(series(Spring("k"), Damper("c")))
