"""Parameter sweeps over grids of any parameters, chunked, resumable, and optionally on Dask.

``sweep("series", {"c": 1317}, e=np.linspace(0, 0.1, 201), p=np.linspace(0.005, 0.03, 201))``
evaluates the three RMS values (and the inertance b where the layout has one)
on the Cartesian grid of the axes. The grid is flattened and split into
chunks evaluated by the fast batched path; by default they run in this
process, and given a ``dask.distributed`` client they run on that cluster,
with the same result to the last bit (each point is computed by the same
elementwise operations wherever it runs). With ``store=DIR`` every finished
chunk is written to ``DIR`` atomically (write to a temporary file, then
rename), so an interrupted sweep resumes without recomputing finished chunks
and never leaves a half-written chunk behind.

Axes may be any parameter of the layout (``e, p, c, b, k, kt, ms, mu, m, r``
or a user network's names) and the road: ``v`` [m/s], ``gq`` [m³/cycle] or
``road_class`` (ISO 8608 letters).
"""

import contextlib
from dataclasses import dataclass
import os
import warnings

import numpy as np

from .._io import nearest_existing
from .._progress import Progress
from ..errors import (MAX_IN_MEMORY_BYTES, ParameterError, check_count, check_finite, check_mapping,
                      check_path)
from ..models.layouts import as_vehicle
from ..models.road import ISO8608_CLASSES, RoadModel
from ..numerics.workers import set_workers
from ..numerics.h2 import h2_rms
from .store import ChunkStore, StoreWarning

__all__ = ["SweepResult", "sweep", "check_sweep_size", "ROAD_AXES", "MAX_IN_MEMORY_BYTES",
           "WAIT_NOTICE"]

#: Axes that change the road rather than the car.
ROAD_AXES = ("v", "gq", "road_class")

#: Values a summary of a sweep reads at a time (:meth:`SweepResult.minimum`): 8 MiB of
#: float64, whatever the grid's size.
SUMMARY_BLOCK = 1 << 20


