"""Any strut network with a real device, for simulation: the quarter car's node equations.

The strut network (springs, dampers and inerters in series, in parallel and in bridges) is a
graph between the body (node 0, terminal 1: a series network's first part is at the body)
and the wheel (node 1); series connections and bridges add inner nodes. The device
(:class:`isd_control.numerics.devices.Device`) turns elements into real ones:

* each inerter gains its friction f(v) in parallel, and in series either its coupling
  (a spring k_c across the backlash's dead band) or a slipping clutch (F_s tanh(u/v_s));
* each damper the asymmetric law c(v) v (or a semi-active law's coefficient);
* the strut end stops across its two terminals.

With q the nodes' displacements (positive upwards) the node equations are

    M q'' + G(q') + H(q) = e_1 k_t z_r,

M = diag(m_s, m_u, 0, ...) plus the inerters' Laplacian, G the dampers' forces, H the
springs' (the tire's k_t on node 1). M is singular where inner nodes carry no inertia: its
null space is spanned by the indicator vectors of the inerter-connected groups of inner nodes
that reach neither mass (a structural fact, the same for every design), and along it the node
equations are constraints. A group held by a damper has its velocity solved from them (a
linear solve, or Newton's method where a nonlinear damper such as the clutch touches it); a
group held by springs alone has its displacement solved (linear springs: a projection). The
states are the displacements of every node and the velocities α in the complement U of the
null space: U^T M U α' = U^T f. With the ideal device this is the linear network exactly,
whose transfer functions are those of :class:`isd_control.QuarterCar` (tested through the
first-order-hold simulation); for the passive and the paper's series strut the written-out
models of :mod:`isd_control.numerics.nonlinear` are a second route (tested to rounding).
"""

from dataclasses import dataclass
import math

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..networks.network import Bridge, Damper, Inerter, Parallel, Series, Spring
from .devices import Device

__all__ = ["NetworkDeviceModel", "network_graph", "element_devices", "NEWTON_ITERATIONS"]

#: Newton steps (at most) for the velocities of massless nodes held by a nonlinear damper;
#: each step halves its length until the residual falls (a monotone system: the
#: dampers' forces increase with their velocities), stopping at rounding.
NEWTON_ITERATIONS = 40


def network_graph(network):
    """The elements of a strut network as edges between numbered nodes.

    Parameters
    ----------
    network : Network

    Returns
    -------
    edges : list of (Spring or Damper or Inerter, int, int)
        Each element with its two nodes (the first nearer the body, terminal 1).
    n_nodes : int
        0 the body's terminal, 1 the wheel's, inner nodes from 2.

    Examples
    --------
    >>> from isd_control import Spring, Damper, Inerter, parallel, series
    >>> edges, n = network_graph(parallel(Spring(), series(Inerter(), Damper())))
    >>> [(type(e).__name__, i, j) for e, i, j in edges], n
    ([('Spring', 0, 1), ('Inerter', 0, 2), ('Damper', 2, 1)], 3)
    """
    edges, count = [], [2]

    def new():
        count[0] += 1
        return count[0] - 1

    def walk(net, i, j):
        if isinstance(net, (Spring, Damper, Inerter)):
            edges.append((net, i, j))
        elif isinstance(net, Parallel):
            for p in net.parts:
                walk(p, i, j)
        elif isinstance(net, Series):
            nodes = [i] + [new() for _ in net.parts[1:]] + [j]
            for p, a, b in zip(net.parts, nodes, nodes[1:]):
                walk(p, a, b)
        elif isinstance(net, Bridge):
            a, b = new(), new()
            for p, (u, w) in zip(net.parts, ((i, a), (a, j), (i, b), (b, j), (a, b))):
                walk(p, u, w)
        else:                                        # pragma: no cover - Network's own kinds
            raise ParameterError("layout", net, "is not a network of springs, dampers and "
                                 "inerters")

    walk(network, 0, 1)
    return edges, count[0]


