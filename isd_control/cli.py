"""The ``isd-control`` command line.

Subcommands: ``reproduce`` (the whole paper study into a report folder),
``rms``, ``peaks``, ``optimize``, ``sweep``. ``--json`` prints strict JSON on
stdout, where an unbounded value (an infinite variance or gain) is ``null``;
progress goes to stderr. A user's mistake (bad usage, a bad parameter, an output
path that cannot be written) exits with status 2 and one line naming it; an
unexpected internal error exits with status 1 and one line with a hint
(``--traceback`` shows the Python traceback, for developers).
"""

import argparse
import json
import math
import os
import sys

import numpy as np

from ._io import nearest_existing
from ._version import __version__
from .errors import ParameterError, ParameterTypeError
from .road import ISO8608_CLASSES, ROAD_GAINS, RoadModel

__all__ = ["main", "build_parser", "to_json"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def to_json(obj):
    """Strict JSON text: NaN and infinities become ``null`` (the documented convention).

    Examples
    --------
    >>> to_json({"a": float("inf"), "b": [1.5, float("nan")]})
    '{"a": null, "b": [1.5, null]}'
    """
    def clean(x):
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, (bool, np.bool_)):
            return bool(x)
        if isinstance(x, (int, np.integer)):
            return int(x)
        if isinstance(x, (float, np.floating)):
            return float(x) if math.isfinite(x) else None
        if isinstance(x, np.ndarray):
            return clean(x.tolist())
        return x
    return json.dumps(clean(obj), allow_nan=False)


def _parse_set(items):
    params = {}
    for item in items or []:
        if "=" not in item:
            raise ParameterError("--set", item, "takes KEY=VALUE pairs, e.g. --set c=1317")
        key, value = item.split("=", 1)
        key = key.strip()
        if key in params:
            raise ParameterError(key, value, f"is given twice in --set (first {key}={params[key]:g})")
        try:
            params[key] = float(value)
        except ValueError:
            raise ParameterTypeError(key, value, "must be a number") from None
        if not math.isfinite(params[key]):
            raise ParameterError(key, value, "must be a finite number")
    return params


def _axis_spec(item):
    """Parse NAME=START:STOP:NUM or NAME=V1,V2,... without allocating: (name, length, make)."""
    if "=" not in item:
        raise ParameterError("--axis", item, "takes NAME=START:STOP:NUM or NAME=V1,V2,...")
    name, spec = item.split("=", 1)
    name = name.strip()
    if name == "road_class":
        vals = [v.strip() for v in spec.split(",")]
        return name, len(vals), lambda: vals
    try:
        if ":" in spec:
            start, stop, num = spec.split(":")
            start, stop, n = float(start), float(stop), int(num)
            if n < 1 or not (math.isfinite(start) and math.isfinite(stop)):
                raise ValueError
            return name, n, lambda: np.linspace(start, stop, n)
        vals = [float(v) for v in spec.split(",")]
        return name, len(vals), lambda: np.array(vals)
    except ValueError:
        raise ParameterTypeError(name, spec, "an axis is START:STOP:NUM (NUM >= 1) or "
                                 "V1,V2,...") from None


def _road(args):
    return RoadModel.iso8608(args.road_class, v=args.speed, gain=args.gain)


def _check_output_folder(path, what):
    """A folder we may create files in: refuse an existing file or an unwritable folder now,
    before any computing."""
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise ParameterError(what, path, "is an existing file; give a folder")
    probe = nearest_existing(path)
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ParameterError(what, path, f"cannot be written (no write permission in {probe})")
    return path


def _add_design(p):
    p.add_argument("layout", help="layout name: passive, series, parallel")
    p.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                   help="parameters in the paper's symbols (SI units), e.g. e=0.046 c=1317; "
                        "each key once")


def _add_road(p):
    p.add_argument("--road-class", default="C", choices=list(ISO8608_CLASSES),
                   help="ISO 8608 road class A-H (default C)")
    p.add_argument("--speed", type=float, default=20.0, help="vehicle speed [m/s] (default 20)")
    p.add_argument("--gain", default="iso8608", choices=ROAD_GAINS,
                   help="road noise gain convention (default iso8608)")