@dataclass(frozen=True)
class SweepResult:
    """Labelled result of a sweep: one array per quantity over the grid.

    Attributes
    ----------
    dims : tuple of str
        Axis names, in the order of the array axes.
    coords : dict of str to ndarray
        The values along each axis.
    data : dict of str to ndarray
        ``body_acceleration`` [m/s²], ``suspension_working_space`` [m],
        ``dynamic_tire_load`` [N] and, for each eccentric inerter whose
        inertance follows from its geometry, that inertance [kg] (``b``); each of shape ``[len(coords[d]) for d in dims]``.
    layout : str

    Examples
    --------
    >>> res = sweep("passive", c=[500.0, 1000.0, 2000.0])
    >>> res.dims, res.argmin("suspension_working_space")
    (('c',), {'c': np.float64(2000.0)})
    """

    dims: tuple
    coords: dict
    data: dict
    layout: str = ""

    def __getitem__(self, name):
        return self.data[name]

    @property
    def shape(self):
        """tuple of int: the grid shape."""
        return tuple(len(self.coords[d]) for d in self.dims)

    def argmin(self, name):
        """The grid point (dict axis -> value) where `name` is smallest (NaN ignored)."""
        _, at = self._smallest(name, finite=False)
        if at is None:
            raise ParameterError(name, "all NaN", "has no value to take the minimum of")
        return self._point(at)

    def minimum(self, name):
        """The smallest finite value of `name` and its grid point, block by block (a
        store-backed sweep's memory-mapped arrays are never read whole into memory).

        Returns
        -------
        (float, dict) or (None, dict)
            The value and the point (axis -> value); None and {} where no value is finite.

        Examples
        --------
        >>> res = sweep("passive", c=[0.0, 500.0, 2000.0])     # c = 0: unbounded, inf
        >>> res.minimum("suspension_working_space")[1]
        {'c': np.float64(2000.0)}
        """
        value, at = self._smallest(name, finite=True)
        return (None, {}) if at is None else (value, self._point(at))

    def _point(self, flat_index):
        idx = np.unravel_index(flat_index, self.shape)
        return {d: self.coords[d][i] for d, i in zip(self.dims, idx)}

    def blocks(self, name):
        """`name`'s values in C order, ``SUMMARY_BLOCK`` at a time (float arrays). A
        store's memory-mapped array is read from its file, not through the map, so that the
        pages read do not stay in the process's resident memory.

        Examples
        --------
        >>> res = sweep("passive", c=[500.0, 1000.0])
        >>> [b.shape for b in res.blocks("dynamic_tire_load")]
        [(2,)]
        """
        arr = self.data[name]
        if isinstance(arr, np.memmap) and arr.filename and arr.flags.c_contiguous:
            n, size = int(arr.size), arr.dtype.itemsize
            with open(arr.filename, "rb") as f:
                for start in range(0, n, SUMMARY_BLOCK):
                    f.seek(arr.offset + start * size)
                    yield np.fromfile(f, dtype=arr.dtype, count=min(SUMMARY_BLOCK, n - start))
            return
        flat = np.asarray(arr).reshape(-1)
        for start in range(0, flat.size, SUMMARY_BLOCK):
            yield np.asarray(flat[start:start + SUMMARY_BLOCK], dtype=float)

    def write_npz(self, f, extra=None):
        """The sweep as an ``.npz`` (``coord_<axis>`` and each quantity, plus `extra`) written
        into the binary file object `f`, each array streamed block by block (its memory
        bounded by ``SUMMARY_BLOCK``, whatever the grid).

        Examples
        --------
        >>> import io
        >>> buf = io.BytesIO()
        >>> sweep("passive", c=[500.0, 1000.0]).write_npz(buf)
        >>> sorted(np.load(io.BytesIO(buf.getvalue())).files)[:2]
        ['body_acceleration', 'coord_c']
        """
        import zipfile
        fmt = np.lib.format
        arrays = {**(extra or {}), **{f"coord_{d}": np.asarray(self.coords[d]) for d in self.dims}}
        def entry(key):                      # a fixed time stamp: the same sweep, the same bytes
            return zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))

        with zipfile.ZipFile(f, "w", zipfile.ZIP_STORED, allowZip64=True) as z:
            for key, value in arrays.items():
                with z.open(entry(key), "w", force_zip64=True) as out:
                    fmt.write_array(out, np.asarray(value), allow_pickle=False)
            for key in self.data:
                arr = self.data[key]
                header = {"descr": fmt.dtype_to_descr(np.dtype(arr.dtype)), "fortran_order": False,
                          "shape": tuple(np.shape(arr))}
                with z.open(entry(key), "w", force_zip64=True) as out:
                    fmt.write_array_header_2_0(out, header)
                    for block in self.blocks(key):
                        out.write(np.ascontiguousarray(block, dtype=arr.dtype).tobytes())

    def _smallest(self, name, finite):
        """(value, flat index) of the smallest entry (finite ones, or all but NaN), read in
        blocks of ``SUMMARY_BLOCK`` values; (None, None) where there is none."""
        best, at, start = None, None, 0
        for block in self.blocks(name):
            ok = np.isfinite(block) if finite else ~np.isnan(block)
            if ok.any():
                i = int(np.argmin(np.where(ok, block, np.inf))) if finite else int(np.nanargmin(block))
                if best is None or block[i] < best:
                    best, at = float(block[i]), start + i
            start += block.size
        return best, at

    def to_xarray(self):
        """The result as an ``xarray.Dataset`` (needs xarray installed)."""
        import xarray
        return xarray.Dataset({k: (self.dims, np.asarray(v)) for k, v in self.data.items()},
                              coords={d: self.coords[d] for d in self.dims})


def _spec(car, base, axes, road, chunk_size):
    names = list(axes)
    allowed = getattr(car, "variable_names", car.parameter_names)
    for name in names:
        if name not in allowed and name not in ROAD_AXES:
            raise ParameterError(name, axes[name], f"unknown sweep axis for layout {car.name!r}; "
                                 f"allowed: {', '.join(allowed + ROAD_AXES)}")
    coords = {}
    for name, values in axes.items():
        if name == "road_class":
            vals = np.asarray([str(v).upper() for v in np.atleast_1d(values)])
            for v in vals:
                if v not in ISO8608_CLASSES:
                    raise ParameterError("road_class", v, "must be ISO 8608 A-H")
        else:
            # booleans, strings and complex numbers refused (not cast: c=True is not 1)
            vals = np.atleast_1d(check_finite(name, values))
        if vals.ndim != 1 or vals.size == 0:
            raise ParameterError(name, values, "an axis must be a non-empty 1-D array")
        coords[name] = vals
    if "gq" in coords and "road_class" in coords:
        raise ParameterError("gq", axes["gq"], "give gq or road_class as an axis, not both")
    chunk_size = check_count("chunk_size", chunk_size, 1)
    # validate the base parameters and every axis value (each axis on its own)
    car.resolve(base, scalar=False)
    for k, v in coords.items():
        if k not in ROAD_AXES:
            car.resolve({**base, k: v}, scalar=False)
        elif k != "road_class":
            RoadModel(**{"gq" if k == "gq" else "v": float(np.min(v))})
    return {"names": names, "coords": coords, "base": dict(base), "road": road,
            "chunk_size": chunk_size, "car": car}