def element_devices(network, device):
    """Which device acts on which element.

    Parameters
    ----------
    network : Network
    device : Device or mapping
        One :class:`~isd_control.numerics.devices.Device` for the whole strut (on every
        inerter and damper, its end stops across the strut), or a mapping from the name
        (the parameter) of an inerter or damper to that element's device, with the key
        ``"strut"`` for the end stops; elements not named are ideal.

    Returns
    -------
    strut : Device
        The device whose end stops act across the strut.
    own : callable
        Element -> its Device.

    Examples
    --------
    >>> from isd_control import Spring, Damper, Inerter, parallel, series
    >>> net = parallel(Spring(), series(Inerter("b1"), Damper()), Inerter("b2"))
    >>> strut, own = element_devices(net, {"b1": Device(friction=30.0)})
    >>> own(Inerter("b1")).friction, own(Inerter("b2")).friction
    (30.0, 0.0)
    """
    from collections.abc import Mapping
    if isinstance(device, Device):
        inerters = [e for e in network.elements() if isinstance(e, Inerter)]
        d = device
        if not inerters and (d.friction or d.friction_viscous or d.backlash
                             or not math.isinf(d.coupling) or not math.isinf(d.clutch_force)):
            raise ParameterError("device", d, "the strut has no inerter: friction, backlash, "
                                 "coupling and clutch are the inerter's")
        return device, lambda el: device
    if not isinstance(device, Mapping):
        raise ParameterTypeError("device", device, "must be a Device or a mapping of element "
                                 "names (and 'strut') to Devices")
    kinds = {}
    for el in network.elements():
        if isinstance(el, (Inerter, Damper)) and el.symbol is not None:
            kinds[el.symbol] = "inerter" if isinstance(el, Inerter) else "damper"
    ideal = Device()
    for key, d in device.items():
        if not isinstance(d, Device):
            raise ParameterTypeError(f"device[{key!r}]", d, "must be a Device")
        if key == "strut":
            other = [k for k, v in d.as_dict().items() if v != getattr(ideal, k)
                     and k not in ("stop_travel", "stop_stiffness", "smoothing")]
            if other:
                raise ParameterError("device['strut']", d, "the strut's device has the end "
                                     "stops only (stop_travel, stop_stiffness, smoothing); "
                                     "the rest belongs to an inerter or damper by its name")
            continue
        if key not in kinds:
            raise ParameterError("device", key, f"names no inerter or damper of the strut "
                                 f"(named ones: {', '.join(sorted(kinds)) or 'none'}; "
                                 "'strut' for the end stops)")
        if not math.isinf(d.stop_travel):
            raise ParameterError(f"device[{key!r}]", d, "end stops act across the strut: give "
                                 "them under the key 'strut'")
        if kinds[key] == "damper" and (d.friction or d.friction_viscous or d.backlash
                                       or not math.isinf(d.coupling)
                                       or not math.isinf(d.clutch_force)):
            raise ParameterError(f"device[{key!r}]", d, "is a damper's: friction, backlash, "
                                 "coupling and clutch are an inerter's")
        if kinds[key] == "inerter" and d.rebound_ratio != 1.0:
            raise ParameterError(f"device[{key!r}]", d, "is an inerter's: the asymmetry "
                                 "(rebound_ratio) is a damper's")
    strut = device.get("strut", ideal)
    return strut, lambda el: device.get(el.symbol, ideal) if el.symbol is not None else ideal


def _value(el, values):
    v = el.k if isinstance(el, Spring) else el.c if isinstance(el, Damper) else el.b
    return values[v] if isinstance(v, str) else float(v)


@dataclass(frozen=True)
class _Law:
    """A nonlinear two-node element: its force as a function of its stretch (springs) or its
    relative velocity (dampers), and its largest slope (the step's stability)."""

    kind: str            # "spring" or "damper"
    i: int
    j: int
    force: object        # callable(x or v, v0, v1) -> force [N]
    slope: object        # the largest slope [N/m or N s/m], broadcast over the batch
    role: str = ""       # "friction", "clutch", "damper", "coupling", "stop"
    derivative: object = None   # callable(v, v0, v1) -> dF/dv (dampers; None: numerical)
    slope0: object = None       # the slope at rest (Newton's start; None: the largest)