def _add_json(p):
    p.add_argument("--json", action="store_true",
                   help="strict JSON on stdout (unbounded values are null)")


def _add_progress(p):
    p.add_argument("--no-progress", action="store_true", help="no progress lines on stderr")


def _cmd_rms(args):
    from .h2 import h2_rms
    from .quarter_car import OUTPUT_UNITS
    r = h2_rms(args.layout, _parse_set(args.set), _road(args), method=args.method,
               weighting=args.weighting)
    d = r.as_dict()
    if args.json:
        print(to_json(d))
    else:
        for k, v in d.items():
            print(f"{k:26s} {v:.6g} {OUTPUT_UNITS[k]}")


def _cmd_loads(args):
    from .loads import strut_loads
    loads = strut_loads(args.layout, _parse_set(args.set), _road(args))
    d = {str(k): v for k, v in loads.as_dict().items()}
    if args.json:
        print(to_json(d))
        return
    for key, v in d.items():
        line = f"{key:6s} {v['kind']:8s} force {v['force']:10.5g} N   velocity {v['velocity']:10.5g} m/s"
        if "flywheel_speed" in v:
            fly = v["flywheel_speed"]
            line += ("   flywheel: not defined (b given directly)" if fly != fly else
                     f"   flywheel {fly:.4g} rad/s ({v['flywheel_speed_rpm']:.0f} rpm), "
                     f"unbalance {v['unbalance_force']:.4g} N")
        print(line)


def _cmd_peaks(args):
    from .frequency import GAIN_UNITS, frequency_peaks
    pk = frequency_peaks(args.layout, _parse_set(args.set))
    out = {k: {w: {"frequency_hz": getattr(v, w).frequency_hz, "gain": getattr(v, w).gain}
               for w in ("low", "high")} for k, v in pk.items()}
    if args.json:
        print(to_json(out))
    else:
        for k, v in out.items():
            print(f"{k:26s} low {v['low']['frequency_hz']:7.3f} Hz {v['low']['gain']:11.6g}   "
                  f"high {v['high']['frequency_hz']:7.3f} Hz {v['high']['gain']:11.6g} {GAIN_UNITS[k]}")


def _cmd_optimize(args):
    from .ga import optimize
    res = optimize(args.layout, params=_parse_set(args.set), road=_road(args), pop_size=args.pop,
                   stall_generations=args.stall, seed=args.seed, progress=not args.no_progress)
    if args.json:
        cert = res.certificate
        print(to_json({"layout": res.layout, "x": res.x, "objective": res.objective,
                       "feasible": res.feasible, "ratios": res.ratios,
                       "rms": res.rms.as_dict(), "n_generations": res.n_generations,
                       "certificate": None if cert is None else
                       {"params": cert.params, "objective": cert.objective,
                        "feasible": cert.feasible, "gap": res.gap}}))
    else:
        print(res.summary())


