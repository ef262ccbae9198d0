"""The ``isd-control`` command line.

Subcommands: ``reproduce`` (the whole paper study into a report folder), ``verify`` (a
report folder checked against its manifest),
``rms``, ``halfcar``, ``fullcar``, ``mc`` (Monte Carlo beside the analytic value), ``comfort``
(ISO 2631-1 a_w, reaction bands, vibration dose), ``loads``, ``peaks``, ``optimize``,
``sweep``, ``atlas``, ``bound`` (the positive-real bound, realized) and ``realize``. ``--json`` prints strict JSON on
stdout, where an unbounded value (an infinite variance or gain) is ``null``;
progress goes to stderr. A user's mistake (bad usage, a bad parameter, an output
path that cannot be written) exits with status 2 and one line naming it; an
unexpected internal error exits with status 1 and one line with a hint
(``--traceback`` shows the Python traceback, for developers).
"""

import argparse
import codecs
import json
import math
import os
import sys
import warnings

import numpy as np

from ._io import nearest_existing
from ._version import __version__
from .errors import (ParameterError, ParameterTypeError, check_count, check_nonnegative, check_path,
                     check_positive, check_seed)
from .models.road import ISO8608_CLASSES, ROAD_GAINS, RoadModel

__all__ = ["main", "build_parser", "to_json"]


class _Parser(argparse.ArgumentParser):
    """argparse's parser, one-line errors, and a record of its options (dest -> the option as
    typed, ``--max-elements``) so that an error in a value names the option, not a keyword."""

    def __init__(self, *args, **kwargs):
        self.options = {}
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        action = super().add_argument(*args, **kwargs)
        if action.option_strings:
            self.options[action.dest] = max(action.option_strings, key=len)
        return action

    def error(self, message):
        # one line, whatever the user typed (an argument with a newline is shown as \n)
        message = "".join(ch if ch >= " " else repr(ch)[1:-1] for ch in message)
        self.exit(2, f"{self.prog}: error: {message}\n")


#: The API keyword behind an option whose name differs (the rest share their names).
_KEYWORD_OPTION = {"pop_size": "pop", "stall_generations": "stall", "n_replicates": "replicates",
                   "v": "speed"}


def _error_text(err, options):
    """A named error as the user typed it: ``option --out = '': ...`` for an option's value,
    ``parameter 'c' = ...`` for a model parameter (given with --set or --axis)."""
    option = options.get(_KEYWORD_OPTION.get(err.name, err.name))
    if option is None:
        return str(err)
    shown = repr(err.value)
    return f"option {option} = {shown if len(shown) <= 200 else shown[:197] + '...'}: {err.allowed}"


#: ASCII stand-ins for the characters of network names and units, where stdout cannot
#: encode them (a C locale, PYTHONIOENCODING=ascii, a pipe with an ASCII encoding).
_ASCII = {"∥": "||", "—": "--", "–": "-", "²": "^2", "³": "^3", "·": "*", "×": "x",
          "±": "+/-", "≤": "<=", "≥": ">=", "≈": "~", "π": "pi", "ω": "w", "σ": "sigma",
          "τ": "tau", "√": "sqrt", "…": "...", "’": "'", "°": "deg"}


def _ascii_fallback(err):
    bad = err.object[err.start:err.end]
    return "".join(_ASCII.get(ch, ch.encode("ascii", "backslashreplace").decode())
                   for ch in bad), err.end


codecs.register_error("isd_control_ascii", _ascii_fallback)


