"""Every figure the reports save, inspected as a reviewer would: labelled axes with units,
legends that name what is drawn, no curve hidden under another, marks not under surfaces."""

import re

import matplotlib
import numpy as np
import pytest

from isd_control.app import _report

matplotlib.use("Agg")

#: a unit in brackets, or a label that is a ratio or a gain magnitude (dimensionless)
_UNIT = re.compile(r"\[[^\]]+\]|ratio| / |^\|W[kde]\|$|^J$")


def _is_colorbar(ax):
    return any(getattr(cb, "ax", None) is ax for cb in
               [getattr(im, "colorbar", None) for a in ax.figure.axes
                for im in list(a.collections) + list(a.images)])


def _categorical(axis):
    texts = [t.get_text() for t in axis.get_ticklabels()]
    return any(t and not re.fullmatch(r"[−\-+0-9.,e$^{}\\mathdefault ]+", t) for t in texts)


def _labelled(ax, which):
    group = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    if any(_categorical(a.xaxis if which == "x" else a.yaxis) for a in group.get_siblings(ax)):
        return True                  # named categories (structures), not a quantity
    label = ax.get_xlabel() if which == "x" else ax.get_ylabel()
    if not label:                    # a shared axis is labelled once, on its last panel
        label = next((a.get_xlabel() if which == "x" else a.get_ylabel()
                      for a in group.get_siblings(ax) if a is not ax
                      and (a.get_xlabel() if which == "x" else a.get_ylabel())), "")
    return bool(label) and bool(_UNIT.search(label)), label


def _check(name, fig):
    problems = []
    for ax in fig.axes:
        if not ax.axison or _is_colorbar(ax):
            continue
        if not (ax.lines or ax.collections or ax.patches or ax.images):
            continue
        for which in ("x", "y"):
            ok = _labelled(ax, which)
            if ok is not True and not ok[0]:
                problems.append(f"{name}: {which} axis label {ok[1]!r} has no unit")
        if hasattr(ax, "get_zlabel"):
            if not _UNIT.search(ax.get_zlabel()):
                problems.append(f"{name}: z label {ax.get_zlabel()!r} has no unit")
            # the mark is drawn after the surface, in the given order
            if ax.computed_zorder:
                problems.append(f"{name}: 3D axes order by depth, a mark can hide under the surface")
        drawn = {a.get_label() for a in list(ax.lines) + list(ax.collections) + list(ax.patches)
                 + list(ax.containers)
                 if (not hasattr(a, "get_visible") or a.get_visible())
                 and not a.get_label().startswith("_")}
        legend = ax.get_legend()
        if legend is not None:
            for text in legend.get_texts():
                if text.get_text() not in drawn:
                    problems.append(f"{name}: legend entry {text.get_text()!r} names nothing drawn")
        # two labelled lines with the same data must differ in style, or one is invisible
        lines = [ln for ln in ax.lines if not ln.get_label().startswith("_")]
        for i, a in enumerate(lines):
            for b in lines[i + 1:]:
                same = (np.shape(a.get_ydata()) == np.shape(b.get_ydata())
                        and np.allclose(a.get_xdata(), b.get_xdata())
                        and np.allclose(a.get_ydata(), b.get_ydata(), rtol=1e-6))
                if same and (a.get_linestyle(), a.get_marker()) == (b.get_linestyle(), b.get_marker()):
                    problems.append(f"{name}: {b.get_label()!r} lies hidden under {a.get_label()!r}")
        if "(optimum)" in " ".join(drawn) and "infeasible" in " ".join(drawn):
            problems.append(f"{name}: an infeasible design called an optimum")
    return problems


@pytest.fixture
def saved(monkeypatch):
    """Every figure a report folder writes, checked as it is saved."""
    found = {}
    real = _report.ReportFolder.figure

    def figure(self, name, fig):
        found[name] = _check(name, fig)
        return real(self, name, fig)
    monkeypatch.setattr(_report.ReportFolder, "figure", figure)
    return found


@pytest.mark.slow
def test_every_figure_of_the_paper_report(saved, tmp_path):
    import isd_control.paper as paper
    paper.reproduce(tmp_path / "report", quick=True)
    assert len(saved) >= 16                              # Figures 4-16 and the extras
    assert not [p for ps in saved.values() for p in ps], saved


def test_every_figure_of_the_atlas_report(saved, tmp_path):
    from isd_control.app.atlas_report import atlas_report
    result, _ = atlas_report(tmp_path / "atlas", 2)
    assert "ranking" in saved
    assert not [p for ps in saved.values() for p in ps], saved


def test_the_ranking_title_counts_the_bars_it_shows():
    import matplotlib.pyplot as plt
    import isd_control as isd
    a = isd.atlas(2)
    fig, axes = isd.atlas_plot(a, top=2)
    bars = len(axes[0].patches)
    title = axes[0].get_title()
    assert f"best {bars} of {a.settings['structures']}" in title, title
    plt.close(fig)


def test_the_checks_catch_what_they_are_for():
    # the inspection itself can fail: a unitless label, a hidden line, a stray legend entry
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 5)
    ax.plot(x, x, label="damper")
    ax.plot(x, x, label="inerter")
    ax.set_xlabel("frequency")
    ax.set_ylabel("force [N]")
    from matplotlib.lines import Line2D
    ax.legend(handles=ax.lines + [Line2D([], [], label="spring")])     # an entry for nothing
    problems = " ".join(_check("demo", fig))
    assert "no unit" in problems and "hidden under" in problems and "'spring'" in problems
    plt.close(fig)