def _cmd_sweep(args):
    from .sweeps import check_sweep_size, sweep
    from .layouts import as_car
    specs = [_axis_spec(a) for a in args.axis]
    if not specs:
        raise ParameterError("--axis", None, "give at least one --axis NAME=START:STOP:NUM")
    names = [s[0] for s in specs]
    for n in set(names):
        if names.count(n) > 1:
            raise ParameterError(n, [a for a in args.axis if a.split("=", 1)[0].strip() == n],
                                 "is given as --axis more than once")
    params = _parse_set(args.set)
    for n in names:
        if n in params:
            raise ParameterError(n, params[n], "is both fixed by --set and swept by --axis")
    car = as_car(args.layout)
    n_b = len([b for b in car.eccentric if b not in params and b not in names])
    check_sweep_size(tuple(s[1] for s in specs), 3 + n_b, args.store)   # before allocating
    out_file = None
    if args.out:
        _check_output_folder(args.out, "--out")
        out_file = os.path.join(args.out, "sweep.npz")
    if args.store:
        _check_output_folder(args.store, "--store")
    axes = {name: make() for name, _, make in specs}
    res = sweep(car, params, _road(args), progress=not args.no_progress, store=args.store, **axes)
    summary = {"layout": res.layout, "dims": list(res.dims), "shape": list(res.shape),
               "minimum": {}}
    for k, v in res.data.items():
        arr = np.asarray(v)
        finite = np.isfinite(arr)
        at = res.argmin(k) if finite.any() else {}
        summary["minimum"][k] = {"value": float(arr[finite].min()) if finite.any() else None,
                                 "at": {d: (x if isinstance(x, str) else float(x))
                                        for d, x in at.items()}}
    if out_file:
        import io
        from ._io import atomic_write_bytes
        os.makedirs(args.out, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, **{f"coord_{d}": res.coords[d] for d in res.dims},
                 **{k: np.asarray(v) for k, v in res.data.items()})
        atomic_write_bytes(out_file, buf.getvalue())
        summary["file"] = out_file
    if args.json:
        print(to_json(summary))
    else:
        print(f"{res.layout}: sweep over {', '.join(res.dims)}, shape {res.shape}")
        for k, v in summary["minimum"].items():
            val = "unbounded everywhere" if v["value"] is None else f"{v['value']:.6g}"
            print(f"  min {k:26s} {val} at {v['at']}")
        if out_file:
            print(f"  written: {out_file}")


def _cmd_reproduce(args):
    from .paper import reproduce
    out = reproduce(args.out, quick=args.quick, seed=args.seed, progress=not args.no_progress)
    if args.json:
        print(to_json({"report": out}))
    else:
        print(f"report written to {out}")


def _cmd_atlas(args):
    from .atlas_report import atlas_report
    result, out = atlas_report(args.out, args.max_elements, max_inerters=args.max_inerters,
                               objective=args.objective, seed=args.seed,
                               weighting=args.weighting,
                               progress=not args.no_progress)
    if args.json:
        print(to_json({"report": out, "settings": result.settings,
                       "structures": [e.as_row() for e in result.entries]}))
    else:
        best = next((e for e in result.entries if e.feasible), None)
        series = result.paper_layouts.get("series")
        print(f"atlas of {result.settings['structures']} structures written to {out}")
        if best is not None:
            print(f"  best: {best.name}, J = {best.objective:.6g}" + (
                "" if series is None else
                f" (series layout {series.name}: J = {series.objective:.6g})"))


def _objective(text):
    from .objective import Goal
    try:
        Goal.parse(text)
    except (ParameterError, ParameterTypeError) as err:
        raise argparse.ArgumentTypeError(str(err))
    return text