def _printable_streams():
    """Make stdout and stderr print every message, with stand-ins where their encoding
    lacks a character (never a UnicodeEncodeError after the work is done)."""
    for stream in (sys.stdout, sys.stderr):
        enc = getattr(stream, "encoding", None) or "ascii"
        try:
            "∥—²".encode(enc)
            continue                        # (UTF-8 and friends: nothing to do)
        except (UnicodeEncodeError, LookupError):
            pass
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="isd_control_ascii")


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings as the other messages are: one line, no source line."""
    text = " ".join(str(message).split())
    (file or sys.stderr).write(f"isd-control: warning: {text} ({category.__name__})\n")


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


def _parse_set(items, option="--set", example="c=1317"):
    params = {}
    for item in items or []:
        if "=" not in item:
            raise ParameterError(option, item, f"takes KEY=VALUE pairs, e.g. {option} {example}")
        key, value = item.split("=", 1)
        key = key.strip()
        if key in params:
            raise ParameterError(key, value, f"is given twice in {option} (first {key}={params[key]:g})")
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


#: The entry that marks a sweep.npz as written by ``isd-control sweep --out`` (and so one
#: the next run may replace), and its value.
SWEEP_MARK = "isd_control_sweep"
SWEEP_FORMAT = "isd_control sweep 1"


def _check_sweep_file(path):
    """Refuse to replace a ``sweep.npz`` that is not ours: a folder or link in its place, or
    a file without our mark (the reports' ownership rule), before any work."""
    if not os.path.lexists(path):
        return
    if os.path.islink(path) or not os.path.isfile(path):
        raise ParameterError("out", os.path.dirname(path), f"holds {os.path.basename(path)} "
                             "that is not a regular file (a folder or link): move it away or "
                             "give another folder")
    try:
        with np.load(path, allow_pickle=False) as data:
            ours = SWEEP_MARK in data.files and str(data[SWEEP_MARK]) == SWEEP_FORMAT
    except Exception:                        # not an npz at all
        ours = False
    if not ours:
        raise ParameterError("out", os.path.dirname(path), f"holds a {os.path.basename(path)} "
                             "that isd-control sweep did not write: it is not replaced (move it "
                             "away or give another folder)")


def _check_output_folder(path, what):
    """A folder we may create files in: refuse an existing file or an unwritable folder now,
    before any computing."""
    path = check_path(what, path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise ParameterError(what, path, "is an existing file; give a folder")
    probe = nearest_existing(path)
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ParameterError(what, path, f"cannot be written (no write permission in {probe})")
    return path


def _add_design(p):
    p.add_argument("layout", help="layout name: passive, series, parallel")
    p.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="parameters in the paper's symbols (SI units), e.g. e=0.046 c=1317; "
                        "each key once")


def _add_road(p):
    p.add_argument("--road-class", default="C", choices=list(ISO8608_CLASSES),
                   help="ISO 8608 road class A-H (default C)")
    p.add_argument("--speed", type=_positive_float, default=20.0,
                   help="vehicle speed [m/s] (default 20)")
    p.add_argument("--gain", default="iso8608", choices=ROAD_GAINS,
                   help="road noise gain convention (default iso8608)")


def _add_json(p):
    p.add_argument("--json", action="store_true",
                   help="strict JSON on stdout (unbounded values are null)")


def _add_progress(p):
    p.add_argument("--no-progress", action="store_true", help="no progress lines on stderr")


def _cmd_rms(args):
    from .models.quarter_car import OUTPUT_UNITS
    from .numerics.h2 import h2_rms
    if args.vehicle != "quarter":
        # one command for every vehicle: the layout on every strut, or --rear on the rear axle
        args.front, args.rear = args.layout, args.rear or args.layout
        if args.vehicle == "half":
            for option, value in (("--seat", args.seat), ("--coherence", args.coherence)):
                if value is not None:
                    raise ParameterError(option, value, "is the full car's (--vehicle full)")
        return (_cmd_halfcar if args.vehicle == "half" else _cmd_fullcar)(args)
    for option, value in (("--rear", args.rear), ("--seat", args.seat),
                          ("--coherence", args.coherence)):
        if value is not None:
            raise ParameterError(option, value, "is the half or full car's (--vehicle half or "
                                 "full); the quarter car has one strut and one track")
    weighting = "Wk" if args.weighting == "iso" else args.weighting
    r = h2_rms(args.layout, _parse_set(args.set), _road(args), method=args.method,
               weighting=weighting)
    args.weighting = weighting
    d = _labelled(r.as_dict(), args.weighting)
    if args.json:
        print(to_json({"weighting": args.weighting, **d}))
    else:
        for k, v in d.items():
            print(f"{_label(k, args.weighting):34s} {_num(v)} {OUTPUT_UNITS[_raw(k)]}")


def _raw(key):
    """The API's output name of a key as shown (``a_w`` is the weighted body acceleration)."""
    return "body_acceleration" if key == "a_w" else key


def _label(key, weighting, short=False):
    """How an output is named in text: the weighted body acceleration says so."""
    if key != "a_w":
        return key
    return (f"a_w ({weighting}-weighted)" if short else
            f"a_w (ISO 2631-1 {weighting}-weighted body acceleration)")


def _labelled(d, weighting):
    """Output values keyed as shown: the weighted body acceleration is ``a_w``, not the raw one."""
    if weighting is None:
        return dict(d)
    return {("a_w" if k == "body_acceleration" else k): v for k, v in d.items()}


def _num(x, digits=6):
    """A value with the digits that mean something (the H2 routes guarantee ~1e-11)."""
    return "inf" if x == math.inf else f"{x:.{digits}g}"


def _coord(x):
    """A grid coordinate as the user would write it (linspace's 0.022250000000000002 is 0.02225)."""
    return x if isinstance(x, str) else float(f"{float(x):.12g}")


def _deprecated_command(args, vehicle):
    """The note a deprecated vehicle command prints (on stderr) before it runs as ``rms``."""
    print(f"note: 'isd-control {vehicle}car' is deprecated; the same is 'isd-control rms "
          f"{args.front} --rear {args.rear} --vehicle {vehicle}'", file=sys.stderr)


def _vehicle_weighting(args):
    """The half and full car's --weighting: None or "iso" (the quarter car's filter names are
    refused by the library, naming what the vehicle takes)."""
    return None if args.weighting in (None, "none") else args.weighting


def _cmd_halfcar_alias(args):
    # the note after the run: a user's mistake stays one line (the error), never two
    out = _cmd_halfcar(args)
    _deprecated_command(args, "half")
    return out


def _cmd_fullcar_alias(args):
    out = _cmd_fullcar(args)
    _deprecated_command(args, "full")
    return out


def _cmd_halfcar(args):
    from .models.halfcar import HALF_CAR_UNITS, HalfCar
    from .numerics.h2 import h2_rms
    car = HalfCar(args.front, args.rear)
    weighting = _vehicle_weighting(args)
    r = h2_rms(car, _parse_set(args.set), _road(args), method=args.method, weighting=weighting)
    d = r.as_dict()
    if args.json:
        print(to_json({"front": args.front, "rear": args.rear, "weighting": weighting,
                       "delay_s": r.delay, **d}))
        return
    note = "" if weighting is None else " (ISO 2631-1: heave and body points Wk, pitch We)"
    print(f"half car, front {args.front}, rear {args.rear}; rear road delayed by "
          f"{r.delay:.4g} s{note}")
    for k, v in d.items():
        print(f"  {k:32s} {_num(v)} {HALF_CAR_UNITS.get(k, 'm/s^2')}")


def _cmd_fullcar(args):
    from .models.fullcar import FULL_CAR_UNITS, FullCar
    from .models.road import TwoTrackRoad
    from .numerics.h2 import h2_rms
    seat = getattr(args, "seat", None)
    car = FullCar(args.front, args.rear, seat=None if seat in (None, "none") else seat)
    coherence = getattr(args, "coherence", None)
    road = TwoTrackRoad(_road(args), "isotropic" if coherence is None else coherence)
    weighting = _vehicle_weighting(args)
    r = h2_rms(car, _parse_set(args.set), road, method=args.method, weighting=weighting)
    d = r.as_dict()
    if args.json:
        print(to_json({"front": args.front, "rear": args.rear, "coherence": road.coherence,
                       "seat": car.seat, "weighting": weighting, "delay_s": r.delay, **d}))
        return
    note = "" if weighting is None else " (ISO 2631-1: vertical Wk, pitch and roll We)"
    if car.seat and weighting is None:
        note += ("; seat_vibration_total combines unweighted values (ISO 2631-1's a_v needs "
                 "--weighting iso)")
    print(f"full car, front {args.front}, rear {args.rear}; tracks of {road.coherence} "
          f"coherence, the rear wheels {r.delay:.4g} s behind{note}")
    for k, v in d.items():
        print(f"  {k:32s} {_num(v)} {FULL_CAR_UNITS[k]}")


def _coherence(text):
    from .models.road import COHERENCE_MODELS
    if text in COHERENCE_MODELS:
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: one of {', '.join(COHERENCE_MODELS)} or a "
                                         "corner wavenumber [rad/m]") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text!r}: a corner wavenumber must be > 0 rad/m")
    return value