def _evaluate_chunk_in_one_thread(spec, start, stop):
    """:func:`_evaluate_chunk` on a Dask worker: a vehicle's batch in the task's own thread
    (the cluster's threads are its workers; the values are the same bit for bit)."""
    with set_workers(1):
        return _evaluate_chunk(spec, start, stop)


def _evaluate_chunk(spec, start, stop):
    """Values of the quantities at flattened grid points [start, stop): (n, k) array."""
    car, coords, names = spec["car"], spec["coords"], spec["names"]
    shape = tuple(len(coords[n]) for n in names)
    idx = np.unravel_index(np.arange(start, stop), shape)
    point = {n: coords[n][i] for n, i in zip(names, idx)}
    road_keys = [n for n in names if n in ROAD_AXES]
    params = {**spec["base"], **{n: point[n] for n in names if n not in ROAD_AXES}}
    extra = _reported_inertances(car, spec["base"], names)
    outputs = car.outputs
    out = np.empty((stop - start, len(outputs) + len(extra)))
    base_road = spec["road"]
    if road_keys:
        combos = np.stack([point[n] for n in road_keys], axis=1)
        uniq, inverse = np.unique(combos.astype(str), axis=0, return_inverse=True)
        groups = [(np.nonzero(inverse.ravel() == g)[0], uniq[g]) for g in range(len(uniq))]
    else:
        groups = [(np.arange(stop - start), ())]
    for rows, key in groups:
        road = base_road
        if road_keys:
            fields = {"gq": base_road.gq, "v": base_road.v}
            for n, value in zip(road_keys, key):
                if n == "road_class":
                    fields["gq"] = ISO8608_CLASSES[str(value)]
                else:
                    fields[n] = float(value)
            road = RoadModel(gq=fields["gq"], v=fields["v"], n0=base_road.n0,
                             cutoff=base_road.cutoff, gain=base_road.gain)
        sub = {k: (v[rows] if np.ndim(v) else v) for k, v in params.items()}
        res = h2_rms(car, sub, road, weighting=spec.get("weighting")).as_array()
        # one design where no car parameter varies within the group (a road axis with a
        # repeated value): broadcast over the group's rows
        out[rows, :len(outputs)] = res.reshape(-1, len(outputs))
    if extra:
        full = car.resolve(params)
        for j, b in enumerate(extra):
            out[:, len(outputs) + j] = np.broadcast_to(full[b], (stop - start,))
    return out


def _reported_inertances(car, base, names):
    """Eccentric inertances computed from swept or fixed geometry (not given directly; the
    half car's stay with its struts' parameters)."""
    return car.reported_inertances(set(base) | set(names))


