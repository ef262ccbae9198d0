"""The full paper report (``isd-control reproduce``): its time per section, against a baseline.

Usage (from the repository root)::

    python benchmarks/reproduce.py --baseline e096f50      # the tree before issue 38
    python benchmarks/reproduce.py --quick                 # the quick report only (a smoke run)

Measured in one run, each tree in a fresh interpreter (``PYTHONPATH``), one after the other:
the study of the full report (``compute_study()``), section by section (a section is what
runs between two of the run's progress lines), then its rendering into a folder. The
baseline revision is checked out into a temporary git worktree; the issue-38 baseline's
rendering of the full report fails (its erosion table), so only its computing is timed. The
sections of the two trees are matched by name where they share one; the totals are the
measure.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
from ab import worktree  # noqa: E402

_CHILD = r"""
import json, os, sys, time
import isd_control
from isd_control import _progress
from isd_control.paper import report
quick = sys.argv[1] == "quick"
marks = []
log = _progress.Progress.log
def timed(self, text):
    marks.append((time.perf_counter(), text))
    return log(self, text)
_progress.Progress.log = timed
t0 = time.perf_counter()
study = report.compute_study(quick=quick, seed=0)
t1 = time.perf_counter()
sections, rendered = {}, None
labels = [m for m in marks if not m[1].endswith(" s)")]     # a section's first line
for (t, text), (t_next, _) in zip(labels, labels[1:] + [(t1, "")]):
    sections[text.removesuffix(" ...")] = t_next - t
try:
    report.write_report(study, os.path.join(sys.argv[2], "report"))
    rendered = time.perf_counter() - t1
except Exception as err:
    rendered = f"failed: {type(err).__name__}"
print(json.dumps({"where": isd_control.__file__, "compute": t1 - t0, "sections": sections,
                  "render": rendered}))
"""


def _run(tree, quick):
    env = dict(os.environ, PYTHONPATH=tree)
    with tempfile.TemporaryDirectory() as out:
        proc = subprocess.run([sys.executable, "-c", _CHILD, "quick" if quick else "full", out],
                              env=env, capture_output=True, text=True, check=True, cwd=out)
    res = json.loads(proc.stdout.strip().splitlines()[-1])
    if not res["where"].startswith(tree):
        raise SystemExit(f"the child imported {res['where']}, not {tree}")
    return res


def _table(base, this, base_name):
    names = list(this["sections"]) + [n for n in (base or {}).get("sections", {})
                                      if n not in this["sections"]]
    head = ("| section | " + (f"baseline {base_name} [s] | " if base else "")
            + "this tree [s] |" + (" ratio |" if base else ""))
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for n in names:
        a = (base or {}).get("sections", {}).get(n)
        b = this["sections"].get(n)
        cells = [n] + ([f"{a:.1f}" if a is not None else "-"] if base else []) + \
            [f"{b:.1f}" if b is not None else "-"]
        if base:
            cells.append(f"{b / a:.2f}x" if a and b is not None else "")
        lines.append("| " + " | ".join(cells) + " |")

    def fmt(v):
        return f"{v:.1f}" if isinstance(v, float) else str(v)
    total = ["**the study**"] + ([f"{base['compute']:.1f}"] if base else []) + \
        [f"{this['compute']:.1f}"] + ([f"{this['compute'] / base['compute']:.2f}x"] if base else [])
    render = ["rendering the report"] + ([fmt(base["render"])] if base else []) + \
        [fmt(this["render"])] + ([""] if base else [])
    lines += ["| " + " | ".join(total) + " |", "| " + " | ".join(render) + " |"]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", help="git revision to measure beside this tree")
    ap.add_argument("--quick", action="store_true", help="the quick report (a smoke run)")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the table into section 'reproduce' of this page")
    args = ap.parse_args(argv)
    base = None
    if args.baseline:
        tree = worktree(args.baseline)
        try:
            base = _run(tree, args.quick)
        finally:
            subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", tree],
                           capture_output=True)
    this = _run(ROOT, args.quick)
    with docs_tables.tee_into_docs(args.docs, "reproduce"):
        kind = "quick" if args.quick else "full"
        print(f"machine: {docs_tables.machine_description()}; the {kind} report, seed 0, "
              "each tree in a fresh process, one after the other")
        print()
        print(_table(base, this, args.baseline))
        total = this["compute"] + (this["render"] if isinstance(this["render"], float) else 0)
        print()
        print(f"this tree, study and rendering: {total:.1f} s"
              + ("" if base is None else f"; the baseline's study alone: {base['compute']:.1f} s"))


if __name__ == "__main__":
    main()