def _cmd_mc(args):
    from .models.quarter_car import OUTPUT_UNITS
    from .numerics.h2 import h2_rms
    from .numerics.timedomain import monte_carlo_rms
    params, road = _parse_set(args.set), _road(args)
    mc = monte_carlo_rms(args.layout, params, road, duration=args.duration, dt=args.dt,
                         seed=args.seed, n_replicates=args.replicates, weighting=args.weighting)
    exact = h2_rms(args.layout, params, road, weighting=args.weighting)
    from .numerics.mc_stats import Z_NOTE
    z = dict(zip(OUTPUT_UNITS, np.asarray(mc.z_scores(exact), dtype=float).tolist()))
    pz = dict(zip(OUTPUT_UNITS, np.asarray(mc.p_values(exact), dtype=float).tolist()))
    rows = {}
    for k in OUTPUT_UNITS:
        rows[k] = {"analytic": getattr(exact, k), "monte_carlo": getattr(mc, k),
                   "standard_error": getattr(mc.standard_error, k), "z": z[k],
                   "p_two_sided": pz[k]}
    rows = _labelled(rows, args.weighting)
    if args.json:
        print(to_json({"layout": args.layout, "weighting": args.weighting,
                       "duration_s": args.duration, "dt_s": args.dt,
                       "replicates": args.replicates, "seed": args.seed, **rows,
                       "note": Z_NOTE}))
        return
    print(f"{args.layout}: Monte Carlo, {args.replicates} replicates of {args.duration:g} s "
          f"(dt {args.dt:g} s, seed {args.seed}) beside the exact H2 value")
    for k, v in rows.items():
        print(f"  {_label(k, args.weighting):34s} H2 {_num(v['analytic'])}  "
              f"MC {_num(v['monte_carlo'], 5)} ± {_num(v['standard_error'], 2)} "
              f"{OUTPUT_UNITS[_raw(k)]}  z = {v['z']:+.2f} (p = {v['p_two_sided']:.2g})")
    print(f"  {Z_NOTE}")


def _cmd_nonlinear(args):
    from .models.quarter_car import OUTPUT_UNITS
    from .numerics.h2 import h2_rms
    from .numerics.devices import Device
    from .numerics.nonlinear import linearized_friction, nonlinear_monte_carlo
    params, road = _parse_set(args.set), _road(args)
    device = Device(friction=args.friction, friction_viscous=args.friction_viscous,
                    backlash=args.backlash, coupling=args.coupling,
                    stop_travel=args.stop_travel, stop_stiffness=args.stop_stiffness,
                    rebound_ratio=args.rebound_ratio, clutch_force=args.clutch_force)
    control = None
    if args.control != "none":
        from .numerics.devices import SemiActive
        try:
            control = SemiActive(args.control.replace("-", " "), args.mode, gain=args.control_gain)
        except ParameterError as err:
            if err.name != "gain":
                raise
            # the law's gain is --control-gain here (--gain is the road's)
            raise ParameterError("control_gain", err.value, err.allowed) from None
    mc = nonlinear_monte_carlo(args.layout, params, device, road, duration=args.duration,
                               dt=args.dt, seed=args.seed, n_replicates=args.replicates,
                               control=control)
    ideal = h2_rms(args.layout, params, road)
    lin = None
    if control is None and device.friction and device.backlash == 0 and \
            math.isinf(device.coupling) and math.isinf(device.stop_travel) and \
            device.rebound_ratio == 1.0 and math.isinf(device.clutch_force):
        lin = linearized_friction(params, device, road, layout=args.layout)
    rows = {k: {"ideal_h2": getattr(ideal, k), "monte_carlo": float(getattr(mc, k)[0]),
                "standard_error": float(mc.standard_error[k][0]),
                "linearized": None if lin is None else getattr(lin.rms, k)}
            for k in OUTPUT_UNITS}
    extra = {"lift_off_fraction": float(mc.lift_off_fraction[0]),
             "stop_fraction": float(mc.stop_fraction[0]),
             "lift_off_per_s": float(mc.lift_off_rate[0]),
             "stop_entries_per_s": float(mc.stop_rate[0]),
             "friction_power_w": float(mc.friction_power[0]),
             "flywheel_speed_rad_s": float(mc.flywheel_speed[0])}
    if args.json:
        print(to_json({"layout": args.layout, "device": device.as_dict(),
                       "duration_s": args.duration, "dt_s": args.dt,
                       "replicates": args.replicates, "seed": args.seed, **rows, **extra}))
        return
    print(f"{args.layout} with a real device: Monte Carlo (RK4, dt {args.dt:g} s), "
          f"{args.replicates} replicates of {args.duration:g} s, beside the ideal device's "
          "exact H2" + (" and the statistical linearization" if lin is not None else ""))
    for k, v in rows.items():
        line = (f"  {k:26s} ideal {_num(v['ideal_h2'])}  MC {_num(v['monte_carlo'], 5)} ± "
                f"{_num(v['standard_error'], 2)} {OUTPUT_UNITS[k]}")
        if lin is not None:
            line += f"  linearized {_num(v['linearized'])}"
        print(line)
    print(f"  wheel lift-off {100 * extra['lift_off_fraction']:.3g} % of the time "
          f"({extra['lift_off_per_s']:.3g} /s), on the stops {100 * extra['stop_fraction']:.3g} % "
          f"({extra['stop_entries_per_s']:.3g} /s), friction power "
          f"{extra['friction_power_w']:.3g} W")


def _cmd_comfort(args):
    from .models.comfort import comfort_reaction, vibration_dose
    from .numerics.h2 import h2_rms
    a_w = h2_rms(args.layout, _parse_set(args.set), _road(args),
                 weighting=args.weighting).body_acceleration
    dose = vibration_dose(a_w, args.duration)
    bands = comfort_reaction(a_w)
    if args.json:
        print(to_json({"layout": args.layout, "weighting": args.weighting, "a_w": a_w,
                       "reaction": list(bands), "duration_s": args.duration,
                       "vdv_expected": dose.expected, "vdv_estimated": dose.estimated}))
        return
    print(f"{args.layout}: ISO 2631-1, {args.weighting}-weighted body acceleration at the strut "
          "(no seat model)")
    print(f"  {_label('a_w', args.weighting):34s} {_num(a_w, 4)} m/s^2")
    print(f"  {'reaction (Annex C, overlapping)':34s} {' / '.join(bands)}")
    print(f"  {'VDV over ' + format(args.duration, 'g') + ' s, exact Gaussian':34s} "
          f"{_num(dose.expected, 4)} m/s^1.75")
    print(f"  {'VDV estimate 1.4 a_w T^(1/4)':34s} {_num(dose.estimated, 4)} m/s^1.75")


def _cmd_ladder(args):
    from .app.ladder_report import ladder_rows
    from .optimization.ladder import ladder
    lad = ladder(_parse_set(args.set), _road(args), objective=args.objective,
                 preview=args.preview, seed=args.seed, quick=args.quick)
    if args.json:
        print(to_json({"goal": lad.goal, "rungs": lad.rows()}))
        return
    print(f"the ladder: {lad.goal}; the quarter car on ISO 8608 roughness "
          f"{lad.road.gq:g} m^3 at {lad.road.v:g} m/s")
    for r in ladder_rows(lad):
        power = f"   force {r['force_rms']} N RMS, {r['mean_power']} W" if r["force_rms"] else ""
        print(f"  {r['name']:58s} J = {r['J']}{power}")
    print("routes:")
    for r in lad.rungs:
        print(f"  {r.name}: {r.route}")