def sweep(layout, base_params=None, road=None, *, chunk_size=1 << 16, client=None, store=None,
          progress=False, weighting=None, **axes):
    """RMS values (and b) over the Cartesian grid of any parameters.

    Parameters
    ----------
    layout : str, Network or QuarterCar
    base_params : mapping, optional
        Fixed parameters (paper symbols, SI units); the layout's defaults fill the rest.
    road : RoadModel, optional
        Base road (default class C, 20 m/s); ``v``, ``gq`` and ``road_class`` axes change it.
    chunk_size : int
        Grid points per chunk.
    client : dask.distributed.Client or str, optional
        Run the chunks on this cluster (a client, or a scheduler address).
    store : str or path, optional
        Directory for the chunks: finished chunks are reused on a rerun.
    progress : bool
        Progress line on stderr.
    weighting : {None, "Wk", "Wd", "We"}
        ISO 2631-1 frequency weighting of the body acceleration
        (:func:`isd_control.weighting_filter`), appended to the model exactly.
    **axes : array_like
        One 1-D array per swept parameter, e.g. ``e=np.linspace(0, 0.1, 201)``.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> import numpy as np
    >>> res = sweep("series", {"c": 1317.0}, e=np.linspace(0, 0.1, 5), p=[0.01, 0.02, 0.03])
    >>> res.dims, res.shape, sorted(res.data)
    (('e', 'p'), (5, 3), ['b', 'body_acceleration', 'dynamic_tire_load', 'suspension_working_space'])
    """
    car = as_vehicle(layout)
    if not axes:
        raise ParameterError("axes", None, "give at least one axis, e.g. e=np.linspace(0, 0.1, 11)")
    road = road if road is not None else RoadModel()
    car.check_weighting(weighting)
    spec = _spec(car, check_mapping("base_params", base_params), axes, road, chunk_size)
    spec["weighting"] = weighting
    shape = tuple(len(spec["coords"][n]) for n in spec["names"])
    total = int(np.prod(shape))
    bounds = [(s, min(s + spec["chunk_size"], total)) for s in range(0, total, spec["chunk_size"])]
    names = _quantities(spec)
    if store is not None:
        store = check_path("store", store)
    check_sweep_size(shape, len(names), store)
    st = None
    if store is not None:
        desc = _description(spec, names)
        st = ChunkStore(store, ChunkStore.fingerprint_of(desc), desc, names)
    bar = _ChunkProgress(progress, len(bounds))
    results = {}
    with contextlib.ExitStack() as stack:
        if st is None:
            todo = list(range(len(bounds)))
        else:
            stack.enter_context(st)            # ends this writer's registration, always
            done = st.completed()
            todo = [i for i in range(len(bounds)) if i not in done]
            bar.step(len(bounds) - len(todo))
        if client is not None:
            _run_dask(client, spec, bounds, todo, st, results, bar)
        else:
            _run_local(spec, bounds, todo, st, results, bar)
        if st is not None:
            _wait_for_others(spec, bounds, st, bar)
        return _assemble(spec, shape, bounds, results, st)


class _ChunkProgress:
    """Counts finished chunks on a :class:`Progress` line."""

    def __init__(self, enabled, total):
        self.bar, self.total, self.done = Progress(enabled, "sweep"), total, 0

    def step(self, n=1):
        self.done += n
        self.bar.update(f"{self.done}/{self.total} chunks, {self.bar.elapsed:.1f} s",
                        final=self.done >= self.total)


def _run_local(spec, bounds, todo, st, results, bar):
    for i in todo:
        if st is not None and not st.claim(i):
            continue                      # done meanwhile, or another live writer has it
        try:
            arr = _evaluate_chunk(spec, *bounds[i])
        except BaseException:
            if st is not None:
                st.release(i)
            raise
        if st is not None:
            st.save(i, arr)
        else:
            results[i] = arr
        bar.step()


#: Seconds a sweep waits on another writer's chunks before it says so (a StoreWarning).
WAIT_NOTICE = 10.0


def _wait_for_others(spec, bounds, st, bar, poll=0.05):
    """Chunks claimed by another writer of the same sweep: wait, or take over if it died.

    The wait polls at most once a second (every poll costs one look at each missing
    chunk); after :data:`WAIT_NOTICE` seconds it warns, naming the writers waited for.
    """
    import time
    waited, told = 0.0, False
    while True:
        done = st.completed()
        missing = [i for i in range(len(bounds)) if i not in done]
        if not missing:
            return
        progressed = False
        for i in missing:
            if st.claim(i):
                _run_local(spec, bounds, [i], st, {}, bar)
                progressed = True
        if progressed:
            continue
        if waited >= WAIT_NOTICE and not told:
            who = "; ".join(f"chunks {_span(o['chunks'])} by pid {o['pid']} on {o['host']}"
                            for o in st.claimants(missing)) or "a writer that just finished"
            warnings.warn(f"sweep store {st.path}: waiting for {len(missing)} of {len(bounds)} "
                          f"chunks claimed by another live writer of this sweep ({who})",
                          StoreWarning, stacklevel=3)
            told = True
        time.sleep(poll)
        waited += poll
        poll = min(2 * poll, 1.0)


