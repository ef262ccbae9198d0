"""isd-control verify: a report folder read back against its manifest, every problem named."""

import json
import os

import matplotlib
import pytest

matplotlib.use("Agg")

from isd_control.app._report import MANIFEST, write_report_folder          # noqa: E402
from isd_control.app.verify import verify_report                             # noqa: E402
from isd_control.cli import main                                            # noqa: E402


def _render(F, rows=None, nan=False):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    F.figure("line", fig)
    F.table("t", rows or [{"a": 1.0, "b": float("nan") if nan else 2.0},
                          {"a": 3.0, "c": "x"}])          # rows of two kinds (a column missing)
    F.write("report.md", b"# a report\n")
    F.manifest({"generator": "test"})


@pytest.fixture
def report(tmp_path):
    out = tmp_path / "r"
    write_report_folder(out, _render)
    return out


def test_a_sound_report_is_sound(report):
    check = verify_report(report)
    assert check.ok, check.problems
    assert (check.tables, check.figures) == (1, 1)
    assert sorted(check.files) == ["line.png", "report.md", "t.csv", "t.json"]
    # the table kept both kinds of rows' columns: empty CSV cells, JSON nulls
    assert (report / "t.csv").read_text().splitlines() == ["a,b,c", "1.0,2.0,", "3.0,,x"]
    assert json.loads((report / "t.json").read_text())[1] == {"a": 3.0, "b": None, "c": "x"}
    assert main(["verify", str(report)]) == 0


@pytest.mark.parametrize("damage, expected", [
    (lambda d: (d / "t.csv").write_text("a,b,c\n9,9,9\n"), "t.csv: changed"),
    (lambda d: os.remove(d / "line.png"), "line.png: missing"),
    (lambda d: (d / "notes.txt").write_text("mine"), "notes.txt: not listed"),
    (lambda d: os.remove(d / MANIFEST), "no manifest.json"),
    (lambda d: (d / MANIFEST).write_text("{"), "not an isd_control report"),
    (lambda d: (d / MANIFEST).write_text('{"format": "other"}'), "not an isd_control report"),
])
def test_each_kind_of_damage_is_named(report, damage, expected, capsys):
    damage(report)
    check = verify_report(report)
    assert not check.ok and any(expected in p for p in check.problems), check.problems
    assert main(["verify", str(report)]) == 1
    assert expected in capsys.readouterr().out


def test_a_nan_an_empty_table_and_a_broken_figure_are_named(tmp_path):
    out = tmp_path / "n"
    write_report_folder(out, lambda F: _render(F, nan=True))
    assert any("t.csv: line 2 names nan" in p for p in verify_report(out).problems)

    def bad(F):
        F.write("empty.csv", b"a,b\n")                 # a header and no rows
        F.write("figure.png", b"")                     # no image
        F.write("fake.png", b"GIF89a....")
        F.manifest({"generator": "test"})
    out = tmp_path / "b"
    write_report_folder(out, bad)
    problems = verify_report(out).problems
    for expected in ("empty.csv: a table without rows", "figure.png: not a PNG",
                     "fake.png: not a PNG"):
        assert any(expected in p for p in problems), problems


def test_a_table_is_never_written_without_rows(tmp_path):
    with pytest.raises(ValueError, match="no rows"):
        write_report_folder(tmp_path / "x", lambda F: F.table("t", []))
    assert not os.path.exists(tmp_path / "x")                    # complete or absent


def test_a_missing_folder_is_a_problem_not_a_crash(tmp_path, capsys):
    assert main(["verify", str(tmp_path / "none")]) == 1
    assert "is not a folder" in capsys.readouterr().out
    assert main(["verify", str(tmp_path / "none"), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["ok"] is False