def _parse_ranges(items, option):
    """NAME=LO:HI pairs as {name: (lo, hi)}."""
    out = {}
    for item in items or []:
        name, sep, spec = item.partition("=")
        lo, colon, hi = spec.partition(":")
        try:
            if not (sep and colon):
                raise ValueError
            out[name.strip()] = (float(lo), float(hi))
        except ValueError:
            raise ParameterError(option, item, "takes NAME=LOW:HIGH, e.g. b=50:5000") from None
    return out


def _cmd_envelope(args):
    from .optimization.envelope import Envelope, optimize_envelope, regret_table
    if args.file is not None:
        if args.loads or args.speeds:
            raise ParameterError("--loads", args.loads, "is for an envelope built on the command "
                                 "line; with a FILE, the file holds the scenarios")
        env = Envelope.from_file(args.file)
    else:
        loads = _parse_set(args.loads, "--loads", "loaded=420") if args.loads else None
        env = Envelope.grid(loads=loads, speeds=tuple(args.speeds or (20.0,)),
                            road_classes=tuple(args.road_class or ("C",)))
    res = optimize_envelope(args.layout, env, kind=args.kind,
                            variables=_parse_ranges(args.vary, "--vary") or None,
                            objective=args.objective, seed=args.seed)
    rows = regret_table(res)
    if args.json:
        print(to_json({"layout": res.layout, "kind": res.kind, "design": res.x,
                       "objective": res.objective, "per_scenario": res.per_scenario,
                       "feasible": res.feasible, "regret": res.regret, "table": rows}))
        return
    print(f"{res.layout}: the {res.kind}-case design over {len(env.scenarios)} scenarios, each "
          f"against its own passive car: J = {res.objective:.6g}")
    print("  design: " + ", ".join(f"{k} = {v:.6g}" for k, v in res.x.items()))
    for n in env.names:
        state = "" if res.feasible[n] else "  (worse than passive)"
        print(f"  {n:30s} J = {res.per_scenario[n]:9.5f}   own optimum "
              f"{res.own[n][1]:9.5f}   regret {res.regret[n]:8.5f}{state}")
    print(f"  {len(res.broken_elsewhere)} of the {len(env.scenarios)} scenarios' own optima are "
          "worse than passive in another scenario")


def _vehicle_and_road(args):
    """--vehicle's car with the layout on every strut, and its road (the full car's: two
    isotropic tracks of the one-track road)."""
    if args.vehicle == "quarter":
        return args.layout, _road(args)
    from .models.fullcar import FullCar
    from .models.halfcar import HalfCar
    from .models.road import TwoTrackRoad
    full = args.vehicle == "full"
    car = (FullCar if full else HalfCar)(args.layout, args.layout)
    return car, (TwoTrackRoad(_road(args)) if full else _road(args))


def _cmd_loads(args):
    from .numerics.loads import strut_loads
    car, road = _vehicle_and_road(args)
    loads = strut_loads(car, _parse_set(args.set), road)
    if args.vehicle == "quarter":
        loads = {"": loads}
    d = {strut: {str(k): v for k, v in ld.as_dict().items()} for strut, ld in loads.items()}
    if args.json:
        print(to_json(d[""] if args.vehicle == "quarter" else d))
        return
    for strut, elements in d.items():
        if strut:
            print(f"{strut} strut:")
        for key, v in elements.items():
            _print_load(key, v)


def _cmd_active(args):
    from .optimization.active import active_suspension
    car, road = _vehicle_and_road(args)
    r = active_suspension(car, _parse_set(args.set), road, feedback=args.feedback,
                          force_weight=args.force_weight)
    d = r.as_dict()
    if args.json:
        print(to_json(d))
        return
    print(f"{r.vehicle}, H2-optimal active ({r.feedback} feedback), the actuator beside "
          f"the {args.layout} strut")
    print(f"  route: {r.route}")
    print(f"  goal: {r.goal}: J = {_num(r.J)}")
    for k, v in r.rms.items():
        ratio = f"   ratio {r.ratios[k]:.4f}" if k in r.ratios else ""
        print(f"  {k:32s} {_num(v)} {r.units[k]}{ratio}")
    for a, f, mp, rp in zip(r.actuators, r.force_rms, r.mean_power, r.rms_power):
        name = a.rstrip("_") or "actuator"
        print(f"  {name:8s} force {_num(f, 5)} N RMS, mean power {_num(mp, 4)} W, "
              f"RMS power {_num(rp, 4)} W")


def _print_load(key, v):
    line = f"{key:6s} {v['kind']:8s} force {v['force']:10.5g} N   velocity {v['velocity']:10.5g} m/s"
    if "flywheel_speed" in v:
        fly = v["flywheel_speed"]
        line += ("   flywheel: not defined (b given directly)" if fly != fly else
                 f"   flywheel {fly:.4g} rad/s ({v['flywheel_speed_rpm']:.0f} rpm), "
                 f"unbalance {v['unbalance_force']:.4g} N")
    print(line)


def _cmd_peaks(args):
    from .numerics.frequency import GAIN_UNITS, frequency_peaks
    pk = frequency_peaks(args.layout, _parse_set(args.set), weighting=args.weighting)
    out = _labelled({k: {w: {"frequency_hz": getattr(v, w).frequency_hz,
                             "gain": getattr(v, w).gain}
                         for w in ("low", "high")} for k, v in pk.items()}, args.weighting)
    if args.json:
        print(to_json({"weighting": args.weighting, **out}))
    else:
        for k, v in out.items():
            print(f"{_label(k, args.weighting, short=True):26s} "
                  f"low {v['low']['frequency_hz']:7.3f} Hz {v['low']['gain']:11.6g}   "
                  f"high {v['high']['frequency_hz']:7.3f} Hz {v['high']['gain']:11.6g} "
                  f"{GAIN_UNITS[_raw(k)]}")


def _cmd_optimize(args):
    from .optimization.ga import optimize
    res = optimize(args.layout, params=_parse_set(args.set), road=_road(args), pop_size=args.pop,
                   stall_generations=args.stall, seed=args.seed, progress=not args.no_progress,
                   objective=args.objective, weighting=args.weighting)
    if args.json:
        cert = res.certificate
        print(to_json({"layout": res.layout, "objective_kind": args.objective,
                       "weighting": args.weighting, "params": res.params,
                       "x": res.x, "objective": res.objective,
                       "feasible": res.feasible, "ratios": res.ratios,
                       "rms": _labelled(res.rms.as_dict(), args.weighting),
                       "n_generations": res.n_generations,
                       "certificate": None if cert is None else
                       {"params": cert.params, "objective": cert.objective,
                        "feasible": cert.feasible, "gap": res.gap}}))
    else:
        if args.weighting:
            print(f"(body_acceleration below is a_w, ISO 2631-1 {args.weighting}-weighted)")
        print(res.summary())


