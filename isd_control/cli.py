"""The ``isd-control`` command line.

Subcommands: ``reproduce`` (the whole paper study into a report folder),
``rms``, ``peaks``, ``optimize``, ``sweep``. ``--json`` prints
machine-readable output on stdout; progress goes to stderr; bad usage or a
bad parameter exits with status 2 and a one-line message naming it.
"""

import argparse
import json
import os
import sys

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .road import ROAD_GAINS, RoadModel

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parse_set(items):
    params = {}
    for item in items or []:
        if "=" not in item:
            raise ParameterError(item, None, "--set takes KEY=VALUE pairs, e.g. --set c=1317")
        key, value = item.split("=", 1)
        key = key.strip()
        try:
            params[key] = float(value)
        except ValueError:
            raise ParameterTypeError(key, value, "must be a number") from None
    return params


def _parse_axis(item):
    if "=" not in item:
        raise ParameterError(item, None, "--axis takes NAME=START:STOP:NUM or NAME=V1,V2,...")
    name, spec = item.split("=", 1)
    name = name.strip()
    if name == "road_class":
        return name, [v.strip() for v in spec.split(",")]
    try:
        if ":" in spec:
            start, stop, num = spec.split(":")
            n = int(num)
            if n < 1:
                raise ValueError
            return name, np.linspace(float(start), float(stop), n)
        return name, np.array([float(v) for v in spec.split(",")])
    except ValueError:
        raise ParameterTypeError(name, spec, "an axis is START:STOP:NUM or V1,V2,...") from None


def _road(args):
    return RoadModel.iso8608(args.road_class, v=args.speed, gain=args.gain)


def _add_common(p, layout=True):
    if layout:
        p.add_argument("layout", help="layout name: passive, series, parallel")
        p.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                       help="parameters in the paper's symbols (SI units), e.g. e=0.046 c=1317")
    p.add_argument("--road-class", default="C", help="ISO 8608 road class A-H (default C)")
    p.add_argument("--speed", type=float, default=20.0, help="vehicle speed [m/s] (default 20)")
    p.add_argument("--gain", default="iso8608", choices=ROAD_GAINS,
                   help="road noise gain convention (default iso8608)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")


def _cmd_rms(args):
    from .h2 import h2_rms
    from .quarter_car import OUTPUT_UNITS
    r = h2_rms(args.layout, _parse_set(args.set), _road(args), method=args.method)
    d = r.as_dict()
    if args.json:
        print(json.dumps({k: (v if np.isfinite(v) else None) for k, v in d.items()}))
    else:
        for k, v in d.items():
            print(f"{k:26s} {v:.6g} {OUTPUT_UNITS[k]}")


def _cmd_peaks(args):
    from .frequency import GAIN_UNITS, frequency_peaks
    pk = frequency_peaks(args.layout, _parse_set(args.set))
    out = {k: {w: {"frequency_hz": getattr(v, w).frequency_hz, "gain": getattr(v, w).gain}
               for w in ("low", "high")} for k, v in pk.items()}
    if args.json:
        print(json.dumps(out))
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
        print(json.dumps({"layout": res.layout, "x": res.x, "objective": res.objective,
                          "feasible": res.feasible, "ratios": res.ratios,
                          "rms": res.rms.as_dict(), "n_generations": res.n_generations,
                          "certificate": None if cert is None else
                          {"b": cert.b, "c": cert.c, "objective": cert.objective,
                           "feasible": cert.feasible}}))
    else:
        print(res.summary())


def _cmd_sweep(args):
    from .sweeps import sweep
    axes = dict(_parse_axis(a) for a in args.axis)
    if not axes:
        raise ParameterError("axis", None, "give at least one --axis NAME=START:STOP:NUM")
    res = sweep(args.layout, _parse_set(args.set), _road(args), progress=not args.no_progress,
                store=args.store, **axes)
    summary = {"layout": res.layout, "dims": list(res.dims), "shape": list(res.shape),
               "minimum": {k: {"value": float(np.nanmin(v)),
                               "at": {d: (float(x) if not isinstance(x, str) else x)
                                      for d, x in res.argmin(k).items()}}
                           for k, v in res.data.items()}}
    if args.out:
        import io
        from ._io import atomic_write_bytes
        os.makedirs(args.out, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, **{f"coord_{d}": res.coords[d] for d in res.dims},
                 **{k: np.asarray(v) for k, v in res.data.items()})
        atomic_write_bytes(os.path.join(args.out, "sweep.npz"), buf.getvalue())
        summary["file"] = os.path.join(args.out, "sweep.npz")
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{res.layout}: sweep over {', '.join(res.dims)}, shape {res.shape}")
        for k, v in summary["minimum"].items():
            print(f"  min {k:26s} {v['value']:.6g} at {v['at']}")
        if args.out:
            print(f"  written: {summary['file']}")


def _cmd_reproduce(args):
    from .paper import reproduce
    out = reproduce(args.out, quick=args.quick, seed=args.seed, progress=not args.no_progress)
    if args.json:
        print(json.dumps({"report": out}))
    else:
        print(f"report written to {out}")


def build_parser():
    """The argument parser of ``isd-control``."""
    p = _Parser(prog="isd-control", description="Quarter-car suspensions with inerters: "
                "exact RMS, peaks, optimization, sweeps and the paper reproduction.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("reproduce", help="recompute every table and figure of the paper into a report")
    r.add_argument("--out", required=True, help="report folder")
    r.add_argument("--quick", action="store_true", help="reduced grids and GA (a smoke run)")
    r.add_argument("--seed", type=int, default=0, help="seed of the GA and simulations")
    r.add_argument("--no-progress", action="store_true", help="no progress lines on stderr")
    r.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    s = sub.add_parser("rms", help="RMS body acceleration, working space, tire load of one design")
    _add_common(s)
    s.add_argument("--method", default="fast", choices=("fast", "control"))
    s = sub.add_parser("peaks", help="body-mode and wheel-hop peaks of the three gains")
    _add_common(s)
    s = sub.add_parser("optimize", help="the paper's GA on the unified objective, certified")
    _add_common(s)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--pop", type=int, default=40, help="population size (default 40)")
    s.add_argument("--stall", type=int, default=200, help="stall generations (default 200)")
    s.add_argument("--no-progress", action="store_true")
    s = sub.add_parser("sweep", help="RMS values over a grid of parameters")
    _add_common(s)
    s.add_argument("--axis", action="append", default=[], metavar="NAME=START:STOP:NUM",
                   help="a swept parameter (repeat for more axes)")
    s.add_argument("--out", help="write sweep.npz into this folder")
    s.add_argument("--store", help="chunk store folder (resumable)")
    s.add_argument("--no-progress", action="store_true")
    return p


def main(argv=None):
    """Entry point of ``isd-control``; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = {"reproduce": _cmd_reproduce, "rms": _cmd_rms, "peaks": _cmd_peaks,
               "optimize": _cmd_optimize, "sweep": _cmd_sweep}[args.command]
    try:
        handler(args)
    except (ParameterError, ParameterTypeError) as err:
        sys.stderr.write(f"isd-control: error: {err}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
