"""What the README tells a user to type, run as written (read from README.md itself).

Every command line of the README's "The command line" section is executed as a user would
(the installed ``isd-control`` in a fresh folder): an edited example is tested as it now
reads. The set-up commands (the full report, the test run, the documentation) are what
``.ci/run`` runs; here they are checked to be the commands it runs.
"""

import importlib.util
import os
import re
import shlex
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")
#: Longest an example may take [s]: an example slower than this belongs in a notebook or
#: the guide, not in the README's list of commands a user tries first.
EXAMPLE_TIME_LIMIT = 60.0
#: A NaN as Python and numpy print one ("nan"; prose may say "NaN", as verify's "no NaN" does)
NAN = re.compile(r"(?<![A-Za-z_])nan(?![A-Za-z_])")


def _load_reader():
    spec = importlib.util.spec_from_file_location("readme_commands",
                                                  os.path.join(ROOT, ".ci", "readme_commands.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.section_commands


#: The reader CI uses for the set-up commands (one reader for both).
section_commands = _load_reader()


def program_of(line):
    """The program a command line runs (its first word as the shell reads it)."""
    words = shlex.split(line, comments=True)
    return words[0] if words else None


def readme_text():
    with open(README, encoding="utf-8") as f:
        return f.read()


COMMANDS = [c for c in section_commands(readme_text(), "The command line")
            if program_of(c) == "isd-control"]


def command_groups(commands):
    """The commands in runs a user would type in one folder: a command that reads a folder
    an earlier one wrote (``--out X``, then ``verify X``) runs after it, in its folder.

    Examples
    --------
    >>> command_groups(["a --out r", "b", "verify r"])
    [('a --out r', 'verify r'), ('b',)]
    """
    groups, made = [], {}
    for c in commands:
        words = shlex.split(c, comments=True)
        reads = [made[w] for w in words[1:] if w in made]
        if reads:
            groups[reads[0]] = groups[reads[0]] + (c,)
            continue
        groups.append((c,))
        for a, b in zip(words, words[1:]):
            if a == "--out":
                made[b] = len(groups) - 1
    return groups


def test_the_readme_lists_every_subcommand():
    from isd_control.cli import build_parser
    sub = next(a for a in build_parser()._subparsers._group_actions)
    listed = {shlex.split(c, comments=True)[1] for c in COMMANDS}
    # the deprecated commands (kept one release) are not shown: what replaces them is
    current = {a.dest for a in sub._choices_actions if not a.help.startswith("deprecated:")}
    assert listed == current, current ^ listed


def _run(command, cwd, timeout=EXAMPLE_TIME_LIMIT):
    """Run a command line as the user's shell would (bash), the installed ``isd-control``
    (beside this interpreter) first on the PATH."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST")}
    env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
    t0 = time.perf_counter()
    proc = subprocess.run(["bash", "-c", command], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env, stdin=subprocess.DEVNULL)
    return proc, time.perf_counter() - t0


def check_commands(commands, folder):
    """Run `commands` in order in `folder` as the user's shell would; fail on a non-zero
    exit, a traceback, no output, a NaN printed or a run over EXAMPLE_TIME_LIMIT."""
    for command in commands:
        proc, took = _run(command, folder)
        shown = f"$ {command}\n--- stdout\n{proc.stdout[-3000:]}\n--- stderr\n{proc.stderr[-3000:]}"
        assert proc.returncode == 0, shown
        assert "Traceback" not in proc.stderr and "internal error" not in proc.stderr, shown
        assert proc.stdout.strip(), shown                       # it says something
        assert not NAN.search(proc.stdout), shown               # never a silent NaN
        assert took < EXAMPLE_TIME_LIMIT, f"{command}: {took:.1f} s"


@pytest.mark.slow
@pytest.mark.parametrize("commands", command_groups(COMMANDS), ids=lambda g: g[0][:60])
def test_every_readme_command_runs_as_written(commands, tmp_path):
    check_commands(commands, tmp_path)


def test_the_examples_are_all_run():
    # every README command is in exactly one group, in the README's order within it
    flat = [c for g in command_groups(COMMANDS) for c in g]
    assert sorted(flat) == sorted(COMMANDS) and len(COMMANDS) >= 15


@pytest.mark.parametrize("broken", [
    "isd-control rms series --set e=-1   # a value out of range",
    "isd-control rms no-such-layout",
    "isd-control verify no-such-report",
    "isd-control peaks passive --weighting Wx"])
def test_a_broken_example_fails_the_check(broken, tmp_path):
    # a README whose example was broken by an edit: read as the real one is, it fails
    text = readme_text().replace("    isd-control peaks passive --weighting Wk",
                                 "    " + broken, 1)
    assert "    " + broken in text
    commands = [c for c in section_commands(text, "The command line")
                if program_of(c) == "isd-control"]
    assert broken in commands
    with pytest.raises(AssertionError):
        check_commands([broken], tmp_path)


def test_ci_runs_the_readme_setup_commands():
    # .ci/run takes the set-up section's commands from the README itself
    setup = section_commands(readme_text(), "Set-up")
    assert any("isd-control reproduce --out report" in c for c in setup), setup
    assert any("isd-control verify report" in c for c in setup), setup
    assert any("pytest" in c for c in setup), setup
    with open(os.path.join(ROOT, ".ci", "run"), encoding="utf-8") as f:
        ci = f.read()
    assert "readme_commands.py" in ci
    proc = subprocess.run([sys.executable, os.path.join(ROOT, ".ci", "readme_commands.py"),
                           README], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == setup