def _cmd_sweep(args):
    from .app.sweeps import check_sweep_size, sweep
    from .models.layouts import as_car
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
    if args.out is not None:                # (an empty --out is refused, not ignored)
        _check_output_folder(args.out, "out")
        out_file = os.path.join(args.out, "sweep.npz")
        _check_sweep_file(out_file)         # before the sweep: a file of ours or none
    if args.store is not None:
        _check_output_folder(args.store, "store")
    axes = {name: make() for name, _, make in specs}
    res = sweep(car, params, _road(args), progress=not args.no_progress, store=args.store,
                weighting=args.weighting, **axes)
    summary = {"layout": res.layout, "dims": list(res.dims), "shape": list(res.shape),
               "minimum": {}}
    for k in res.data:
        value, at = res.minimum(k)           # in blocks: a store's arrays stay on disk
        summary["minimum"][k] = {"value": value, "at": {d: _coord(x) for d, x in at.items()}}
    summary["minimum"] = _labelled(summary["minimum"], args.weighting)
    summary["weighting"] = args.weighting
    if out_file:
        from ._io import atomic_write_stream
        os.makedirs(args.out, exist_ok=True)
        _check_sweep_file(out_file)         # again: it may have appeared meanwhile
        # streamed into the file beside it (numpy writes each array in buffered pieces: a
        # store's memory-mapped arrays are not read whole into memory), then renamed
        atomic_write_stream(out_file, lambda f: res.write_npz(
            f, extra={SWEEP_MARK: np.array(SWEEP_FORMAT)}))
        summary["file"] = out_file
    if args.json:
        print(to_json(summary))
    else:
        print(f"{res.layout}: sweep over {', '.join(res.dims)}, shape {res.shape}")
        for k, v in summary["minimum"].items():
            val = "unbounded everywhere" if v["value"] is None else f"{v['value']:.6g}"
            print(f"  min {_label(k, args.weighting, short=True):26s} {val} at {v['at']}")
        if out_file:
            print(f"  written: {out_file}")


def _cmd_reproduce(args):
    from .paper import reproduce
    out = reproduce(args.out, quick=args.quick, seed=args.seed, progress=not args.no_progress)
    if args.json:
        print(to_json({"report": out}))
    else:
        print(f"report written to {out}")


def _cmd_verify(args):
    from .app.verify import verify_report
    check = verify_report(args.folder)
    if args.json:
        print(to_json({"folder": check.folder, "ok": check.ok, "problems": list(check.problems),
                       "files": len(check.files), "tables": check.tables,
                       "figures": check.figures}))
    else:
        print(check.summary())
    return 0 if check.ok else 1


def _cmd_atlas(args):
    from .app.atlas_report import atlas_report
    extra = {}
    if args.vehicle != "quarter":
        from .models.fullcar import FullCar
        from .models.halfcar import HalfCar
        if args.weighting is not None:
            raise ParameterError("--weighting", args.weighting, "applies to the quarter car's "
                                 "atlas; the vehicles' atlas is judged unweighted here")
        extra = {"vehicle": (FullCar if args.vehicle == "full" else HalfCar)("passive", "passive"),
                 "axles": args.axles}
    result, out = atlas_report(args.out, args.max_elements, max_inerters=args.max_inerters,
                               objective=args.objective, seed=args.seed,
                               weighting=args.weighting, bound_degrees=args.bound,
                               progress=not args.no_progress, **extra)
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


def _network_rows(net):
    """Each element of a realized network as {"kind", "value", "unit"}."""
    from .networks.network import Damper, Inerter, Spring
    kinds = {Spring: ("spring", "k", "N/m"), Damper: ("damper", "c", "N s/m"),
             Inerter: ("inerter", "b", "kg")}
    rows = []
    for el in ([] if net is None else net.elements()):
        kind, attr, unit = kinds[type(el)]
        rows.append({"kind": kind, "value": getattr(el, attr), "unit": unit})
    return rows


def _poly_text(c):
    """A polynomial in s as a person writes it (6 significant digits)."""
    n = len(c) - 1
    terms = []
    for i, a in enumerate(c):
        if a == 0:
            continue
        power = n - i
        s = "" if power == 0 else ("s" if power == 1 else f"s^{power}")
        terms.append(f"{a:.6g}" + (" " + s if s else ""))
    return " + ".join(terms).replace("+ -", "- ") or "0"


def _cmd_realize(args):
    from .networks.synthesis import realize
    r = realize(args.admittance, form=args.form)
    if args.json:
        print(to_json({"admittance": args.admittance, "num": list(r.num), "den": list(r.den),
                       "network": None if r.network is None else str(r.network),
                       "n_elements": r.n_elements, "method": r.method, "error": r.error,
                       "elements": _network_rows(r.network)}))
        return
    print(f"Y(s) = ({_poly_text(r.num)}) / ({_poly_text(r.den)})   [N s/m], positive real")
    print(f"realized ({r.method}, {r.n_elements} elements, admittance error {r.error:.1e}):")
    print(f"  {r.network}")


def _cmd_bound(args):
    from .networks.synthesis import realize
    from .optimization.bound import optimize_positive_real
    res = optimize_positive_real(args.layout, degree=args.degree, objective=args.objective,
                                 params=_parse_set(args.set), road=_road(args), b_max=args.b_max,
                                 seed=args.seed, starts=args.starts, progress=not args.no_progress,
                                 weighting=args.weighting,
                                 atlas=None if args.atlas == "none" else "auto")
    real = realize(res.admittance)          # the whole strut, its spring k/s included
    num, den = (np.asarray(x[0][0], float).tolist() for x in (res.admittance.num, res.admittance.den))
    if args.json:
        print(to_json({"degree": res.degree, "objective_kind": args.objective,
                       "weighting": args.weighting, "objective": res.objective,
                       "feasible": res.feasible, "ratios": res.ratios,
                       "rms": _labelled(res.rms, args.weighting), "inertance_at_infinity": res.inertance,
                       "admittance": {"num": num, "den": den},
                       "poles": [[float(p.real), float(p.imag)] for p in res.poles],
                       "zeros": [[float(z.real), float(z.imag)] for z in res.zeros],
                       "search": {"starts": res.starts, "gap": res.gap,
                                  "gap_means": _GAP_MEANS, "start": res.start,
                                  "outcomes": dict(res.outcomes),
                                  "skipped": dict(res.skipped)},
                       "realization": {"network": str(real.network), "n_elements": real.n_elements,
                                       "method": real.method, "error": real.error,
                                       "rounding": real.rounding,
                                       "elements": _network_rows(real.network)}}))
        return
    state = "feasible" if res.feasible else "infeasible"
    print(f"positive-real bound, degree {res.degree}: J = {res.objective:.6g} ({state})")
    for k, v in res.ratios.items():
        print(f"  {_label(k if not args.weighting or k != 'body_acceleration' else 'a_w', args.weighting, True):34s}"
              f" ratio to passive {v:.6g}")
    print(f"  Y(s) = ({_poly_text(num)}) / ({_poly_text(den)})   [N s/m]")
    atlas = sum(k.startswith("atlas ") for k, _ in res.outcomes)
    print(f"  best found from: the global search, the series layout, {atlas} atlas "
          f"structures, {res.starts} local starts; it descends from: {res.start}")
    print(f"  gap {res.gap:.3g} ({_GAP_MEANS})")
    print(f"  realized ({real.method}, {real.n_elements} elements, the spring k included): "
          f"{real.network}")