def _components(n, links):
    """The connected component's label of each of n nodes joined by `links`."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    rows = [a for a, _ in links]
    cols = [b for _, b in links]
    graph = coo_matrix((np.ones(len(links)), (rows, cols)), shape=(n, n))
    return list(connected_components(graph, directed=False)[1])


class NetworkDeviceModel:
    """The quarter car with any strut network and a real device, as node equations ready
    for a fixed-step integrator over a batch (the same interface as the written-out models
    of :mod:`isd_control.numerics.nonlinear`).

    Parameters
    ----------
    network : Network
        The strut.
    values : mapping
        ``ms, mu, kt`` and the network's parameters (scalars or arrays that broadcast: the
        batch), as :meth:`isd_control.QuarterCar.resolve` gives them.
    device : Device or mapping
        One device for the whole strut, or per element (:func:`element_devices`).
    control : SemiActive, optional
        A damper law (``"skyhook"``, ``"groundhook"``: every damper of the network) or the
        ideal skyhook reference (an active force on the body).

    Examples
    --------
    >>> import isd_control as isd
    >>> from isd_control.numerics.devices import Device
    >>> car = isd.as_car("series")
    >>> m = NetworkDeviceModel(car.strut, car.resolve(), Device(friction=20.0))
    >>> m.n_states, m.n_nodes
    (6, 3)
    """

    def __init__(self, network, values, device, control=None):
        self.control = control
        self.ms, self.mu, self.kt = (np.asarray(values[k], dtype=float) for k in ("ms", "mu", "kt"))
        edges, n = network_graph(network)
        self.device, own = element_devices(network, device)
        springs, dampers, inerters, laws = [], [], [], []
        has_damper = any(isinstance(e, Damper) for e, _, _ in edges)
        if control is not None and control.law in ("skyhook", "groundhook") and not has_damper:
            raise ParameterError("control", control.law, "a semi-active damper law needs a "
                                 "damper in the strut")
        for el, i, j in edges:
            val = np.asarray(_value(el, values), dtype=float)
            d = own(el)
            if isinstance(el, Spring):
                springs.append((i, j, val))
            elif isinstance(el, Damper):
                if control is not None and control.law in ("skyhook", "groundhook"):
                    if d.rebound_ratio != 1.0:
                        raise ParameterError("control", control.law, "a semi-active law sets "
                                             "the damper's coefficient: its device must be "
                                             "symmetric (rebound_ratio 1)")
                    laws.append(_Law("damper", i, j, self._semi_active, control.c_max
                                     + 0 * val, "damper"))
                elif d.rebound_ratio != 1.0:
                    laws.append(_Law("damper", i, j,
                                     lambda v, v0, v1, c=val, d=d: d.damper_force(c, v),
                                     d.damper_slope_max(val), "damper",
                                     lambda v, v0, v1, c=val, d=d: d.damper_slope(c, v), val))
                else:
                    dampers.append((i, j, val))
            else:
                if np.any(val <= 0):
                    raise ParameterError(el.b if isinstance(el.b, str) else "b", val,
                                         "an inerter of the simulated strut must be > 0 kg "
                                         "(an inerter of 0 kg is open: leave it out)")
                if control is not None and control.law == "inerter":
                    raise ParameterError("control", control.law, "the semi-active inerter is "
                                         "built for the paper's series strut ('series')")
                a = i
                if not math.isinf(d.coupling):
                    m = n
                    n += 1
                    if d.backlash:
                        laws.append(_Law("spring", a, m,
                                         lambda x, v0, v1, d=d: d.coupling_force(x),
                                         d.coupling, "coupling"))
                    else:
                        springs.append((a, m, np.asarray(d.coupling)))
                    a = m
                elif not math.isinf(d.clutch_force):
                    m = n
                    n += 1
                    laws.append(_Law("damper", a, m, lambda u, v0, v1, d=d: d.slip_force(u),
                                     d.clutch_force / d.friction_velocity, "clutch",
                                     lambda u, v0, v1, d=d: d.slip_slope(u)))
                    a = m
                inerters.append((a, j, val))
                if d.friction or d.friction_viscous:
                    laws.append(_Law("damper", a, j, lambda v, v0, v1, d=d: d.friction_force(v),
                                     d.friction_viscous + d.friction / d.friction_velocity,
                                     "friction", lambda v, v0, v1, d=d: d.friction_slope(v)))
        d = self.device
        if not math.isinf(d.stop_travel):
            laws.append(_Law("spring", 0, 1, lambda x, v0, v1: d.stop_force(x),
                             d.stop_stiffness, "stop"))
        self.n_nodes = n
        self._warm = self._last = None
        self._laws = laws
        self._inerters = inerters
        self._build(springs, dampers, inerters, laws)

    # -- the structure and the constant matrices --------------------------------------------

    def _build(self, springs, dampers, inerters, laws):
        n = self.n_nodes
        batch = np.broadcast_shapes(self.ms.shape, self.mu.shape, self.kt.shape,
                                    *(np.shape(v) for *_, v in springs + dampers + inerters))
        self.batch = batch

        def laplacian(items, diag=()):
            L = np.zeros(batch + (n, n))
            for i, j, v in items:
                L[..., i, i] += v
                L[..., j, j] += v
                L[..., i, j] -= v
                L[..., j, i] -= v
            for i, v in diag:
                L[..., i, i] += v
            return L

        gain = (self.control.gain if self.control is not None
                and self.control.law == "ideal skyhook" else 0.0)
        self.K = laplacian(springs, [(1, self.kt)])
        self.C = laplacian(dampers, [(0, gain)])
        M = laplacian(inerters, [(0, self.ms), (1, self.mu)])
        # the massless groups: inerter-connected inner nodes reaching neither mass
        root = _components(n, [(i, j) for i, j, _ in inerters])
        groups = [g for g in dict.fromkeys(root) if g not in (root[0], root[1])]
        # held by a damper: a damper path to the masses (through other groups)
        dampers_all = [(i, j) for i, j, _ in dampers] + [(w.i, w.j) for w in laws
                                                          if w.kind == "damper"]
        held = {root[0], root[1]}
        grew = True
        while grew:
            grew = False
            for i, j in dampers_all:
                for a, b in ((root[i], root[j]), (root[j], root[i])):
                    if a in held and b not in held:
                        held.add(b)
                        grew = True
        w1 = [g for g in groups if g in held]
        w2 = [g for g in groups if g not in held]

        def indicators(gs):
            W = np.zeros((n, len(gs)))
            for col, g in enumerate(gs):
                members = [a for a in range(n) if root[a] == g]
                W[members, col] = 1.0 / math.sqrt(len(members))
            return W

        self.W1, self.W2 = indicators(w1), indicators(w2)
        W = np.hstack([self.W1, self.W2])
        # U: an orthonormal basis of the complement (the inertial directions)
        Q, _ = np.linalg.qr(np.hstack([W, np.eye(n)]))
        self.U = Q[:, W.shape[1]:n] if W.size else np.eye(n)
        MU = np.swapaxes(self.U, -1, -2) @ M @ self.U
        self.Minv = np.linalg.inv(MU)
        self.M = M
        self.P = None
        if w2:
            for w in laws:
                if w.kind == "spring" and (root[w.i] in w2 or root[w.j] in w2):
                    raise ParameterError("device", self.device, "a nonlinear spring (coupling "
                                         "with backlash) at a node held by springs alone")
            S = self.W2.T @ self.K @ self.W2
            if np.any(np.linalg.eigvalsh(S)[..., 0] <= 0):
                raise ParameterError("layout", "", "an inner node of the strut is held by "
                                     "nothing (a spring of 0 N/m)")
            # q -> q - W2 S^-1 W2^T K q: the displacements of the spring-held groups at balance
            self.P = np.eye(n) - self.W2 @ np.linalg.solve(S, self.W2.T @ self.K)
        # the damper laws across the damper-held groups (their velocities then need Newton)
        # each such law with the outer product of its direction in the groups' coordinates
        self._across = [(w, np.outer(self.W1[w.i] - self.W1[w.j], self.W1[w.i] - self.W1[w.j]))
                        for w in laws if w.kind == "damper"
                        and np.any(self.W1[w.i] != self.W1[w.j])]
        self._newton = bool(self._across)
        if w1:
            self.S1 = self.W1.T @ self.C @ self.W1
            J0 = self.W1.T @ self._stiffest_dampers() @ self.W1
            lo = np.linalg.eigvalsh(J0)[..., 0]
            if np.any(~(lo > 1e-12 * np.max(np.abs(J0), axis=(-1, -2)))):
                raise ParameterError("c", "", "an inner node of the strut moves freely: the "
                                     "damper that holds it is 0 N s/m")
            self.S1inv = None if self._newton else np.linalg.inv(self.S1)
            self._L0 = self._stiffest_dampers(at_rest=True)
            self._J0inv = np.linalg.inv(self.W1.T @ self._L0 @ self.W1)

    def _stiffest_dampers(self, at_rest=False):
        """C with every damper law at its largest slope (the stuck clutch), or at its slope
        at rest."""
        L = self.C.copy()
        for w in self._laws:
            if w.kind == "damper":
                slope = w.slope0 if at_rest and w.slope0 is not None else w.slope
                s = np.asarray(slope, dtype=float)[..., None, None]
                e = np.zeros(self.n_nodes)
                e[w.i], e[w.j] = 1.0, -1.0
                L = L + s * np.outer(e, e)
        return L

    @property
    def n_states(self):
        """int: the displacements of every node and the inertial velocities."""
        return self.n_nodes + self.U.shape[1]

    def initial(self, zr0):
        """The state at rest on the road's first sample (every node displaced by zr0)."""
        x = np.zeros(np.shape(zr0) + (self.n_states,))
        x[..., :self.n_nodes] = np.asarray(zr0)[..., None]
        return x

    # -- the right-hand side -----------------------------------------------------------------

    def _semi_active(self, v, v0, v1):
        return self.control.damping(v0, v1, v) * v

    @staticmethod
    def _mv(A, x):
        return (A @ x[..., None])[..., 0]

    def _spring_forces(self, q, zr):
        f = -self._mv(self.K, q)
        f[..., 1] += self.kt * zr
        for w in self._laws:
            if w.kind == "spring":
                F = w.force(q[..., w.i] - q[..., w.j], None, None)
                f[..., w.i] -= F
                f[..., w.j] += F
        return f

    def _damper_forces(self, v):
        f = -self._mv(self.C, v)
        for w in self._laws:
            if w.kind == "damper":
                F = w.force(v[..., w.i] - v[..., w.j], v[..., 0], v[..., 1])
                f[..., w.i] -= F
                f[..., w.j] += F
        return f

    def velocities(self, x, zr, f_spring=None):
        """The nodes' velocities for states x (the damper-held inner nodes solved)."""
        n = self.n_nodes
        q = x[..., :n] if self.P is None else self._mv(self.P, x[..., :n])
        vU = x[..., n:] @ self.U.T
        if not self.W1.size:
            return vU
        if f_spring is None:
            f_spring = self._spring_forces(q, zr)
        if not self._newton:
            beta = self._mv(self.S1inv, (f_spring - self._mv(self.C, vU)) @ self.W1)
            return vU + beta @ self.W1.T
        return self._newton_velocities(vU, f_spring)

    def _newton_velocities(self, vU, f_spring):
        W1, tol = self.W1, 1e-13
        # start: the last solution where the batch is the same (the integrator's previous
        # stage: the velocities move little), else the laws linear at their slopes at rest
        # (the stuck clutch)
        shape = vU.shape[:-1] + (W1.shape[1],)
        if self._warm is not None and self._warm.shape == shape:
            beta = self._warm
        else:
            beta = self._mv(self._J0inv, (f_spring - self._mv(self._L0, vU)) @ W1)
        scale = tol * (np.max(np.abs(f_spring), axis=-1, keepdims=True) + 1e-300)

        def residual(b):
            v = vU + b @ W1.T
            return v, (f_spring + self._damper_forces(v)) @ W1

        v, R = residual(beta)
        for _ in range(NEWTON_ITERATIONS):
            if np.all(np.abs(R) <= scale):
                break
            J = self.S1 + np.zeros(beta.shape[:-1] + self.S1.shape[-2:])
            for w, ee in self._across:
                u = v[..., w.i] - v[..., w.j]
                if w.derivative is not None:
                    s = w.derivative(u, v[..., 0], v[..., 1])
                else:
                    h = 1e-6 * (np.abs(u) + self.control.velocity)   # (semi-active)
                    s = (w.force(u + h, v[..., 0], v[..., 1])
                         - w.force(u - h, v[..., 0], v[..., 1])) / (2 * h)
                J = J + s[..., None, None] * ee
            step = R / J[..., 0] if J.shape[-1] == 1 else (np.linalg.inv(J) @ R[..., None])[..., 0]
            # the step halved until the residual falls (per batch element)
            t = np.ones(beta.shape[:-1] + (1,))
            nv, nR = residual(beta + step)
            for _ in range(8):
                worse = np.sum(nR * nR, axis=-1, keepdims=True) > np.sum(R * R, axis=-1,
                                                                         keepdims=True)
                if not np.any(worse):
                    break
                t = np.where(worse, 0.5 * t, t)
                nv, nR = residual(beta + t * step)
            stalled = np.all(np.sum(nR * nR, axis=-1) >= np.sum(R * R, axis=-1))
            beta, v, R = beta + t * step, nv, nR
            if stalled:                                  # at rounding
                break
        self._warm = beta
        return v

    def rhs(self, x, zr):
        """dx/dt and the force on the body (its acceleration -F/m_s) for states x (..., n)
        and the road's displacement zr (...)."""
        n = self.n_nodes
        q = x[..., :n] if self.P is None else self._mv(self.P, x[..., :n])
        f_spring = self._spring_forces(q, zr)
        v = self.velocities(x, zr, f_spring)
        self._last = (x, v)                  # friction_terms reads the same state's velocities
        f = f_spring + self._damper_forces(v)
        dalpha = self._mv(self.Minv, f @ self.U)
        dx = np.concatenate([v, dalpha], axis=-1)
        a0 = dalpha @ self.U[0]
        return dx, -self.ms * a0

    # -- what the statistics read ------------------------------------------------------------

    def deflection(self, x):
        """The strut's deflection z_s - z_u [m]."""
        return x[..., 0] - x[..., 1]

    def wheel(self, x):
        """The wheel's displacement z_u [m]."""
        return x[..., 1]

    def friction_terms(self, x, zr):
        """(the inerters' friction power [W], the inerter's relative velocity [m/s] where the
        strut has one inerter, else None)."""
        if not self._inerters:
            return None, None
        last = self._last
        v = last[1] if last is not None and last[0] is x else self.velocities(x, zr)
        power = 0.0
        for w in self._laws:
            if w.role == "friction":
                u = v[..., w.i] - v[..., w.j]
                power = power + w.force(u, None, None) * u
        fly = None
        if len(self._inerters) == 1:
            a, j, _ = self._inerters[0]
            fly = v[..., a] - v[..., j]
        return power, fly

    def linear_eigenvalues(self):
        """The eigenvalues of the node equations linearized about rest with every stiff
        element engaged (the laws at their largest slopes, the semi-active dampers at
        c_max): for the step's stability."""
        lin = object.__new__(NetworkDeviceModel)
        lin.__dict__.update(self.__dict__)
        lin.C = self._stiffest_dampers()
        K = self.K.copy()
        for w in self._laws:
            if w.kind == "spring":
                e = np.zeros(self.n_nodes)
                e[w.i], e[w.j] = 1.0, -1.0
                K = K + np.asarray(w.slope, dtype=float)[..., None, None] * np.outer(e, e)
        lin.K, lin._laws, lin._newton = K, [], False
        if self.W1.size:
            lin.S1 = self.W1.T @ lin.C @ self.W1
            lin.S1inv = np.linalg.inv(lin.S1)
        k = self.n_states
        cols = []
        for col in range(k):
            x = np.zeros(self.batch + (k,))
            x[..., col] = 1.0
            cols.append(lin.rhs(x, np.zeros(self.batch))[0])
        A = np.stack(cols, axis=-1)
        return np.linalg.eigvals(A).ravel()