def _count(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid value {text!r}: an integer >= 0")
    if value < 0:
        raise argparse.ArgumentTypeError(f"invalid value {value}: an integer >= 0")
    return value


def _seed(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid seed {text!r}: an integer in [0, 2**32)")
    if not 0 <= value < 2**32:
        raise argparse.ArgumentTypeError(f"invalid seed {value}: an integer in [0, 2**32)")
    return value


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid value {text!r}: a positive integer")
    if value < 1:
        raise argparse.ArgumentTypeError(f"invalid value {value}: a positive integer")
    return value


def build_parser():
    """The argument parser of ``isd-control``.

    Examples
    --------
    >>> build_parser().parse_args(["rms", "series", "--set", "c=1200"]).set
    ['c=1200']
    """
    p = _Parser(prog="isd-control", description="Vehicle suspensions with inerters: exact RMS, "
                "peaks, optimization, sweeps, the structure atlas and the paper reproduction.")
    p.add_argument("--version", action="version", version=f"isd-control {__version__}")
    p.add_argument("--traceback", action="store_true",
                   help="on an internal error, show the Python traceback (for developers)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("reproduce", help="recompute every table and figure of the paper into a report")
    r.add_argument("--out", required=True, help="report folder (new, empty, or a previous report, "
                   "which is replaced whole at the end)")
    r.add_argument("--quick", action="store_true", help="reduced grids and GA (a smoke run)")
    r.add_argument("--seed", type=_seed, default=0, help="seed of the GA and simulations (default 0)")
    _add_progress(r)
    _add_json(r)
    s = sub.add_parser("rms", help="RMS body acceleration, working space, tire load of one design")
    _add_design(s)
    _add_road(s)
    s.add_argument("--method", default="fast", choices=("fast", "control"),
                   help="fast: batched polynomial path; control: python-control state space and "
                        "Lyapunov (default fast)")
    s.add_argument("--weighting", choices=("Wk", "Wd", "We"), default=None,
                   help="report the body acceleration ISO 2631-1 weighted (Wk: vertical comfort)")
    _add_json(s)
    s = sub.add_parser("loads", help="RMS force and velocity of every strut element, flywheel "
                       "speed and unbalance force of one design")
    _add_design(s)
    _add_road(s)
    _add_json(s)
    s = sub.add_parser("peaks", help="body-mode and wheel-hop peaks of the three gains per unit "
                       "road displacement (road-independent)")
    _add_design(s)
    _add_json(s)
    s = sub.add_parser("optimize", help="the paper's GA on the unified objective, certified")
    _add_design(s)
    _add_road(s)
    s.add_argument("--seed", type=_seed, default=0, help="seed of the GA (default 0)")
    s.add_argument("--pop", type=_positive_int, default=40, help="population size (default 40)")
    s.add_argument("--stall", type=_positive_int, default=200,
                   help="stop after this many generations without improvement (default 200)")
    _add_progress(s)
    _add_json(s)
    s = sub.add_parser("atlas", help="optimize and certify every series-parallel strut "
                       "structure k ∥ X, ranked, into a report folder")
    s.add_argument("--max-elements", type=_positive_int, default=4,
                   help="largest network X besides the main spring (default 4)")
    s.add_argument("--max-inerters", type=_count, default=1,
                   help="at most this many inerters per structure (default 1)")
    s.add_argument("--objective", type=_objective, default="eq11",
                   help="eq11 (default), or an output minimized with the other two not worse "
                        "than passive: body_acceleration, suspension_working_space, "
                        "dynamic_tire_load")
    s.add_argument("--out", required=True, help="report folder (new, empty, or a previous "
                   "report, which is replaced whole at the end)")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the atlas (default 0)")
    s.add_argument("--weighting", choices=("Wk", "Wd", "We"), default=None,
                   help="judge the body acceleration ISO 2631-1 weighted (Wk: vertical comfort)")
    _add_progress(s)
    _add_json(s)
    s = sub.add_parser("sweep", help="RMS values over a grid of parameters")
    _add_design(s)
    _add_road(s)
    s.add_argument("--axis", action="append", default=[], metavar="NAME=START:STOP:NUM",
                   help="a swept parameter, NAME=START:STOP:NUM or NAME=V1,V2,... (repeat for "
                        "more axes, each name once)")
    s.add_argument("--out", help="write sweep.npz into this folder")
    s.add_argument("--store", help="chunk store folder (resumable, verified; needed beyond "
                   "2 GiB of results)")
    _add_progress(s)
    _add_json(s)
    return p


def main(argv=None):
    """Entry point of ``isd-control``; returns the exit status.

    Examples
    --------
    >>> main(["rms", "series", "--set", "p=0"])     # a user's mistake: one line, status 2
    2
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = {"reproduce": _cmd_reproduce, "rms": _cmd_rms, "peaks": _cmd_peaks,
               "optimize": _cmd_optimize, "sweep": _cmd_sweep, "atlas": _cmd_atlas,
               "loads": _cmd_loads}[args.command]
    try:
        handler(args)
    except (ParameterError, ParameterTypeError) as err:
        sys.stderr.write(f"isd-control: error: {err}\n")
        return 2
    except OSError as err:            # a path the user gave cannot be written or read
        sys.stderr.write(f"isd-control: error: {err.strerror or err}"
                         f"{': ' + str(err.filename) if err.filename else ''}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("isd-control: interrupted\n")
        return 130
    except Exception as err:          # a bug of ours, not the user's mistake
        if args.traceback:
            raise
        sys.stderr.write(f"isd-control: internal error: {type(err).__name__}: {err} "
                         "(rerun with --traceback for details, and please report it)\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