#: What the bound's gap is, printed beside it.
_GAP_MEANS = ("the global search's polished J minus the best J of the other starts (the "
              "series layout, the atlas structures, the local starts): > 0 means a start "
              "found a better design than the global search did, <= 0 that none did; the "
              "result is the best of all, never above an atlas structure's optimum, a "
              "best-found value, not a proven optimum")


class _SynthesisForms:
    """The choices of ``realize --form`` (:data:`isd_control.networks.synthesis.FORMS`), read
    when argparse first needs them: building the parser (``--version``, any other command)
    does not import the synthesis and what it needs."""

    def _forms(self):
        from .networks.synthesis import FORMS
        return FORMS

    def __iter__(self):
        return iter(self._forms())

    def __contains__(self, value):
        return value in self._forms()


def _objective(text):
    from .optimization.objective import Goal
    try:
        Goal.parse(text)
    except (ParameterError, ParameterTypeError) as err:
        raise argparse.ArgumentTypeError(str(err))
    return text


def _typed(parse, check):
    """An argparse type: `parse` the text, then the library's own check (:mod:`isd_control.errors`),
    so the command line allows exactly what the functions do; a refusal becomes argparse's
    one-line error naming the option, with the check's own words."""
    def convert(text):
        try:
            value = parse(text)
        except ValueError:
            value = text                        # the check names what is allowed
        try:
            return check(value)
        except (ParameterError, ParameterTypeError) as err:
            raise argparse.ArgumentTypeError(f"invalid value {text!r}: {err.allowed}")
    return convert


_count = _typed(int, lambda v: check_count("count", v, 0))
_positive_int = _typed(int, lambda v: check_count("count", v, 1))
_seed = _typed(int, lambda v: check_seed("seed", v, generator=False))
_positive_float = _typed(float, lambda v: check_positive("value", v))
_nonnegative_float = _typed(float, lambda v: check_nonnegative("value", v))


def _add_weighting(p, what="report"):
    p.add_argument("--weighting", choices=("Wk", "Wd", "We"), default=None,
                   help=f"{what} the body acceleration ISO 2631-1 weighted, as a_w (Wk: vertical "
                        "comfort)")


def _add_objective(p):
    p.add_argument("--objective", type=_objective, default="eq11",
                   help="eq11 (default), or an output minimized with the other two not worse "
                        "than passive: body_acceleration, suspension_working_space, "
                        "dynamic_tire_load")


def _add_method(p):
    p.add_argument("--method", default="fast", choices=("fast", "control", "exact"),
                   help="fast: batched polynomial path, checked; control: python-control state "
                        "space and Lyapunov; exact: 60-digit reference (default fast)")