def _span(chunks):
    """Chunk numbers for a message: '3, 4, 9' or '3 .. 250 (17)'."""
    return ", ".join(map(str, chunks)) if len(chunks) <= 4 else \
        f"{chunks[0]} .. {chunks[-1]} ({len(chunks)})"


def _run_dask(client, spec, bounds, todo, st, results, bar):
    from distributed import Client, as_completed
    own = None
    if isinstance(client, str):
        client = own = Client(client)
    try:
        if st is not None:
            todo = [i for i in todo if st.claim(i)]
        futures = {client.submit(_evaluate_chunk_in_one_thread, spec, *bounds[i], pure=False): i
                   for i in todo}
        try:
            for fut in as_completed(futures):
                i = futures[fut]
                arr = fut.result()
                if st is not None:
                    st.save(i, arr)
                else:
                    results[i] = arr
                bar.step()
        except BaseException:
            if st is not None:
                for i in todo:
                    if i not in st.completed():
                        st.release(i)
            raise
    finally:
        if own is not None:
            own.close()


def _assemble(spec, shape, bounds, results, st):
    car = spec["car"]
    names = _quantities(spec)
    if st is None:
        flat = np.concatenate([results[i] for i in range(len(bounds))], axis=0)
        data = {n: flat[:, k].reshape(shape) for k, n in enumerate(names)}
    else:
        flat = st.assemble(bounds, lambda i: _evaluate_chunk(spec, *bounds[i]))
        data = {n: flat[n].reshape(shape) for n in names}
    return SweepResult(tuple(spec["names"]), dict(spec["coords"]), data, car.name)


def _quantities(spec):
    return list(spec["car"].outputs) + _reported_inertances(spec["car"], spec["base"],
                                                            spec["names"])


def _description(spec, names):
    """Everything that changes a sweep's values (keep complete as options are added)."""
    car, road = spec["car"], spec["road"]
    return {"strut": car.model_key, "defaults": [list(d) for d in car.defaults],
            "eccentric": list(car.eccentric), "axes": spec["names"],
            "coords": {k: v.tolist() for k, v in spec["coords"].items()},
            "base": {k: np.asarray(v).tolist() for k, v in spec["base"].items()},
            "road": {"gq": road.gq, "v": road.v, "n0": road.n0, "cutoff": road.cutoff,
                     "gain": road.gain},
            "chunk_size": spec["chunk_size"], "method": "fast", "quantities": names,
            "weighting": spec.get("weighting")}


def check_sweep_size(shape, n_quantities, store=None):
    """Refuse a sweep too large for memory (without a store) or for the disk (with one).

    Called before anything is allocated: the result needs ``8 * n_quantities`` bytes
    per grid point (float64), twice that on disk with a store (the chunks and the
    assembled results).

    Parameters
    ----------
    shape : tuple of int
        Grid shape (the axis lengths).
    n_quantities : int
        Arrays in the result (3 RMS values, plus each computed inertance).
    store : str, optional
        The store folder, whose file system's free space is checked.

    Returns
    -------
    int
        Bytes of the result.

    Raises
    ------
    ParameterError
        Naming ``axes`` (too large for memory; suggests a store) or ``store``.

    Examples
    --------
    >>> check_sweep_size((201, 201), 4)
    1292832
    >>> try:
    ...     check_sweep_size((10**9,), 4)
    ... except ParameterError as err:
    ...     print(err.name)
    axes
    """
    points = 1
    for n in shape:
        points *= int(n)
    need = 8 * n_quantities * points
    gib = need / 1024**3
    if store is None and need > MAX_IN_MEMORY_BYTES:
        raise ParameterError("axes", tuple(int(n) for n in shape),
                             f"a grid of {points:,} points needs {gib:.3g} GiB in memory, more "
                             f"than the limit of {MAX_IN_MEMORY_BYTES / 1024**3:g} GiB; pass a "
                             "store folder (store=DIR, --store DIR) to keep it on disk")
    if store is not None:
        import shutil
        free = shutil.disk_usage(nearest_existing(store)).free
        if 2 * need > free:
            raise ParameterError("store", os.fspath(store),
                                 f"has {free / 1024**3:.3g} GiB free; a grid of {points:,} points "
                                 f"needs {2 * gib:.3g} GiB (chunks and results)")
    return need