def build_parser():
    """The argument parser of ``isd-control``; each subcommand's handler is its ``func``.

    Examples
    --------
    >>> build_parser().parse_args(["rms", "series", "--set", "c=1200"]).set
    ['c=1200']
    >>> build_parser().parse_args(["mc", "passive"]).func.__name__
    '_cmd_mc'
    """
    p = _Parser(prog="isd-control", description="Vehicle suspensions with inerters: exact RMS "
                "(quarter and half car), Monte Carlo, comfort, loads, peaks, optimization, "
                "sweeps, the structure atlas and the paper reproduction.")
    p.add_argument("--version", action="version", version=f"isd-control {__version__}")
    p.add_argument("--traceback", action="store_true",
                   help="on an internal error, show the Python traceback (for developers)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name, func, help):
        s = sub.add_parser(name, help=help, description=help)
        s.set_defaults(func=func, options=s.options)   # (filled as its options are added)
        return s

    r = command("reproduce", _cmd_reproduce,
                "recompute every table and figure of the paper into a report")
    r.add_argument("--out", required=True, help="report folder (new, empty, or a previous report, "
                   "which is replaced whole at the end)")
    r.add_argument("--quick", action="store_true", help="reduced grids and GA (a smoke run)")
    r.add_argument("--seed", type=_seed, default=0, help="seed of the GA and simulations (default 0)")
    _add_progress(r)
    _add_json(r)
    s = command("verify", _cmd_verify, "check a report folder against its manifest: every "
                "file there with its checksum, nothing foreign, tables with rows, figures, no "
                "NaN (exit 0: sound, 1: a problem named)")
    s.add_argument("folder", help="the report folder (of reproduce or atlas)")
    _add_json(s)
    s = command("rms", _cmd_rms, "RMS responses of one design on any vehicle: the quarter car's "
                "body acceleration, working space, tire load; the half and full car's every output")
    _add_design(s)
    _add_road(s)
    _add_method(s)
    s.add_argument("--weighting", choices=("iso", "Wk", "Wd", "We"), default=None,
                   help="ISO 2631-1 weighting: iso on every vehicle (each acceleration by its "
                        "axis: vertical Wk, pitch and roll We); the quarter car's body "
                        "acceleration also by a filter's name, reported as a_w")
    s.add_argument("--vehicle", choices=("quarter", "half", "full"), default="quarter",
                   help="quarter car (default), or the half car (the layout on both axles) or "
                        "the full car (at all four corners; a two-track road)")
    s.add_argument("--rear", default=None, metavar="LAYOUT",
                   help="the half or full car's rear strut layout (default the layout)")
    s.add_argument("--coherence", type=_coherence, default=None,
                   help="the full car's left-right coherence of the tracks: isotropic "
                        "(default), coherent, independent, or a corner wavenumber [rad/m]")
    s.add_argument("--seat", choices=("none", "rigid", "suspended"), default=None,
                   help="the full car's seat at seat_x, seat_y (--set; suspended: seat_m, "
                        "seat_k, seat_c): its acceleration and the vibration total value a_v")
    _add_json(s)
    s = command("halfcar", _cmd_halfcar_alias, "deprecated: 'rms FRONT --rear REAR --vehicle "
                "half' (RMS of a half car, the rear road the front one delayed)")
    s.add_argument("front", help="front strut layout: passive, series, parallel")
    s.add_argument("rear", help="rear strut layout")
    s.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="body ms, iy, lf, lr, muf, mur, ktf, ktr; struts front_c=..., rear_b=...; "
                        "a strut name without prefix sets both axles")
    _add_road(s)
    s.add_argument("--method", default="fast", choices=("fast", "control"),
                   help="fast: scipy's Lyapunov solver; control: control.lyap (default fast)")
    s.add_argument("--weighting", choices=("none", "iso"), default="none",
                   help="iso: heave and body points Wk-, pitch We-weighted (ISO 2631-1)")
    _add_json(s)
    s = command("fullcar", _cmd_fullcar_alias, "deprecated: 'rms FRONT --rear REAR --vehicle "
                "full' (RMS of a full car on a two-track road, the rear wheels delayed)")
    s.add_argument("front", help="front strut layout: passive, series, parallel")
    s.add_argument("rear", help="rear strut layout")
    s.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="body ms, ix, iy, lf, lr, tf, tr, muf, mur, ktf, ktr, karf, karr (and the "
                        "seat's); struts by corner fl_c=..., by axle front_b=..., or bare for "
                        "all four corners")
    _add_road(s)
    s.add_argument("--coherence", type=_coherence, default="isotropic",
                   help="left-right coherence of the tracks: isotropic (default), coherent, "
                        "independent, or a corner wavenumber [rad/m]")
    s.add_argument("--method", default="fast", choices=("fast", "control"),
                   help="fast: scipy's Lyapunov solver; control: control.lyap (default fast)")
    s.add_argument("--weighting", choices=("none", "iso"), default="none",
                   help="iso: heave and body accelerations Wk-, pitch and roll We-weighted "
                        "(ISO 2631-1)")
    s.add_argument("--seat", choices=("none", "rigid", "suspended"), default="none",
                   help="a seat at seat_x, seat_y (--set; suspended: seat_m, seat_k, seat_c): "
                        "its vertical acceleration and the vibration total value a_v")
    _add_json(s)
    s = command("mc", _cmd_mc, "Monte Carlo RMS on a simulated random road beside the exact "
                "H2 value, with standard errors and z-scores")
    _add_design(s)
    _add_road(s)
    s.add_argument("--duration", type=_positive_float, default=200.0,
                   help="simulated time of each replicate [s] (default 200)")
    s.add_argument("--dt", type=_positive_float, default=0.01, help="time step [s] (default 0.01)")
    s.add_argument("--replicates", type=_positive_int, default=20,
                   help="independent replicates (default 20)")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the road (default 0)")
    _add_weighting(s)
    _add_json(s)
    s = command("nonlinear", _cmd_nonlinear, "a real device (friction, backlash, coupling, end "
                "stops, asymmetric damping) on the random road by simulation, beside the ideal "
                "device's exact H2")
    s.add_argument("layout", help="a registered layout (passive, series, parallel, ...): "
                   "passive and series written out, any other by its node equations")
    s.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="vehicle and strut parameters (SI units)")
    _add_road(s)
    s.add_argument("--friction", type=float, default=0.0, help="Coulomb friction [N]")
    s.add_argument("--friction-viscous", type=float, default=0.0, help="[N s/m]")
    s.add_argument("--backlash", type=float, default=0.0, help="dead band [m] (with --coupling)")
    s.add_argument("--coupling", type=float, default=math.inf, help="screw-flywheel stiffness "
                   "[N/m] (default rigid)")
    s.add_argument("--stop-travel", type=float, default=math.inf, help="end stops at ± [m]")
    s.add_argument("--stop-stiffness", type=float, default=1e6, help="[N/m] (default 1e6)")
    s.add_argument("--rebound-ratio", type=float, default=1.0,
                   help="c_rebound / c_compression (default 1)")
    s.add_argument("--clutch-force", type=float, default=math.inf,
                   help="a slipping clutch to the flywheel transmitting at most this force [N]")
    s.add_argument("--control", choices=("none", "skyhook", "groundhook", "inerter",
                                         "ideal-skyhook"), default="none",
                   help="a semi-active law for the damper (inerter: the series strut's "
                        "inertance switched), or the ideal skyhook reference")
    s.add_argument("--mode", choices=("on-off", "continuous"), default="on-off",
                   help="the law's mode (default on-off)")
    s.add_argument("--control-gain", type=float, default=2500.0,
                   help="the law's c_sky or c_ground [N s/m] (default 2500)")
    s.add_argument("--duration", type=_positive_float, default=30.0,
                   help="recorded time of each replicate [s] (default 30)")
    s.add_argument("--dt", type=_positive_float, default=1e-3, help="time step [s] (default 1e-3)")
    s.add_argument("--replicates", type=_positive_int, default=8,
                   help="replicates (default 8)")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the road (default 0)")
    _add_json(s)
    s = command("comfort", _cmd_comfort, "ISO 2631-1 ride comfort of one design: a_w, the "
                "Annex C reaction bands, the vibration dose value over a duration")
    _add_design(s)
    _add_road(s)
    s.add_argument("--weighting", choices=("Wk", "Wd", "We"), default="Wk",
                   help="frequency weighting (default Wk: vertical, seated)")
    s.add_argument("--duration", type=_positive_float, default=3600.0,
                   help="exposure for the vibration dose value [s] (default 3600)")
    _add_json(s)
    s = command("active", _cmd_active, "the H2-optimal active suspension of a vehicle (an "
                "actuator across each strut; LQR or LQG from the measured accelerations and "
                "deflections), its weights chosen for eq. (11): the limit beside the passive "
                "struts, with its forces and power")
    _add_design(s)
    _add_road(s)
    s.add_argument("--feedback", choices=("state", "output"), default="state",
                   help="state: full-state feedback, the road under each wheel known; "
                        "output: from measured accelerations and deflections with sensor "
                        "noise (default state)")
    s.add_argument("--force-weight", type=float, default=0.0,
                   help="weight on each actuator's mean square force [1/N^2] (default 0: "
                        "the force is free, the limit)")
    s.add_argument("--vehicle", choices=("quarter", "half", "full"), default="quarter",
                   help="quarter car (default), or the half or full car with the layout on "
                        "every strut and an actuator beside each")
    _add_json(s)
    s = command("envelope", _cmd_envelope, "one strut for a set of scenarios (load cases, "
                "speeds, road classes; from a TOML/JSON file or crossed here): the worst-case "
                "or mean design beside each scenario's own optimum, and the regret")
    s.add_argument("file", nargs="?", default=None,
                   help="a TOML or JSON file of [[scenario]] tables (default: --loads x --speeds)")
    s.add_argument("--layout", default="series", help="the layout (default series)")
    s.add_argument("--loads", nargs="+", default=[], metavar="NAME=MS",
                   help="load cases by their sprung mass [kg] (default Table 1's)")
    s.add_argument("--speeds", nargs="+", type=_positive_float, default=[], metavar="V",
                   help="speeds [m/s] (default 20)")
    s.add_argument("--road-class", nargs="+", default=[], metavar="CLASS",
                   help="ISO 8608 classes (default C)")
    s.add_argument("--kind", choices=("worst", "mean"), default="worst",
                   help="the worst case (min-max, default) or the weighted mean")
    s.add_argument("--vary", nargs="+", default=[], metavar="NAME=LOW:HIGH",
                   help="the design variables and ranges (default the layout's: e, c, p)")
    s.add_argument("--objective", default=None, help="the goal in each scenario: eq11 "
                   "(default) or an output name")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the search (default 0)")
    _add_json(s)
    s = command("ladder", _cmd_ladder, "every kind of suspension of the quarter car on one "
                "road and goal: passive, the inerter layouts, the best atlas structure, the "
                "positive-real bound of each degree, semi-active, active and with preview")
    s.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="the car's ms, mu, k, kt (SI units)")
    _add_road(s)
    s.add_argument("--objective", default=None, help="the goal: eq11 (default), an output "
                   "name (the others not worse than passive)")
    s.add_argument("--preview", type=_nonnegative_float, default=0.2,
                   help="the preview rung's look-ahead [s] (default 0.2)")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the searches (default 0)")
    s.add_argument("--quick", action="store_true", help="a smoke run: the bound of degree 1, "
                   "the atlas of two elements, a short simulation")
    _add_json(s)
    s = command("loads", _cmd_loads, "RMS force and velocity of every strut element, flywheel "
                "speed and unbalance force of one design")
    _add_design(s)
    _add_road(s)
    s.add_argument("--vehicle", choices=("quarter", "half", "full"), default="quarter",
                   help="quarter car (default), or the layout on both axles of the half car or "
                        "at all four corners of the full car (isotropic two-track road): the "
                        "loads of each strut (parameters prefixed front_, fl_, ... or bare)")
    _add_json(s)
    s = command("peaks", _cmd_peaks, "body-mode and wheel-hop peaks of the three gains per unit "
                "road displacement (road-independent)")
    _add_design(s)
    _add_weighting(s)
    _add_json(s)
    s = command("optimize", _cmd_optimize, "the paper's GA on the unified objective, certified")
    _add_design(s)
    _add_road(s)
    _add_objective(s)
    _add_weighting(s, "judge")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the GA (default 0)")
    s.add_argument("--pop", type=_positive_int, default=40, help="population size (default 40)")
    s.add_argument("--stall", type=_positive_int, default=200,
                   help="stop after this many generations without improvement (default 200)")
    _add_progress(s)
    _add_json(s)
    s = command("atlas", _cmd_atlas, "optimize and certify every series-parallel strut "
                "structure k ∥ X, ranked, into a report folder")
    s.add_argument("--max-elements", type=_positive_int, default=4,
                   help="largest network X besides the main spring (default 4)")
    s.add_argument("--max-inerters", type=_count, default=1,
                   help="at most this many inerters per structure (default 1)")
    _add_objective(s)
    s.add_argument("--out", required=True, help="report folder (new, empty, or a previous "
                   "report, which is replaced whole at the end)")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the atlas (default 0)")
    s.add_argument("--bound", type=_positive_int, action="append", default=[], metavar="DEGREE",
                   help="add the positive-real bound of this degree to the report (repeat for "
                        "more; about 10-30 s each)")
    _add_weighting(s, "judge")
    s.add_argument("--vehicle", choices=("quarter", "half", "full"), default="quarter",
                   help="the structures on the passive half or full car's struts (--axles)")
    s.add_argument("--axles", choices=("front", "rear", "both"), default="both",
                   help="which struts of --vehicle the structures replace (default both)")
    _add_progress(s)
    _add_json(s)
    s = command("bound", _cmd_bound, "the best strut among all positive-real admittances of a "
                "degree (a bound no network of that degree beats), realized as a network")
    s.add_argument("layout", nargs="?", default="passive",
                   help="layout whose car carries the strut (its strut is replaced; default passive)")
    s.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                   help="vehicle parameters ms, mu, k, kt (SI units)")
    s.add_argument("--degree", type=_positive_int, default=2,
                   help="McMillan degree of the strut beyond its static spring (default 2)")
    s.add_argument("--b-max", type=_nonnegative_float, default=None,
                   help="largest inertance at infinity [kg] (default the atlas's, ~9475)")
    _add_objective(s)
    _add_road(s)
    _add_weighting(s, "judge")
    s.add_argument("--seed", type=_seed, default=0, help="seed of the search (default 0)")
    s.add_argument("--starts", type=_count, default=32,
                   help="local starts from a Sobol sample (default 32)")
    s.add_argument("--atlas", choices=("auto", "none"), default="auto",
                   help="start also from every atlas structure of up to degree + 1 elements "
                        "at its optimum, so the bound is never above one (default auto)")
    _add_progress(s)
    _add_json(s)
    s = command("realize", _cmd_realize, "a network of springs, dampers and inerters for a "
                "positive-real admittance")
    s.add_argument("admittance", help="Y(s) [N s/m] as a rational expression in s, e.g. "
                   "'1000 + 22000/s' or '(s^2 + s + 1)/(s^2 + s + 4)'")
    s.add_argument("--form", choices=_SynthesisForms(), default="auto", metavar="FORM",
                   help="auto (any positive-real Y: Foster removals, dampers, Bott-Duffin steps "
                        "as bridges of one element fewer), bott-duffin (the same, series-parallel), "
                        "or a canonical form of a Y of springs and inerters, springs and dampers, "
                        "or inerters and dampers: foster1, foster2, cauer1, cauer2 (default auto)")
    _add_json(s)
    s = command("sweep", _cmd_sweep, "RMS values over a grid of parameters")
    _add_design(s)
    _add_road(s)
    s.add_argument("--axis", action="append", default=[], metavar="NAME=START:STOP:NUM",
                   help="a swept parameter, NAME=START:STOP:NUM or NAME=V1,V2,... (repeat for "
                        "more axes, each name once)")
    s.add_argument("--out", help="write sweep.npz into this folder")
    s.add_argument("--store", help="chunk store folder (resumable, verified; needed beyond "
                   "2 GiB of results)")
    _add_weighting(s)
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
    _printable_streams()
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():        # restored on return (main may be called again)
            warnings.showwarning = _one_line_warning
            status = args.func(args)
    except (ParameterError, ParameterTypeError) as err:
        sys.stderr.write(f"isd-control: error: {_error_text(err, args.options)}\n")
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
    return status or 0


if __name__ == "__main__":
    sys.exit(main())
